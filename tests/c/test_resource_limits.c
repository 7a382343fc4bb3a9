/*
 * Absurd sizes fail fast: each request below would thrash the machine (allocate terabytes, or
 * step for days) if it were attempted; each must be refused with MOFB_ERANGE, a message naming
 * the argument, and within 100 ms.
 */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <time.h>

#include "expect.h"

static double slowest_ms = 0.0;
static unsigned refused = 0;

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

/* Evaluates `call` and requires MOFB_ERANGE naming `what`, within 100 ms. */
#define expect_refused_fast(call, what)               \
  do {                                                \
    const double start_ = now_ms();                   \
    double elapsed_;                                  \
    expect_error((call), MOFB_ERANGE, (what));        \
    elapsed_ = now_ms() - start_;                     \
    if (elapsed_ > slowest_ms) slowest_ms = elapsed_; \
    assert_true(elapsed_ < 100.0);                    \
    ++refused;                                        \
  } while (0)

typedef struct fixture {
  mofb_env *env;
  mofb_agent *agent;
} fixture;

static int setup(void **state) {
  static fixture f;
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  opts.z_dim = 8;
  opts.f_hidden = 16;
  opts.b_hidden = 16;
  expect_ok(mofb_env_create(&f.env, "dst-convex", NULL));
  expect_ok(mofb_agent_create(&f.agent, f.env, &opts));
  expect_ok(mofb_agent_set_param(f.agent, "random_steps", 50));
  expect_ok(mofb_agent_set_param(f.agent, "batch_size", 16));
  expect_ok(mofb_agent_train(f.agent, f.env, 200, 0, NULL, NULL)); /* jobs need updates */
  *state = &f;
  return 0;
}

static int teardown(void **state) {
  fixture *f = (fixture *)*state;
  mofb_agent_destroy(f->agent);
  mofb_env_destroy(f->env);
  printf("resource limits: %u absurd requests refused, the slowest in %.3f ms\n", refused,
         slowest_ms);
  return 0;
}

static void test_extraction_jobs(void **state) {
  fixture *f = (fixture *)*state;
  mofb_job *job = NULL;
  mofb_job_options opts;
  /* 10^12 candidates cannot even be expressed (32-bit counts): the largest expressible pool,
   * 2 x (2^32 - 1) latents, about 1 TB of them, is refused. */
  opts = (mofb_job_options)MOFB_JOB_OPTIONS_INIT;
  opts.pool_size = UINT32_MAX;
  opts.gaussian_count = UINT32_MAX;
  expect_refused_fast(mofb_job_create(&job, f->agent, f->env, &opts),
                      "pool_size + opts->gaussian_count");
  opts = (mofb_job_options)MOFB_JOB_OPTIONS_INIT;
  opts.horizon = 1000000000u; /* a 10^9-step horizon */
  expect_refused_fast(mofb_job_create(&job, f->agent, f->env, &opts), "horizon");
  opts = (mofb_job_options)MOFB_JOB_OPTIONS_INIT;
  opts.prescore_horizon = UINT64_MAX;
  expect_refused_fast(mofb_job_create(&job, f->agent, f->env, &opts), "prescore_horizon");
  opts = (mofb_job_options)MOFB_JOB_OPTIONS_INIT;
  opts.pool_episodes = 1000000000u;
  expect_refused_fast(mofb_job_create(&job, f->agent, f->env, &opts), "pool_episodes");
  opts = (mofb_job_options)MOFB_JOB_OPTIONS_INIT;
  opts.episodes_per_candidate = UINT32_MAX;
  expect_refused_fast(mofb_job_create(&job, f->agent, f->env, &opts), "episodes_per_candidate");
  opts = (mofb_job_options)MOFB_JOB_OPTIONS_INIT;
  opts.eval_episodes = UINT32_MAX;
  expect_refused_fast(mofb_job_create(&job, f->agent, f->env, &opts), "eval_episodes");
  opts = (mofb_job_options)MOFB_JOB_OPTIONS_INIT;
  opts.num_threads = 1000000;
  expect_refused_fast(mofb_job_create(&job, f->agent, f->env, &opts), "num_threads");
  assert_null(job);

  expect_ok(mofb_job_create(&job, f->agent, f->env, NULL));
  /* A lattice of C(10^9 + 1, 1) = 10^9 + 1 weights, and 10^12 weights passed by count. */
  expect_refused_fast(mofb_job_generate_weights(job, MOFB_WEIGHTS_SIMPLEX_LATTICE, 1000000000u, 0),
                      "weights");
  expect_refused_fast(mofb_job_generate_weights(job, MOFB_WEIGHTS_RANDOM, UINT32_MAX, 0), "count");
  mofb_job_destroy(job);
}

static void test_agents(void **state) {
  fixture *f = (fixture *)*state;
  mofb_agent *agent = NULL;
  mofb_agent_options opts;
  double obs[2] = {0, 0}, z[8] = {0};
  int32_t action = 0;
  opts = (mofb_agent_options)MOFB_AGENT_OPTIONS_INIT;
  opts.z_dim = 1000000000u;
  expect_refused_fast(mofb_agent_create(&agent, f->env, &opts), "z_dim");
  opts = (mofb_agent_options)MOFB_AGENT_OPTIONS_INIT;
  opts.f_hidden = 1000000000u;
  expect_refused_fast(mofb_agent_create(&agent, f->env, &opts), "f_hidden");
  opts = (mofb_agent_options)MOFB_AGENT_OPTIONS_INIT;
  opts.b_hidden = UINT32_MAX;
  expect_refused_fast(mofb_agent_create(&agent, f->env, &opts), "b_hidden");
  opts = (mofb_agent_options)MOFB_AGENT_OPTIONS_INIT;
  opts.num_threads = UINT32_MAX;
  expect_refused_fast(mofb_agent_create(&agent, f->env, &opts), "num_threads");
  assert_null(agent);
  /* A batch whose length overflows size_t when multiplied out. */
  expect_refused_fast(mofb_agent_act(&action, SIZE_MAX / 2, f->agent, obs, 2, z, 8), "len");
  expect_refused_fast(mofb_agent_set_param(f->agent, "batch_size", 1e12), "batch_size");
}

static void test_pareto_and_environments(void **state) {
  fixture *f = (fixture *)*state;
  size_t count = 0;
  double out[2];
  mofb_env *envs[1];
  (void)f;
  expect_refused_fast(mofb_weights_simplex_lattice_count(&count, 50, 1000),
                      "more than 100000000 weights");
  expect_refused_fast(mofb_weights_simplex_lattice(out, 2, 50, 1000),
                      "more than 100000000 weights");
  expect_refused_fast(mofb_weights_random(out, 2, (size_t)1 << 40, 6, 0), "num_weights");
  envs[0] = f->env;
  expect_refused_fast(mofb_env_reset_batch(out, 2, envs, SIZE_MAX / 2, 0), "obs_len");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_extraction_jobs),
      cmocka_unit_test(test_agents),
      cmocka_unit_test(test_pareto_and_environments),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
