/*
 * libFuzzer target: the C API's entry points that take arrays, lengths, numbers and options
 * structs, driven by arbitrary bytes. The first byte picks an entry point; the rest supplies
 * its inputs: doubles (any bit pattern: NaN, infinities, denormals), lengths, indices and raw
 * options-struct bytes with any struct_size. Lengths passed to the library never exceed the
 * buffers really provided (a caller that lies about a length is outside what any C API can
 * check); everything else is the fuzzer's choice. Every call must return a status, never crash.
 */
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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  input in = {data, size};
  double a[MAX_VALUES], b[MAX_VALUES], c[MAX_VALUES], out[4 * MAX_VALUES];
  size_t na, nb, nc, count = 0, dim;
  double value = 0.0;
  uint32_t indices[8];
  init_once();
  switch (take_byte(&in) % 14) {
    case 0:
      dim = 1 + take_byte(&in) % 8;
      na = take_doubles(&in, a, MAX_VALUES);
      mofb_pareto_filter(out, take_byte(&in) % 2 ? sizeof out / sizeof out[0] : 0, &count, a, na / dim, dim);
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
      uint8_t raw[64];
      mofb_env *env = NULL;
      take_struct(&in, raw, sizeof raw);
      mofb_env_create(&env, take_byte(&in) % 2 ? "ftn-5" : "dst-mirrored", (const mofb_env_options *)raw);
      if (env != NULL) {
        int32_t t = 0, u = 0;
        int steps = take_byte(&in) % 40, i;
        mofb_env_reset(out, take_byte(&in) % 4, env, 0);
        for (i = 0; i < steps; ++i) {
          mofb_env_step(out, take_byte(&in) % 4, b, take_byte(&in) % 8, &t, &u, env,
                        (int32_t)(int8_t)take_byte(&in));
        }
        mofb_env_destroy(env);
      }
      break;
    }
    case 6:
      na = take_byte(&in) % 8;
      for (nb = 0; nb < na; ++nb) indices[nb] = take_byte(&in) % 10;
      mofb_env_reference_front(take_byte(&in) % 2 ? out : NULL, take_byte(&in) % 2 ? 4 * MAX_VALUES : 0,
                               &count, g_env, take_double(&in), indices, na, take_byte(&in));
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
      take_struct(&in, raw, sizeof raw);
      /* Keep the networks small whatever the bytes say, so that each input stays fast. */
      if (((mofb_agent_options *)raw)->struct_size >= sizeof(mofb_agent_options)) {
        ((mofb_agent_options *)raw)->z_dim %= 64;
        ((mofb_agent_options *)raw)->f_hidden %= 64;
        ((mofb_agent_options *)raw)->b_hidden %= 64;
        ((mofb_agent_options *)raw)->num_threads %= 4;
      }
      mofb_agent_create(&agent, g_env, (const mofb_agent_options *)raw);
      mofb_agent_destroy(agent);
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
    case 10: case 11: case 12: {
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
        if (mofb_job_run(job, NULL, NULL) == MOFB_OK) {
          mofb_front_metrics m = MOFB_FRONT_METRICS_INIT;
          mofb_job_get_front(out, take_byte(&in) % (4 * MAX_VALUES), &count, job, take_byte(&in) % 3);
          mofb_job_get_metrics(&m, job, take_byte(&in) % 3);
          mofb_job_get_selection(out, take_byte(&in) % 64, NULL, 0, NULL, 0, job);
        }
        mofb_job_destroy(job);
      }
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
