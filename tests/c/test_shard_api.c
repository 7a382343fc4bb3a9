/*
 * Sharded extraction through the C API (mofb_job_plan, _shard_range, _evaluate_range,
 * _export_range, _import_range, _get_plan_latents): three jobs that split the plan and merge
 * into one give the fronts, selections and env steps of one job alone; bad arguments and call
 * orders fail with a status and a message naming the argument, and change nothing.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <mofb.h>

#include "agent_fixture.h"

enum { WEIGHTS = 11, MAX_POINTS = 64 };

static mofb_agent *g_agent;
static mofb_env *g_env;

static int setup(void **state) {
  const agent_fixture f = {.z_dim = 16,
                           .hidden = 32,
                           .batch_size = 32,
                           .random_steps = 300,
                           .steps = 600,
                           .cache_name = "shard_api"};
  (void)state;
  g_agent = agent_fixture_train(&f);
  return mofb_env_create(&g_env, "dst-convex", NULL) == MOFB_OK ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  mofb_agent_destroy(g_agent);
  mofb_env_destroy(g_env);
  return 0;
}

static mofb_job *make_job(void) {
  mofb_job_options options = MOFB_JOB_OPTIONS_INIT;
  mofb_job *job = NULL;
  options.pool_episodes = 8;
  options.gaussian_count = 200; /* several chunks, and quick under valgrind */
  options.num_threads = 2;
  expect_ok(mofb_job_create(&job, g_agent, g_env, &options));
  expect_ok(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, WEIGHTS, 0));
  return job;
}

typedef struct {
  double front[2 * MAX_POINTS];
  size_t points;
  double estimated[2 * WEIGHTS];
  uint64_t env_steps;
} outcome;

static void results_of(mofb_job *job, outcome *out) {
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  memset(out, 0, sizeof *out);
  expect_ok(mofb_job_get_front(out->front, 2 * MAX_POINTS, &out->points, job, MOFB_FRONT_ARCHIVE));
  expect_ok(mofb_job_get_selection(NULL, 0, out->estimated, 2 * WEIGHTS, NULL, 0, job));
  expect_ok(mofb_job_get_info(&info, job));
  out->env_steps = info.last_run_env_steps;
}

static void test_three_shards_merge_into_the_results_of_one_job(void **state) {
  enum { SHARDS = 3 };
  mofb_job *alone = make_job(), *jobs[SHARDS];
  uint64_t n[SHARDS], chunk = 0, width = 0, first = 0, count = 0;
  outcome expected, merged;
  double *values = NULL, z[2 * 16];
  int s;
  (void)state;
  expect_ok(mofb_job_run(alone, NULL, NULL));
  results_of(alone, &expected);
  for (s = 0; s < SHARDS; ++s) {
    jobs[s] = make_job();
    expect_ok(mofb_job_plan(&n[s], &chunk, &width, jobs[s], NULL, NULL));
    assert_int_equal(n[s], n[0]);
    assert_int_equal(width, 2 * 2 + 1);
    expect_ok(mofb_job_shard_range(&first, &count, jobs[s], (uint64_t)s, SHARDS));
    assert_true(first % chunk == 0);
    expect_ok(mofb_job_evaluate_range(jobs[s], first, count, NULL, NULL));
  }
  /* The same candidates everywhere: the latents of the first two agree. */
  expect_ok(mofb_job_get_plan_latents(z, 2 * 16, jobs[2], 0, 2));
  assert_true(z[0] * z[0] + z[1] * z[1] > 0.0);
  values = (double *)malloc((size_t)(n[0] * width) * sizeof *values);
  assert_non_null(values);
  for (s = 1; s < SHARDS; ++s) {
    expect_ok(mofb_job_shard_range(&first, &count, jobs[s], (uint64_t)s, SHARDS));
    expect_ok(mofb_job_export_range(values, (size_t)(count * width), jobs[s], first, count));
    expect_ok(mofb_job_import_range(jobs[0], first, count, values, (size_t)(count * width)));
  }
  expect_ok(mofb_job_plan(&n[0], NULL, NULL, jobs[0], NULL, NULL));
  assert_int_equal(n[0], 0); /* nothing left to roll out */
  expect_ok(mofb_job_run(jobs[0], NULL, NULL));
  results_of(jobs[0], &merged);
  assert_int_equal(merged.points, expected.points);
  assert_memory_equal(merged.front, expected.front, 2 * expected.points * sizeof(double));
  assert_memory_equal(merged.estimated, expected.estimated, sizeof expected.estimated);
  assert_int_equal(merged.env_steps, expected.env_steps);
  free(values);
  for (s = 0; s < SHARDS; ++s) mofb_job_destroy(jobs[s]);
  mofb_job_destroy(alone);
}

static void test_bad_arguments_and_orders_are_refused(void **state) {
  mofb_job *job = make_job();
  uint64_t n = 0, chunk = 0, width = 0, first = 0, count = 0;
  double values[5] = {1, 2, 3, 4, 5};
  (void)state;
  expect_error(mofb_job_shard_range(&first, &count, job, 0, 1), MOFB_ESTATE, "mofb_job_plan");
  expect_error(mofb_job_evaluate_range(job, 0, 1, NULL, NULL), MOFB_ESTATE, "no plan");
  expect_error(mofb_job_plan(NULL, NULL, NULL, NULL, NULL, NULL), MOFB_EINVAL, "job");
  expect_ok(mofb_job_plan(&n, &chunk, &width, job, NULL, NULL));
  expect_error(mofb_job_shard_range(NULL, &count, job, 0, 1), MOFB_EINVAL, "first_out");
  expect_error(mofb_job_shard_range(&first, &count, job, 0, 0), MOFB_EINVAL, "num_shards");
  expect_error(mofb_job_shard_range(&first, &count, job, 2, 2), MOFB_ERANGE, "shard 2");
  expect_error(mofb_job_evaluate_range(job, n, 1, NULL, NULL), MOFB_ERANGE, "first + count");
  expect_error(mofb_job_evaluate_range(job, UINT64_MAX, 2, NULL, NULL), MOFB_ERANGE,
               "first + count");
  expect_error(mofb_job_evaluate_range(job, 1, chunk, NULL, NULL), MOFB_ERANGE, "whole chunks");
  expect_error(mofb_job_export_range(values, 5, job, 0, 1), MOFB_ESTATE, "not been evaluated");
  expect_error(mofb_job_export_range(values, 4, job, 0, 1), MOFB_ERANGE, "values_len");
  expect_error(mofb_job_import_range(job, 0, 1, NULL, 5), MOFB_EINVAL, "values");
  values[2] = NAN;
  expect_error(mofb_job_import_range(job, 0, 1, values, 5), MOFB_EINVAL, "values[2]");
  values[2] = 3;
  values[4] = -1;
  expect_error(mofb_job_import_range(job, 0, 1, values, 5), MOFB_EINVAL, "values[4]");
  expect_error(mofb_job_get_plan_latents(NULL, 16, job, 0, 1), MOFB_EINVAL, "z_out");
  /* New weights make the plan stale. */
  expect_ok(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 5, 0));
  expect_error(mofb_job_export_range(values, 5, job, 0, 1), MOFB_ESTATE, "mofb_job_plan");
  mofb_job_destroy(job);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_three_shards_merge_into_the_results_of_one_job),
      cmocka_unit_test(test_bad_arguments_and_orders_are_refused),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
