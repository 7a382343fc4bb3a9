/*
 * Zero-shot Pareto extraction on a user-defined environment, in C.
 *
 * The "mine shaft": a miner starts at the surface (depth 0) of a shaft DEPTH cells deep. Action
 * 0 digs one level deeper (one hour, objective 1 = -hours), action 1 cashes in the ore of the
 * current level (objective 0) and ends the episode. Deeper levels hold more ore, so every
 * depth is a Pareto-optimal trade-off between ore and time: the front has DEPTH + 1 points.
 *
 * The program pretrains a reward-free FB agent on the shaft, then extracts its Pareto front
 * zero-shot for 21 preferences and prints it next to the true front. The environment provides
 * a clone callback, so the extraction steps copies of it on two threads.
 *
 * Build it against an installed libmofb:
 *   cc extract_custom_env.c $(pkg-config --cflags --libs mofb) -o extract_custom_env
 * Usage: extract_custom_env [pretraining env steps, default 6000]
 */
#include <stdio.h>
#include <stdlib.h>

#include <mofb.h>

#define DEPTH 7

static const double kOre[DEPTH + 1] = {1, 2, 4, 7, 11, 16, 22, 29};

typedef struct shaft {
  int depth;
} shaft;

static int shaft_reset(void *user_data, uint64_t seed, double *obs_out, size_t obs_len) {
  shaft *s = (shaft *)user_data;
  (void)seed;    /* deterministic */
  (void)obs_len; /* libmofb checks lengths against the spec */
  s->depth = 0;
  obs_out[0] = 0.0;
  return 0;
}

static int shaft_step(void *user_data, int32_t action, double *obs_out, size_t obs_len,
                      double *reward_out, size_t reward_len, int32_t *terminated_out,
                      int32_t *truncated_out) {
  shaft *s = (shaft *)user_data;
  (void)obs_len;
  (void)reward_len;
  (void)truncated_out; /* libmofb enforces max_steps, and pre-sets rewards and flags to 0 */
  if (action == 0 && s->depth < DEPTH) {
    s->depth += 1;
    reward_out[1] = -1.0;
  } else if (action == 1) {
    reward_out[0] = kOre[s->depth];
    *terminated_out = 1;
  }
  obs_out[0] = (double)s->depth / DEPTH; /* scaled to [0, 1] for the raw encoding */
  return 0;
}

static int shaft_clone(void *user_data, void **clone_out) {
  shaft *copy = (shaft *)malloc(sizeof *copy);
  (void)user_data;
  if (copy == NULL) return 1;
  copy->depth = 0;
  *clone_out = copy;
  return 0;
}

static void shaft_destroy(void *user_data) { free(user_data); }

/* Prints the failed call's status and message and exits. */
static void check(mofb_status status, const char *what) {
  if (status != MOFB_OK) {
    fprintf(stderr, "%s failed: %s (%s)\n", what, mofb_last_error(), mofb_status_str(status));
    exit(1);
  }
}

static mofb_env *create_shaft(void) {
  static const char *const names[2] = {"ore", "time"};
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  mofb_env *env = NULL;
  shaft *state = (shaft *)calloc(1, sizeof *state);
  if (state == NULL) exit(1);
  spec.obs_dim = 1;
  spec.num_actions = 2;
  spec.reward_dim = 2;
  spec.max_steps = 3 * DEPTH;
  spec.name = "mine-shaft";
  spec.objective_names = names;
  callbacks.reset = shaft_reset;
  callbacks.step = shaft_step;
  callbacks.clone = shaft_clone;
  callbacks.destroy = shaft_destroy; /* owns `state` from here on, even if creation fails */
  check(mofb_env_create_custom(&env, &spec, &callbacks, state), "mofb_env_create_custom");
  return env;
}

int main(int argc, char **argv) {
  const unsigned long steps = argc > 1 ? strtoul(argv[1], NULL, 10) : 6000;
  mofb_env *env = create_shaft();
  mofb_agent_options agent_opts = MOFB_AGENT_OPTIONS_INIT;
  mofb_agent *agent = NULL;
  mofb_job_options job_opts = MOFB_JOB_OPTIONS_INIT;
  mofb_job *job = NULL;
  mofb_front_metrics metrics = MOFB_FRONT_METRICS_INIT;
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  double front[2 * (DEPTH + 1) * 4];
  size_t num_points = 0;
  size_t i;
  int recovered = 0;

  agent_opts.encoding = MOFB_ENCODING_RAW; /* user-defined environments are unbounded */
  agent_opts.z_dim = 32;
  agent_opts.f_hidden = 64;
  agent_opts.b_hidden = 64;
  agent_opts.num_threads = 2;
  check(mofb_agent_create(&agent, env, &agent_opts), "mofb_agent_create");
  check(mofb_agent_set_param(agent, "random_steps", 1000), "mofb_agent_set_param");
  check(mofb_agent_train(agent, env, steps, 0, NULL, NULL), "mofb_agent_train");
  printf("pretrained on %s: %lu reward-free env steps\n", "mine-shaft", steps);

  job_opts.pool_episodes = 32;
  job_opts.gaussian_count = 1024;
  job_opts.num_threads = 2;
  check(mofb_job_create(&job, agent, env, &job_opts), "mofb_job_create");
  check(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 21, 0), "generate_weights");
  check(mofb_job_set_utility(job, MOFB_UTILITY_CHEBYSHEV, NULL, 0), "mofb_job_set_utility");
  check(mofb_job_run(job, NULL, NULL), "mofb_job_run");
  check(mofb_job_get_info(&info, job), "mofb_job_get_info");
  check(mofb_job_get_metrics(&metrics, job, MOFB_FRONT_SELECTED), "mofb_job_get_metrics");
  check(mofb_job_get_front(front, sizeof front / sizeof front[0], &num_points, job,
                           MOFB_FRONT_SELECTED),
        "mofb_job_get_front");

  printf("extracted zero-shot: %lu candidates, %lu env steps, hypervolume %.2f\n",
         (unsigned long)info.num_candidates, (unsigned long)info.last_run_env_steps,
         metrics.hypervolume);
  printf("selected front (%lu points):\n", (unsigned long)num_points);
  for (i = 0; i < num_points; ++i) {
    const double ore = front[2 * i], hours = 0.0 - front[2 * i + 1];
    const int optimal = hours >= 0 && hours <= DEPTH && kOre[(int)hours] == ore;
    recovered += optimal;
    printf("  ore %4.0f  time %3.0f h  %s\n", ore, hours, optimal ? "Pareto-optimal" : "");
  }
  printf("recovered %d of the %d Pareto-optimal trade-offs\n", recovered, DEPTH + 1);

  mofb_job_destroy(job);
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
  return recovered > 0 ? 0 : 1;
}
