/*
 * libFuzzer target: the C API's entry points that take arrays, lengths, numbers and options
 * structs, driven by arbitrary bytes. The first byte picks an entry point; the rest supplies
 * its inputs: doubles (any bit pattern: NaN, infinities, denormals), lengths, indices and raw
 * options-struct bytes with any struct_size; user-defined environments from fuzzed specs, agents
 * from fuzzed spaces and datasets, batches of environments. Lengths passed to the library never
 * exceed the buffers really provided (a caller that lies about a length is outside what any C API
 * can check); everything else is the fuzzer's choice. Every call must return a status, never crash.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <mofb.h>

#define MAX_VALUES 96

typedef struct input {
  const uint8_t *data;
  size_t size;
} input;

static uint8_t take_byte(input *in) {
  uint8_t b = 0;
  if (in->size > 0) {
    b = in->data[0];
    in->data += 1;
    in->size -= 1;
  }
  return b;
}

/* The next `size` bytes of the input into out (zero-padded past its end). */
static void take_raw(input *in, void *out, size_t size) {
  size_t n = in->size < size ? in->size : size;
  memset(out, 0, size);
  memcpy(out, in->data, n);
  in->data += n;
  in->size -= n;
}

static uint64_t take_u64(input *in) {
  uint64_t v;
  take_raw(in, &v, sizeof v);
  return v;
}

static double take_double(input *in) {
  double v;
  take_raw(in, &v, sizeof v);
  return v;
}

/* Up to `max` doubles into `out`; returns how many. */
static size_t take_doubles(input *in, double *out, size_t max) {
  size_t n = take_byte(in) % (max + 1), i;
  for (i = 0; i < n; ++i) out[i] = take_double(in);
  return n;
}

/* Raw bytes of a versioned struct: struct_size is the fuzzer's, at most the buffer. */
static void take_struct(input *in, void *out, size_t buffer_size) {
  uint32_t struct_size;
  take_raw(in, out, buffer_size);
  memcpy(&struct_size, out, sizeof struct_size);
  struct_size %= (uint32_t)buffer_size + 1;
  memcpy(out, &struct_size, sizeof struct_size);
}

static mofb_env *g_env;
static mofb_agent *g_agent;

static void init_once(void) {
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  if (g_agent != NULL) return;
  opts.z_dim = 8;
  opts.f_hidden = 16;
  opts.b_hidden = 16;
  opts.encoding = MOFB_ENCODING_SCALED;
  mofb_env_create(&g_env, "dst-convex", NULL);
  mofb_agent_create(&g_agent, g_env, &opts);
  mofb_agent_set_param(g_agent, "random_steps", 50);
  mofb_agent_set_param(g_agent, "batch_size", 16);
  mofb_agent_train(g_agent, g_env, 200, 0, NULL, NULL);
}

/* A user-defined environment for fuzzed specs: fills whatever lengths it is given. */
static int fuzz_reset(void *user_data, uint64_t seed, double *obs_out, size_t obs_len) {
  size_t i;
  (void)user_data;
  for (i = 0; i < obs_len; ++i) obs_out[i] = (double)(seed % 7) + (double)i;
  return 0;
}

static int fuzz_step(void *user_data, int32_t action, double *obs_out, size_t obs_len,
                     double *reward_out, size_t reward_len, int32_t *terminated_out,
                     int32_t *truncated_out) {
  size_t i;
  (void)user_data;
  (void)truncated_out;
  for (i = 0; i < obs_len; ++i) obs_out[i] = (double)action;
  for (i = 0; i < reward_len; ++i) reward_out[i] = (double)(action % 3) - 1.0;
  *terminated_out = action == 0;
  return 0;
}

/* The continuous step of fuzzed specs: fills whatever lengths it is given. */
static int fuzz_step_continuous(void *user_data, const double *action, size_t action_len,
                                double *obs_out, size_t obs_len, double *reward_out,
                                size_t reward_len, int32_t *terminated_out,
                                int32_t *truncated_out) {
  size_t i;
  (void)user_data;
  (void)truncated_out;
  for (i = 0; i < obs_len; ++i) obs_out[i] = action_len > 0 ? action[i % action_len] : 0.0;
  for (i = 0; i < reward_len; ++i) reward_out[i] = -1.0;
  *terminated_out = action_len > 0 && action[0] > 0.5;
  return 0;
}

/* Agent options from raw bytes, with the networks kept small (each input must stay fast). */
static void take_agent_options(input *in, uint8_t *raw, size_t size) {
  mofb_agent_options *o = (mofb_agent_options *)raw;
  take_struct(in, raw, size);
  /* Clamped from the 1.0 size (40 bytes) on, and actor_hidden (since 1.2, at offset 40) where
   * the struct reaches it: a 1.0-sized struct is read with the library's default for it. */
  if (o->struct_size >= offsetof(mofb_agent_options, actor_hidden)) {
    o->z_dim %= 64;
    o->f_hidden %= 64;
    o->b_hidden %= 64;
    o->num_threads %= 4;
  }
  if (o->struct_size >= sizeof(mofb_agent_options)) o->actor_hidden %= 64;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  input in = {data, size};
  double a[MAX_VALUES], b[MAX_VALUES], c[MAX_VALUES], out[4 * MAX_VALUES];
  size_t na, nb, nc, count = 0, dim;
  double value = 0.0;
  uint32_t indices[8];
  /* Defined contents even where a case reads past what it took: runs must be reproducible. */
  memset(a, 0, sizeof a);
  memset(b, 0, sizeof b);
  memset(c, 0, sizeof c);
  init_once();
  switch (take_byte(&in) % 17) {
    case 0:
      dim = 1 + take_byte(&in) % 8;
      na = take_doubles(&in, a, MAX_VALUES);
      mofb_pareto_filter(out, take_byte(&in) % 2 ? sizeof out / sizeof out[0] : 0, &count, a,
                         na / dim, dim);
      break;
    case 1:
      dim = 1 + take_byte(&in) % 6;
      na = take_doubles(&in, a, 60);
      nb = take_doubles(&in, b, 8);
      mofb_pareto_hypervolume(&value, a, na / dim, dim, b, nb);
      break;
    case 2:
      dim = 1 + take_byte(&in) % 6;
      na = take_doubles(&in, a, MAX_VALUES);
      nb = take_doubles(&in, b, MAX_VALUES);
      mofb_pareto_igd(&value, a, na / dim, b, nb / dim, dim);
      mofb_pareto_igd_plus(&value, a, na / dim, b, nb / dim, dim);
      mofb_pareto_recovered(&count, a, na / dim, b, nb / dim, dim, take_double(&in));
      break;
    case 3:
      dim = 1 + take_byte(&in) % 6;
      na = take_doubles(&in, a, MAX_VALUES);
      nb = take_doubles(&in, b, MAX_VALUES);
      nc = take_doubles(&in, c, MAX_VALUES);
      mofb_pareto_eum(&value, a, na / dim, c, nc / dim, dim);
      mofb_pareto_mul(&value, a, na / dim, b, nb / dim, c, nc / dim, dim);
      mofb_pareto_sparsity(&value, a, na / dim, dim);
      mofb_pareto_cardinality(&count, a, na / dim, dim);
      break;
    case 4:
      count = take_byte(&in);
      mofb_weights_evenly_spaced(out, take_byte(&in) % (sizeof out / sizeof out[0] + 1), count);
      dim = take_byte(&in) % 8;
      mofb_weights_simplex_lattice_count(&count, dim, take_byte(&in));
      mofb_weights_simplex_lattice(out, take_byte(&in) % 64, dim, take_byte(&in) % 5);
      mofb_weights_random(out, take_byte(&in) % 64, take_byte(&in) % 16, dim, take_u64(&in));
      break;
    case 5: {
      /* A built-in, or a maze id spelled from the input (the id parser and the generator). */
      static const char *const ids[] = {"ftn-5",
                                        "dst-mirrored",
                                        "four-room",
                                        "resource-gathering",
                                        "mo-mountaincar",
                                        "minecart-deterministic",
                                        "mo-mountaincarcontinuous"};
      static const char alphabet[] = "0123456789xknwhs-";
      char maze[40] = "maze-";
      uint8_t raw[64];
      mofb_env *env = NULL;
      const char *id;
      size_t k, len;
      take_struct(&in, raw, sizeof raw);
      k = take_byte(&in) % (sizeof ids / sizeof ids[0] + 1);
      if (k < sizeof ids / sizeof ids[0]) {
        id = ids[k];
      } else {
        len = 5 + take_byte(&in) % 24;
        for (k = 5; k < len; ++k) maze[k] = alphabet[take_byte(&in) % (sizeof alphabet - 1)];
        maze[len] = '\0';
        id = maze;
      }
      mofb_env_create(&env, id, (const mofb_env_options *)raw);
      if (env != NULL) {
        int32_t t = 0, u = 0;
        int steps = take_byte(&in) % 40, i;
        mofb_env_reset(out, take_byte(&in) % 16, env, 0); /* obs_dim 2 .. 14 */
        for (i = 0; i < steps; ++i) {
          if (take_byte(&in) % 2) {
            /* Either kind of step on either kind of environment: the wrong one is refused. */
            double action[2];
            action[0] = take_double(&in);
            action[1] = (double)(int8_t)take_byte(&in) / 64.0;
            mofb_env_step_continuous(out, take_byte(&in) % 16, b, take_byte(&in) % 8, &t, &u, env,
                                     action, take_byte(&in) % 3);
          } else {
            mofb_env_step(out, take_byte(&in) % 16, b, take_byte(&in) % 8, &t, &u, env,
                          (int32_t)(int8_t)take_byte(&in));
          }
        }
        {
          double low[2], high[2];
          mofb_env_action_bounds(low, high, take_byte(&in) % 3, env);
        }
        mofb_env_destroy(env);
      }
      break;
    }
    case 6:
      na = take_byte(&in) % 8;
      for (nb = 0; nb < na; ++nb) indices[nb] = take_byte(&in) % 10;
      mofb_env_reference_front(take_byte(&in) % 2 ? out : NULL,
                               take_byte(&in) % 2 ? 4 * MAX_VALUES : 0, &count, g_env,
                               take_double(&in), indices, na, take_byte(&in));
      break;
    case 7: {
      int32_t actions[8];
      na = take_doubles(&in, a, 16);
      nb = take_doubles(&in, b, 64);
      mofb_agent_act(actions, take_byte(&in) % 9, g_agent, a, na, b, nb);
      mofb_agent_q_values(out, take_byte(&in) % 40, g_agent, a, na, b, nb, take_byte(&in) % 9);
      mofb_agent_embed(out, take_byte(&in) % 72, g_agent, a, na, take_byte(&in) % 9);
      mofb_agent_reward_latent(out, take_byte(&in) % 9, g_agent, b, take_byte(&in) % 4);
      break;
    }
    case 8: {
      uint8_t raw[128];
      mofb_agent *agent = NULL;
      take_agent_options(&in, raw, sizeof raw);
      mofb_agent_create(&agent, g_env, (const mofb_agent_options *)raw);
      mofb_agent_destroy(agent);
      agent = NULL;
      /* The same options for a continuous environment: an agent with an actor, trained for a
       * few steps, then its own queries with fuzzed arrays and lengths. */
      {
        mofb_env *car = NULL;
        mofb_env_create(&car, "mo-mountaincarcontinuous", NULL);
        if (mofb_agent_create(&agent, car, (const mofb_agent_options *)raw) == MOFB_OK) {
          mofb_agent_set_param(agent, "batch_size", 2 + take_byte(&in) % 8);
          mofb_agent_set_param(agent, "random_steps", take_byte(&in) % 16);
          mofb_agent_train(agent, car, take_byte(&in) % 24, 0, NULL, NULL);
          na = take_doubles(&in, a, 16);
          nb = take_doubles(&in, b, 64);
          nc = take_doubles(&in, c, 8);
          mofb_agent_act_continuous(out, take_byte(&in) % 9, agent, a, na, b, nb,
                                    take_byte(&in) % 5);
          mofb_agent_q_values_continuous(out, take_byte(&in) % 5, agent, a, na, c, nc, b, nb);
          mofb_agent_embed_outcomes(out, take_byte(&in) % 72, agent, a, na, c, nc,
                                    take_byte(&in) % 2 ? c : NULL, take_byte(&in) % 3,
                                    take_byte(&in) % 5);
          mofb_agent_reward_latent(out, take_byte(&in) % 9, agent, c, take_byte(&in) % 4);
        }
        mofb_agent_destroy(agent);
        mofb_env_destroy(car);
      }
      break;
    }
    case 9: {
      char name[24];
      size_t n = take_byte(&in) % sizeof name, i;
      for (i = 0; i < n; ++i) name[i] = (char)take_byte(&in);
      name[n] = '\0';
      value = take_double(&in);
      mofb_agent_get_param(&value, g_agent, name);
      mofb_agent_set_param(g_agent, take_byte(&in) % 2 ? "gamma" : name, value);
      mofb_agent_set_param(g_agent, "gamma", 0.9);
      break;
    }
    case 10:
    case 11:
    case 12: {
      uint8_t raw[256];
      mofb_job *job = NULL;
      mofb_job_options *o = (mofb_job_options *)raw;
      take_struct(&in, raw, sizeof raw);
      if (o->struct_size >= sizeof(mofb_job_options)) {
        /* Small enough to run: the point is the validation and the preference paths. */
        o->pool_size %= 16;
        o->pool_episodes %= 4;
        o->gaussian_count %= 16;
        o->episodes_per_candidate %= 3;
        o->eval_episodes %= 3;
        o->horizon %= 64;
        o->prescore_horizon %= 64;
        o->top_k %= 8;
        o->num_threads %= 3;
        o->subset_size %= 32;
        o->search_budget %= 2000;
        o->search_parents %= 4;
        o->search_children %= 8;
        o->search_max_generations %= 8;
      }
      if (mofb_job_create(&job, g_agent, g_env, o) == MOFB_OK) {
        na = take_doubles(&in, a, 32);
        nb = take_byte(&in) % 4;
        for (nc = 0; nc < nb; ++nc) indices[nc] = take_byte(&in) % 3;
        mofb_job_set_objectives(job, indices, nb);
        mofb_job_set_weights(job, a, na, take_byte(&in) % 17);
        mofb_job_generate_weights(job, take_byte(&in) % 4, take_byte(&in) % 12, 0);
        nc = take_doubles(&in, c, 3);
        mofb_job_set_utility(job, take_byte(&in) % 3, c, nc);
        mofb_job_set_hv_reference(job, c, take_byte(&in) % 2 ? nc : 0);
        mofb_job_set_search_budget(job, (uint64_t)take_byte(&in) * 8u);
        if (mofb_job_run(job, NULL, NULL) == MOFB_OK) {
          mofb_front_metrics m = MOFB_FRONT_METRICS_INIT;
          mofb_job_get_front(out, take_byte(&in) % (4 * MAX_VALUES), &count, job,
                             take_byte(&in) % 3);
          mofb_job_get_metrics(&m, job, take_byte(&in) % 3);
          mofb_job_get_selection(out, take_byte(&in) % 64, NULL, 0, NULL, 0, job);
        }
        mofb_job_destroy(job);
      }
      break;
    }
    case 14: {
      /* A user-defined environment from a fuzzed spec, reset and stepped. */
      uint8_t raw[128];
      mofb_env_spec *spec = (mofb_env_spec *)raw;
      mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
      mofb_env *env = NULL;
      double low[MAX_VALUES], high[MAX_VALUES];
      take_struct(&in, raw, sizeof raw);
      /* Pointers cannot come from bytes: every pointer field the library may read (any
       * struct_size from the 1.0 size up is accepted) is NULL or points at real data. */
      if (spec->struct_size >= offsetof(mofb_env_spec, obs_low)) {
        const int bounded =
            take_byte(&in) % 2 && spec->obs_dim <= MAX_VALUES && spec->reward_dim <= MAX_VALUES;
        size_t i;
        for (i = 0; i < MAX_VALUES; ++i) {
          low[i] = (double)(int8_t)take_byte(&in);
          high[i] = low[i] + (double)(int8_t)take_byte(&in); /* sometimes below low */
        }
        spec->name = take_byte(&in) % 2 ? "fuzzed" : NULL;
        spec->objective_names = NULL;
        spec->obs_low = bounded ? low : NULL;
        spec->obs_high = bounded && take_byte(&in) % 4 != 0 ? high : NULL; /* sometimes half */
        spec->reward_low = bounded ? low : NULL;
        spec->reward_high = bounded ? high : NULL;
      }
      if (spec->struct_size >= offsetof(mofb_env_spec, action_low)) {
        const uint8_t pick = take_byte(&in);
        const int fits = spec->action_dim <= MAX_VALUES; /* low and high hold MAX_VALUES */
        spec->action_low = fits && pick % 2 ? low : NULL;
        spec->action_high = fits && pick % 4 < 3 ? high : NULL;
      }
      callbacks.reset = fuzz_reset;
      callbacks.step = fuzz_step;
      if (spec->struct_size >= offsetof(mofb_env_spec, action_dim) + sizeof(uint32_t) &&
          spec->action_dim != 0) {
        /* A continuous spec: mostly its own callbacks, sometimes the discrete one as well. */
        callbacks.step_continuous = fuzz_step_continuous;
        if (take_byte(&in) % 4 != 0) callbacks.step = NULL;
      }
      if (mofb_env_create_custom(&env, spec, &callbacks, NULL) == MOFB_OK) {
        int32_t t = 0, u = 0;
        int steps = take_byte(&in) % 16, i;
        mofb_env_reset(out, take_byte(&in) % (4 * MAX_VALUES + 1), env, take_u64(&in));
        for (i = 0; i < steps; ++i) {
          if (take_byte(&in) % 2) {
            mofb_env_step_continuous(out, take_byte(&in) % (4 * MAX_VALUES + 1), b,
                                     take_byte(&in) % MAX_VALUES, &t, &u, env, c,
                                     take_byte(&in) % MAX_VALUES);
          } else {
            mofb_env_step(out, take_byte(&in) % (4 * MAX_VALUES + 1), b,
                          take_byte(&in) % MAX_VALUES, &t, &u, env,
                          (int32_t)(int8_t)take_byte(&in));
          }
        }
        mofb_env_destroy(env);
      }
      break;
    }
    case 15: {
      /* An agent from explicit spaces, given a fuzzed reward-free dataset, trained briefly. */
      uint8_t raw[128];
      mofb_agent *agent = NULL;
      const uint32_t obs_dim = take_byte(&in) % 5, num_actions = take_byte(&in) % 6;
      take_agent_options(&in, raw, sizeof raw);
      na = take_doubles(&in, a, 8);
      nb = take_doubles(&in, b, 8);
      if (mofb_agent_create_for_spaces(&agent, obs_dim, num_actions, na ? a : NULL, nb ? b : NULL,
                                       take_byte(&in) % 9,
                                       (const mofb_agent_options *)raw) == MOFB_OK) {
        int32_t actions[16], terminals[16];
        size_t n = take_byte(&in) % 17, i;
        for (i = 0; i < n; ++i) {
          actions[i] = (int32_t)(int8_t)take_byte(&in);
          terminals[i] = take_byte(&in) % 3;
        }
        na = take_doubles(&in, a, MAX_VALUES);
        nc = take_doubles(&in, c, MAX_VALUES);
        mofb_agent_add_transitions(agent, a, na, actions, c, nc, terminals, n);
        mofb_agent_train_offline(agent, take_byte(&in) % 4, 0, NULL, NULL);
        mofb_agent_destroy(agent);
      }
      break;
    }
    case 16: {
      /* Batches of environments: any subset, order and repetition, any lengths and actions. */
      static const char *const ids[] = {"dst-convex", "dst-concave", "ftn-5"};
      mofb_env *pool[3] = {NULL, NULL, NULL}, *envs[4];
      int32_t actions[4], terminated[4], truncated[4];
      size_t n = take_byte(&in) % 5, i;
      for (i = 0; i < 3; ++i) mofb_env_create(&pool[i], ids[i], NULL);
      for (i = 0; i < n; ++i) {
        const uint8_t pick = take_byte(&in) % 4;
        envs[i] = pick < 3 ? pool[pick] : NULL;
        actions[i] = (int32_t)(int8_t)take_byte(&in);
      }
      mofb_env_reset_batch(out, take_byte(&in) % 16, envs, n, take_u64(&in));
      mofb_env_step_batch(out, take_byte(&in) % 16, b, take_byte(&in) % 16,
                          take_byte(&in) % 2 ? terminated : NULL,
                          take_byte(&in) % 2 ? truncated : NULL, take_byte(&in) % 5, envs, n,
                          actions, take_byte(&in) % 5);
      for (i = 0; i < 3; ++i) mofb_env_destroy(pool[i]);
      break;
    }
    default: {
      uint8_t raw[64];
      take_struct(&in, raw, sizeof raw);
      mofb_env_options_init((mofb_env_options *)raw, take_byte(&in) % sizeof raw);
      mofb_agent_options_init((mofb_agent_options *)raw, take_byte(&in) % sizeof raw);
      break;
    }
  }
  return 0;
}
