/* Extraction jobs through the public C API (extract.h): misuse and bad input, late binding,
 * background runs and cancellation, export, and the small-budget end-to-end check (pretrain on
 * DST, extract all three variants, assert a measured recovery level).
 *
 * End-to-end budget, measured with `mofb pretrain --encoding scaled --steps 10000` and
 * `mofb extract --pool-episodes 256 --gaussians 4096 --utility chebyshev` on a 2-core AMD EPYC:
 * seed 0 recovers 8, 8, 8 and seed 1 6, 6, 9 of the 10 convex, concave and mirrored Pareto
 * points. The test (seed 0) asks for 5 of 10 on each: a margin of at least 1 below the worst
 * measured value, for CPUs whose BLAS kernels round differently. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <unistd.h>

#include <cmocka.h>

#include <mofb.h>

#include "agent_fixture.h"
#include "expect.h"

#define SENTINEL_JOB ((mofb_job *)(uintptr_t)0x1)

static mofb_env *make_env(const char *id) {
  mofb_env *env = NULL;
  expect_ok(mofb_env_create(&env, id, NULL));
  return env;
}

/* A small agent trained briefly on dst-convex: enough for the API tests (not for quality). */
static mofb_agent *small_agent(uint64_t steps, int32_t encoding, const char *cache_name) {
  const agent_fixture f = {.encoding = encoding,
                           .z_dim = 16,
                           .hidden = 32,
                           .batch_size = 32,
                           .random_steps = 200,
                           .steps = steps,
                           .cache_name = cache_name};
  return agent_fixture_train(&f);
}

static mofb_job_options small_job_options(void) {
  mofb_job_options o = MOFB_JOB_OPTIONS_INIT;
  o.pool_episodes = 8;
  o.pool_size = 32;
  o.gaussian_count = 32;
  return o;
}

static mofb_agent *g_agent;

static int group_setup(void **state) {
  (void)state;
  g_agent = small_agent(1500, MOFB_ENCODING_ONE_HOT, "extract_api");
  return 0;
}

static int group_teardown(void **state) {
  (void)state;
  mofb_agent_destroy(g_agent);
  return 0;
}

static mofb_job *make_job(const char *env_id, const mofb_job_options *opts) {
  mofb_env *env = make_env(env_id);
  mofb_job *job = NULL;
  expect_ok(mofb_job_create(&job, g_agent, env, opts));
  mofb_env_destroy(env); /* a built-in environment is cloned: the job does not need it */
  return job;
}

static void test_options_init(void **state) {
  static const mofb_job_options from_macro = MOFB_JOB_OPTIONS_INIT;
  mofb_job_options opts;
  (void)state;
  memset(&opts, 0xA5, sizeof opts);
  expect_ok(mofb_job_options_init(&opts, sizeof opts));
  assert_memory_equal(&opts, &from_macro, sizeof opts);
  assert_int_equal(opts.strategy, MOFB_CANDIDATES_POOL_PLUS_GAUSSIAN);
  assert_int_equal(opts.pool_size, 256);
  assert_int_equal(opts.num_threads, 1);
  expect_error(mofb_job_options_init(NULL, sizeof opts), MOFB_EINVAL, "opts");
  expect_error(mofb_job_options_init(&opts, 4), MOFB_EVERSION, "struct_size");
  expect_error(mofb_job_options_init(&opts, sizeof opts + 8), MOFB_EVERSION, "struct_size");
}

static void test_create_bad_arguments(void **state) {
  mofb_env *dst = make_env("dst-convex");
  mofb_env *ftn = make_env("ftn-6");
  mofb_env *mirrored = make_env("dst-mirrored");
  mofb_job_options opts = small_job_options();
  mofb_job *job = SENTINEL_JOB;
  unsigned char newer[sizeof(mofb_job_options) + 8];
  (void)state;
  expect_error(mofb_job_create(NULL, g_agent, dst, NULL), MOFB_EINVAL, "out");
  expect_error(mofb_job_create(&job, NULL, dst, NULL), MOFB_EINVAL, "agent");
  assert_null(job);
  expect_error(mofb_job_create(&job, g_agent, NULL, NULL), MOFB_EINVAL, "env");
  /* Spaces that do not match the agent's. */
  expect_error(mofb_job_create(&job, g_agent, ftn, NULL), MOFB_EINVAL, "obs_dim");
  /* A one-hot agent cannot see the mirrored 11 x 20 layout. */
  expect_error(mofb_job_create(&job, g_agent, mirrored, NULL), MOFB_EINVAL, "layout");
  {
    /* Wrong call order: extracting before pretraining. */
    mofb_agent *untrained = NULL;
    mofb_agent_options small = MOFB_AGENT_OPTIONS_INIT;
    small.z_dim = 4;
    small.f_hidden = 8;
    small.b_hidden = 8;
    expect_ok(mofb_agent_create(&untrained, dst, &small));
    expect_error(mofb_job_create(&job, untrained, dst, NULL), MOFB_ESTATE, "untrained");
    assert_null(job);
    mofb_agent_destroy(untrained);
  }
  opts.strategy = 9;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_EINVAL, "strategy");
  opts = small_job_options();
  opts.pool_size = 0; /* an empty pool */
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_ERANGE, "pool_size");
  opts = small_job_options();
  opts.pool_episodes = 0;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_ERANGE, "pool_episodes");
  opts = small_job_options();
  opts.gaussian_count = 4000000000u; /* absurd sizes fail fast */
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_ERANGE, "gaussian_count");
  opts = small_job_options();
  opts.horizon = 1000000000000ull;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_ERANGE, "horizon");
  opts = small_job_options();
  opts.gamma = NAN;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_EINVAL, "gamma");
  opts = small_job_options();
  opts.pool_epsilon = 1.5;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_EINVAL, "pool_epsilon");
  opts = small_job_options();
  opts.eval_episodes = 0;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_ERANGE, "eval_episodes");
  opts = small_job_options();
  opts.num_threads = 5000;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_ERANGE, "num_threads");
  opts = small_job_options();
  opts.struct_size = 8;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_EVERSION, "opts");
  /* A newer caller's larger struct: accepted with a zero tail, refused with a set one. */
  memset(newer, 0, sizeof newer);
  opts = small_job_options();
  memcpy(newer, &opts, sizeof opts);
  ((mofb_job_options *)(void *)newer)->struct_size = (uint32_t)sizeof newer;
  expect_ok(mofb_job_create(&job, g_agent, dst, (const mofb_job_options *)(void *)newer));
  mofb_job_destroy(job);
  newer[sizeof newer - 1] = 1;
  expect_error(mofb_job_create(&job, g_agent, dst, (const mofb_job_options *)(void *)newer),
               MOFB_EVERSION, "opts");
  assert_null(job);
  mofb_job_destroy(NULL);
  mofb_env_destroy(dst);
  mofb_env_destroy(ftn);
  mofb_env_destroy(mirrored);
}

static void test_preferences_bad_input(void **state) {
  mofb_job_options opts = small_job_options();
  mofb_job *job = make_job("dst-convex", &opts);
  const double nan_weights[4] = {0.5, NAN, 0.5, 0.5};
  const double negative[4] = {-0.5, 1.5, 0.5, 0.5};
  const double zeros[2] = {0.0, 0.0};
  const double good[4] = {0.2, 0.8, 0.7, 0.3};
  const uint32_t out_of_range[1] = {2};
  const uint32_t repeated[2] = {1, 1};
  const double ref3[3] = {1, 2, 3};
  (void)state;
  expect_error(mofb_job_set_weights(NULL, good, 4, 2), MOFB_EINVAL, "job");
  expect_error(mofb_job_set_weights(job, NULL, 4, 2), MOFB_EINVAL, "weights");
  expect_error(mofb_job_set_weights(job, nan_weights, 4, 2), MOFB_EINVAL, "weights[1]");
  expect_error(mofb_job_set_weights(job, negative, 4, 2), MOFB_EINVAL, "weights[0]");
  expect_error(mofb_job_set_weights(job, good, 3, 2), MOFB_ERANGE, "weights_len");
  expect_error(mofb_job_set_weights(job, good, 4, 0), MOFB_ERANGE, "num_weights");
  expect_error(mofb_job_set_weights(job, zeros, 2, 1), MOFB_EINVAL, "all zeros");
  expect_error(mofb_job_set_weights(job, good, (size_t)-1, (size_t)-1), MOFB_ERANGE, "num_weights");
  expect_error(mofb_job_set_objectives(job, out_of_range, 1), MOFB_ERANGE, "objective index 2");
  expect_error(mofb_job_set_objectives(job, repeated, 2), MOFB_EINVAL, "repeated");
  expect_error(mofb_job_set_objectives(job, NULL, 1), MOFB_EINVAL, "indices");
  expect_error(mofb_job_generate_weights(job, 7, 10, 0), MOFB_EINVAL, "scheme");
  expect_error(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 1, 0), MOFB_ERANGE,
               "count");
  expect_error(mofb_job_generate_weights(job, MOFB_WEIGHTS_RANDOM, 0, 0), MOFB_ERANGE, "count");
  expect_error(mofb_job_set_utility(job, 5, NULL, 0), MOFB_EINVAL, "kind");
  expect_error(mofb_job_set_utility(job, MOFB_UTILITY_CHEBYSHEV, ref3, 3), MOFB_ERANGE,
               "reference_len");
  expect_error(mofb_job_set_utility(job, MOFB_UTILITY_LINEAR, ref3, 2), MOFB_EINVAL,
               "reference_len");
  expect_error(mofb_job_set_utility_fn(job, NULL, NULL), MOFB_EINVAL, "fn");
  expect_error(mofb_job_set_hv_reference(job, ref3, 3), MOFB_ERANGE, "len");
  expect_error(mofb_job_set_hv_reference(job, nan_weights, 2), MOFB_EINVAL, "ref[1]");
  expect_ok(mofb_job_set_weights(job, good, 4, 2));
  mofb_job_destroy(job);
}

static void test_results_before_a_run(void **state) {
  mofb_job *job = make_job("dst-convex", NULL);
  double buffer[8];
  size_t count = 0;
  mofb_front_metrics m = MOFB_FRONT_METRICS_INIT;
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  (void)state;
  expect_error(mofb_job_get_weights(buffer, 8, job), MOFB_ESTATE, "not run");
  expect_error(mofb_job_get_front(NULL, 0, &count, job, MOFB_FRONT_ARCHIVE), MOFB_ESTATE,
               "not run");
  expect_error(mofb_job_get_metrics(&m, job, MOFB_FRONT_SELECTED), MOFB_ESTATE, "not run");
  expect_error(mofb_job_export(job, "/tmp/never.json", MOFB_EXPORT_JSON), MOFB_ESTATE, "not run");
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.state, MOFB_JOB_IDLE);
  assert_int_equal(info.num_weights, 11);
  assert_string_equal(mofb_job_error(job), "");
  assert_string_equal(mofb_job_error(NULL), "");
  expect_ok(mofb_job_wait(job));   /* nothing started */
  expect_ok(mofb_job_cancel(job)); /* not running: a no-op */
  expect_error(mofb_job_cancel(NULL), MOFB_EINVAL, "job");
  info.struct_size = 4;
  expect_error(mofb_job_get_info(&info, job), MOFB_EVERSION, "struct_size");
  mofb_job_destroy(job);
}

static int count_calls(const mofb_job_progress *p, void *user_data) {
  (void)p;
  ++*(int *)user_data;
  return 0;
}

/* Records the largest env_steps a progress report carried. */
static int track_steps(const mofb_job_progress *p, void *user_data) {
  uint64_t *most = (uint64_t *)user_data;
  if (p->env_steps > *most) *most = p->env_steps;
  return 0;
}

static int stop_at_once(const mofb_job_progress *p, void *user_data) {
  (void)p;
  (void)user_data;
  return 1;
}

static double nan_utility(const double *r, const double *w, size_t n, void *user_data) {
  (void)r;
  (void)w;
  (void)n;
  (void)user_data;
  return NAN;
}

static double sum_utility(const double *r, const double *w, size_t n, void *user_data) {
  double s = 0;
  size_t i;
  (void)w;
  ++*(int *)user_data;
  for (i = 0; i < n; ++i) s += r[i];
  return s;
}

static void test_run_results_and_late_binding(void **state) {
  mofb_job_options opts = small_job_options();
  mofb_job *job = make_job("dst-convex", &opts);
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  mofb_front_metrics m = MOFB_FRONT_METRICS_INIT;
  double weights[22], latents[11 * 16], estimated[22], evaluated[22], front[40], ref[2];
  uint32_t objectives[2];
  size_t count = 0;
  int calls = 0;
  const uint32_t second[1] = {1};
  uint64_t most_steps = 0;
  (void)state;
  expect_ok(mofb_job_run(job, count_calls, &calls));
  assert_true(calls > 0);
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.state, MOFB_JOB_SUCCEEDED);
  assert_true(info.last_run_env_steps > 0);
  {
    /* Progress reports count the steps as they are taken: the last equals the run's total. */
    mofb_job *again = make_job("dst-convex", &opts);
    mofb_job_info again_info = MOFB_JOB_INFO_INIT;
    expect_ok(mofb_job_run(again, track_steps, &most_steps));
    expect_ok(mofb_job_get_info(&again_info, again));
    assert_int_equal(most_steps, again_info.last_run_env_steps);
    mofb_job_destroy(again);
  }
  assert_int_equal(info.total_env_steps, info.last_run_env_steps);
  expect_ok(mofb_job_get_objectives(objectives, 2, job));
  assert_int_equal(objectives[1], 1);
  expect_ok(mofb_job_get_weights(weights, 22, job));
  expect_error(mofb_job_get_weights(weights, 21, job), MOFB_ERANGE, "out_len");
  expect_ok(mofb_job_get_selection(latents, 11 * 16, estimated, 22, evaluated, 22, job));
  expect_ok(mofb_job_get_selection(NULL, 0, NULL, 0, evaluated, 22, job));
  expect_error(mofb_job_get_selection(latents, 5, NULL, 0, NULL, 0, job), MOFB_ERANGE,
               "latents_len");
  expect_ok(mofb_job_get_front(NULL, 0, &count, job, MOFB_FRONT_ARCHIVE));
  assert_true(count >= 1 && count <= 10);
  expect_ok(mofb_job_get_front(front, 20, &count, job, MOFB_FRONT_ARCHIVE));
  expect_error(mofb_job_get_front(front, 20, &count, job, 3), MOFB_EINVAL, "which");
  expect_error(mofb_job_get_front(front, 20, NULL, job, 0), MOFB_EINVAL, "num_points");
  if (count > 1)
    expect_error(mofb_job_get_front(front, 1, &count, job, MOFB_FRONT_ARCHIVE), MOFB_ERANGE,
                 "out_len");
  expect_ok(mofb_job_get_metrics(&m, job, MOFB_FRONT_ARCHIVE));
  assert_int_equal(m.has_reference, 1);
  assert_int_equal(m.reference_size, 10);
  assert_true(m.recovered <= 10);
  expect_ok(mofb_job_get_hv_reference(ref, 2, job));
  assert_true(ref[0] == 0.0 && ref[1] == -25.0);

  /* Late binding: new weights, a new objective subset and a new utility cost no step. */
  expect_ok(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 1001, 0));
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.num_weights, 1001);
  assert_int_equal(info.last_run_env_steps, 0);
  expect_ok(mofb_job_set_utility(job, MOFB_UTILITY_CHEBYSHEV, NULL, 0));
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.last_run_env_steps, 0);
  expect_ok(mofb_job_set_objectives(job, second, 1));
  calls = 0;
  expect_ok(mofb_job_set_utility_fn(job, sum_utility, &calls));
  expect_ok(mofb_job_run(job, NULL, NULL));
  assert_true(calls > 0);
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.last_run_env_steps, 0);
  assert_int_equal(info.num_objectives, 1);
  assert_int_equal(info.num_weights, 1);

  /* A utility callback returning NaN fails the run with its own message. */
  expect_ok(mofb_job_set_utility_fn(job, nan_utility, NULL));
  expect_error(mofb_job_run(job, NULL, NULL), MOFB_ECALLBACK, "non-finite");
  assert_non_null(strstr(mofb_job_error(job), "non-finite"));
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.state, MOFB_JOB_FAILED);
  expect_error(mofb_job_get_weights(weights, 1, job), MOFB_ESTATE, "did not succeed");
  mofb_job_destroy(job);
}

static void test_cancel_and_background_runs(void **state) {
  mofb_job_options opts = small_job_options();
  mofb_job *job = make_job("dst-convex", &opts);
  mofb_job_progress p = MOFB_JOB_PROGRESS_INIT;
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  int calls = 0;
  (void)state;
  expect_error(mofb_job_run(job, stop_at_once, NULL), MOFB_ECANCELED, "cancelled");
  assert_non_null(strstr(mofb_job_error(job), "cancelled"));
  /* In the background, cancelled twice, then waited for. */
  expect_ok(mofb_job_start(job, NULL, NULL));
  expect_ok(mofb_job_cancel(job));
  expect_ok(mofb_job_cancel(job));
  {
    const mofb_status s = mofb_job_wait(job);
    assert_true(s == MOFB_OK || s == MOFB_ECANCELED);
  }
  /* A complete background run, with progress. */
  expect_ok(mofb_job_start(job, count_calls, &calls));
  expect_ok(mofb_job_get_progress(&p, job));
  expect_ok(mofb_job_wait(job));
  assert_true(calls > 0);
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.state, MOFB_JOB_SUCCEEDED);
  expect_ok(mofb_job_get_progress(&p, job));
  assert_int_equal(p.phase, MOFB_PHASE_DONE);
  expect_error(mofb_job_get_progress(NULL, job), MOFB_EINVAL, "out");
  /* Destroying a running job cancels it safely. */
  expect_ok(mofb_job_start(job, NULL, NULL));
  mofb_job_destroy(job);
}

/* Every named value round-trips through its name, in value order; the names are the ones the
 * reports write. */
static void test_enum_names(void **state) {
  const int32_t kinds[] = {
      MOFB_ENUM_CANDIDATE_STRATEGY, MOFB_ENUM_WEIGHT_SCHEME, MOFB_ENUM_UTILITY_KIND,
      MOFB_ENUM_OBS_ENCODING,       MOFB_ENUM_EXPORT_FORMAT, MOFB_ENUM_JOB_PHASE,
      MOFB_ENUM_JOB_STATE,          MOFB_ENUM_AGENT_KIND,    MOFB_ENUM_FRONT_KIND,
      MOFB_ENUM_JOB_PROTOCOL,       MOFB_ENUM_NORMALISATION};
  size_t k, i;
  const char *name = NULL;
  int32_t value = -1, previous;
  (void)state;
  for (k = 0; k < sizeof kinds / sizeof kinds[0]; ++k) {
    assert_true(mofb_enum_count(kinds[k]) >= 2);
    previous = -1;
    for (i = 0; i < mofb_enum_count(kinds[k]); ++i) {
      int32_t back = -1;
      const char *again = NULL;
      expect_ok(mofb_enum_entry(&value, &name, kinds[k], i));
      assert_true(value > previous);
      previous = value;
      expect_ok(mofb_enum_value(&back, kinds[k], name));
      assert_int_equal(back, value);
      expect_ok(mofb_enum_name(&again, kinds[k], value));
      assert_string_equal(again, name);
    }
  }
  assert_int_equal(mofb_enum_count(MOFB_ENUM_CANDIDATE_STRATEGY), 5);
  expect_ok(
      mofb_enum_name(&name, MOFB_ENUM_CANDIDATE_STRATEGY, MOFB_CANDIDATES_POOL_PLUS_GAUSSIAN));
  assert_string_equal(name, "pool_plus_gaussian");
  expect_ok(mofb_enum_value(&value, MOFB_ENUM_OBS_ENCODING, "one_hot"));
  assert_int_equal(value, MOFB_ENCODING_ONE_HOT);
  expect_ok(mofb_enum_value(&value, MOFB_ENUM_EXPORT_FORMAT, "html"));
  assert_int_equal(value, MOFB_EXPORT_HTML);
}

/* The paper's protocol is one preset of the library's: it sets the options the protocol fixes
 * and leaves the others; whole_pool sets them back. */
static void test_protocol_presets(void **state) {
  mofb_job_options opts = MOFB_JOB_OPTIONS_INIT;
  (void)state;
  opts.gaussian_count = 17;
  expect_ok(mofb_job_options_apply_protocol(&opts, MOFB_PROTOCOL_PAPER));
  assert_int_equal(opts.subset_size, 96);
  assert_int_equal(opts.episodes_per_candidate, 3);
  assert_int_equal(opts.eval_episodes, 20);
  assert_int_equal(opts.gaussian_count, 17);
  expect_ok(mofb_job_options_apply_protocol(&opts, MOFB_PROTOCOL_WHOLE_POOL));
  assert_int_equal(opts.subset_size, 0);
  assert_int_equal(opts.episodes_per_candidate, 1);
  assert_int_equal(opts.eval_episodes, 1);
}

/* The metrics' JSON is the report's: every field by name, null for NaN. */
static void test_metrics_json(void **state) {
  mofb_front_metrics m = MOFB_FRONT_METRICS_INIT;
  char text[512];
  size_t length = 0, again = 0;
  (void)state;
  m.points = 3;
  m.recovered = 2;
  m.has_reference = 1;
  m.hypervolume = 1.5;
  m.igd = NAN;
  expect_ok(mofb_front_metrics_json(NULL, 0, &length, &m));
  expect_ok(mofb_front_metrics_json(text, sizeof text, &again, &m));
  assert_int_equal(again, length);
  assert_int_equal(strlen(text), length);
  assert_non_null(strstr(text, "\"points\":3"));
  assert_non_null(strstr(text, "\"has_reference\":true"));
  assert_non_null(strstr(text, "\"hypervolume\":1.5"));
  assert_non_null(strstr(text, "\"igd\":null"));
  assert_non_null(strstr(text, "\"igd_plus\":"));
  assert_non_null(strstr(text, "\"sparsity\":"));
}

static void test_export(void **state) {
  mofb_job_options opts = small_job_options();
  mofb_job *job = make_job("dst-convex", &opts);
  char json_path[64], csv_path[64], html_path[64], line[512];
  FILE *f;
  (void)state;
  snprintf(json_path, sizeof json_path, "/tmp/mofb_extract_%ld.json", (long)getpid());
  snprintf(csv_path, sizeof csv_path, "/tmp/mofb_extract_%ld.csv", (long)getpid());
  snprintf(html_path, sizeof html_path, "/tmp/mofb_extract_%ld.html", (long)getpid());
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_export(job, json_path, MOFB_EXPORT_JSON));
  expect_ok(mofb_job_export(job, csv_path, MOFB_EXPORT_CSV));
  expect_ok(mofb_job_export(job, html_path, MOFB_EXPORT_HTML));
  expect_error(mofb_job_export(job, csv_path, 4), MOFB_EINVAL, "format");
  expect_error(mofb_job_export(job, NULL, MOFB_EXPORT_CSV), MOFB_EINVAL, "path");
  expect_error(mofb_job_export(job, "", MOFB_EXPORT_CSV), MOFB_EINVAL, "path");
  expect_error(mofb_job_export(job, "/nonexistent-dir/x.json", MOFB_EXPORT_JSON), MOFB_EIO,
               "nonexistent");
  /* The explorer page: self-contained HTML with the job's data in it. */
  f = fopen(html_path, "rb");
  assert_non_null(f);
  {
    char *page = malloc(1 << 22);
    size_t size;
    assert_non_null(page);
    size = fread(page, 1, (1 << 22) - 1, f);
    page[size] = '\0';
    assert_int_equal(strncmp(page, "<!DOCTYPE html>\n", 16), 0);
    assert_non_null(strstr(page, "\"format\":\"mofb-front-explorer\""));
    /* No CDN, no network: the only URL is SVG's namespace name. */
    assert_null(strstr(page, "https://"));
    assert_null(strstr(page, "src=\"http"));
    free(page);
  }
  fclose(f);
  remove(html_path);
  f = fopen(csv_path, "r");
  assert_non_null(f);
  assert_non_null(fgets(line, sizeof line, f));
  assert_non_null(strstr(line, "weight_index,w_0,w_1,candidate"));
  fclose(f);
  f = fopen(json_path, "r");
  assert_non_null(f);
  assert_non_null(fgets(line, sizeof line, f));
  fclose(f);
  remove(json_path);
  remove(csv_path);
  mofb_job_destroy(job);
}

/* Pretrain on DST, extract the three variants, and require the measured recovery level. */
/* The untrained-network control: an agent that never trained is refused unless the job asks
 * for it with MOFB_JOB_ALLOW_UNTRAINED; then it extracts like any agent, its networks are a
 * pure function of (architecture, seed), and a checkpoint of it (`mofb pretrain --steps 0`)
 * gives the same fronts. */
static void test_untrained_control(void **state) {
  mofb_env *dst = make_env("dst-convex");
  mofb_agent_options small = MOFB_AGENT_OPTIONS_INIT;
  mofb_agent *first = NULL, *second = NULL, *loaded = NULL;
  mofb_job_options opts = small_job_options();
  mofb_job *job = SENTINEL_JOB;
  double fronts[3][40];
  size_t counts[3] = {0, 0, 0};
  mofb_agent_info info = MOFB_AGENT_INFO_INIT;
  char path[] = "/tmp/mofb_control_XXXXXX";
  int fd = mkstemp(path);
  int k;
  (void)state;
  assert_true(fd >= 0);
  close(fd);
  small.z_dim = 16;
  small.f_hidden = small.b_hidden = 32;
  small.seed = 7;
  expect_ok(mofb_agent_create(&first, dst, &small));
  expect_ok(mofb_agent_create(&second, dst, &small));
  expect_ok(mofb_agent_save(first, path));
  expect_ok(mofb_agent_load(&loaded, path));
  expect_ok(mofb_agent_get_info(&info, loaded));
  assert_int_equal(info.updates, 0);
  expect_error(mofb_job_create(&job, first, dst, &opts), MOFB_ESTATE, "MOFB_JOB_ALLOW_UNTRAINED");
  opts.flags = MOFB_JOB_ALLOW_UNTRAINED;
  for (k = 0; k < 3; ++k) {
    mofb_agent *agent = k == 0 ? first : k == 1 ? second : loaded;
    expect_ok(mofb_job_create(&job, agent, dst, &opts));
    expect_ok(mofb_job_run(job, NULL, NULL));
    expect_ok(mofb_job_get_front(fronts[k], 40, &counts[k], job, MOFB_FRONT_ARCHIVE));
    assert_true(counts[k] >= 1);
    mofb_job_destroy(job);
  }
  assert_int_equal(counts[0], counts[1]);
  assert_int_equal(counts[0], counts[2]);
  assert_memory_equal(fronts[0], fronts[1], counts[0] * 2 * sizeof(double));
  assert_memory_equal(fronts[0], fronts[2], counts[0] * 2 * sizeof(double));
  /* The flag changes nothing for a trained agent. */
  expect_ok(mofb_job_create(&job, g_agent, dst, &opts));
  mofb_job_destroy(job);
  remove(path);
  mofb_agent_destroy(first);
  mofb_agent_destroy(second);
  mofb_agent_destroy(loaded);
  mofb_env_destroy(dst);
}

/* The adaptive strategy: the first run searches until its budget, reporting the search phase;
 * new weights then select from the cache with no environment step; a refinement run
 * (mofb_job_set_search_budget) searches again within its own budget. */
static int saw_search_phase(const mofb_job_progress *p, void *user_data) {
  if (p->phase == MOFB_PHASE_SEARCH) *(int *)user_data = 1;
  return 0;
}

static void test_adaptive_search_and_refinement(void **state) {
  mofb_env *dst = make_env("dst-convex");
  mofb_job_options opts = small_job_options();
  mofb_job *job = NULL;
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  uint64_t candidates;
  int searched = 0;
  (void)state;
  opts.strategy = MOFB_CANDIDATES_ADAPTIVE;
  opts.search_budget = 12000;
  expect_ok(mofb_job_create(&job, g_agent, dst, &opts));
  expect_ok(mofb_job_run(job, saw_search_phase, &searched));
  assert_true(searched);
  expect_ok(mofb_job_get_info(&info, job));
  assert_true(info.last_run_env_steps >= 10800 && info.last_run_env_steps <= 13000);
  candidates = info.num_candidates;
  assert_true(candidates > 32 + 32);

  expect_ok(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 41, 0));
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.last_run_env_steps, 0);
  assert_int_equal(info.num_candidates, candidates);

  expect_ok(mofb_job_set_search_budget(job, 3000));
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_get_info(&info, job));
  assert_true(info.last_run_env_steps > 0 && info.last_run_env_steps <= 4000);
  assert_true(info.num_candidates > candidates);
  mofb_job_destroy(job);
  mofb_env_destroy(dst);
}

/* Waypoint candidates (since 1.2): their options are checked by name, the routes of the
 * selections read back with explicit lengths. */
static void test_waypoint_routes(void **state) {
  mofb_job_options opts = small_job_options();
  mofb_env *dst = make_env("dst-convex");
  mofb_job *job = NULL;
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  uint64_t hops = 99, w, composites = 0;
  double latents[64 * 16], waypoints[64 * 2];
  uint64_t budgets[64];
  (void)state;
  opts.waypoint_max_hop = NAN;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_EINVAL, "waypoint_max_hop");
  opts.waypoint_max_hop = 3.0;
  opts.waypoint_radius = -1.0;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_EINVAL, "waypoint_radius");
  opts.waypoint_radius = 0.0;
  opts.pool_restart_ratio = 2.0;
  expect_error(mofb_job_create(&job, g_agent, dst, &opts), MOFB_EINVAL, "pool_restart_ratio");
  assert_null(job);
  opts.pool_restart_ratio = 0.5;
  opts.pool_episodes = 32;
  expect_ok(mofb_job_create(&job, g_agent, dst, &opts));
  expect_error(mofb_job_get_route(&hops, NULL, 0, NULL, 0, NULL, 0, job, 0), MOFB_ESTATE,
               "not run");
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.obs_dim, 2);
  assert_true(info.route_candidates > 0);
  assert_true(info.num_candidates > info.route_candidates);
  for (w = 0; w < info.num_weights; ++w) {
    expect_ok(mofb_job_get_route(&hops, NULL, 0, NULL, 0, NULL, 0, job, w));
    if (hops == 0) continue;
    ++composites;
    assert_true(hops <= 64);
    expect_ok(mofb_job_get_route(&hops, latents, hops * info.z_dim, waypoints, hops * 2, budgets,
                                 hops, job, w));
    assert_true(budgets[0] >= 2);
    expect_error(
        mofb_job_get_route(&hops, latents, hops * info.z_dim + 1, NULL, 0, NULL, 0, job, w),
        MOFB_ERANGE, "latents_len");
    expect_error(mofb_job_get_route(&hops, NULL, 0, NULL, 0, budgets, hops + 1, job, w),
                 MOFB_ERANGE, "budgets_len");
  }
  printf("waypoints: %llu route candidates, %llu of %llu selections composite\n",
         (unsigned long long)info.route_candidates, (unsigned long long)composites,
         (unsigned long long)info.num_weights);
  expect_error(mofb_job_get_route(NULL, NULL, 0, NULL, 0, NULL, 0, job, 0), MOFB_EINVAL,
               "num_hops");
  expect_error(mofb_job_get_route(&hops, NULL, 0, NULL, 0, NULL, 0, job, info.num_weights),
               MOFB_ERANGE, "weight");
  expect_error(mofb_job_get_route(&hops, NULL, 0, NULL, 0, NULL, 0, NULL, 0), MOFB_EINVAL, "job");
  mofb_job_destroy(job);
  mofb_env_destroy(dst);
}

static void test_end_to_end_recovery(void **state) {
  const char *variants[3] = {"dst-convex", "dst-concave", "dst-mirrored"};
  mofb_env *train;
  /* A quality test of 10,000 training steps: skipped in the sanitizer and valgrind runs
   * (MOFB_TEST_QUICK), which would take it past ten minutes; the same code paths run there in
   * the shorter tests. */
  if (getenv("MOFB_TEST_QUICK") != NULL) skip();
  train = make_env("dst-convex");
  mofb_agent_options aopts = MOFB_AGENT_OPTIONS_INIT;
  mofb_agent *agent = NULL;
  int v;
  (void)state;
  aopts.encoding = MOFB_ENCODING_SCALED;
  aopts.num_threads = 2;
  expect_ok(mofb_agent_create(&agent, train, &aopts));
  expect_ok(mofb_agent_train(agent, train, 10000, 0, NULL, NULL));
  for (v = 0; v < 3; ++v) {
    mofb_env *env = make_env(variants[v]);
    mofb_job_options o = MOFB_JOB_OPTIONS_INIT;
    mofb_job *job = NULL;
    mofb_front_metrics m = MOFB_FRONT_METRICS_INIT;
    o.pool_episodes = 256;
    o.pool_size = 1000;
    o.gaussian_count = 4096;
    o.num_threads = 2;
    expect_ok(mofb_job_create(&job, agent, env, &o));
    expect_ok(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 121, 0));
    expect_ok(mofb_job_set_utility(job, MOFB_UTILITY_CHEBYSHEV, NULL, 0));
    expect_ok(mofb_job_run(job, NULL, NULL));
    expect_ok(mofb_job_get_metrics(&m, job, MOFB_FRONT_SELECTED));
    print_message("%s: selected front recovers %u of %u\n", variants[v], (unsigned)m.recovered,
                  (unsigned)m.reference_size);
    assert_int_equal(m.reference_size, 10);
    assert_true(m.recovered >= 5);
    mofb_job_destroy(job);
    mofb_env_destroy(env);
  }
  mofb_agent_destroy(agent);
  mofb_env_destroy(train);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_options_init),
      cmocka_unit_test(test_create_bad_arguments),
      cmocka_unit_test(test_preferences_bad_input),
      cmocka_unit_test(test_results_before_a_run),
      cmocka_unit_test(test_run_results_and_late_binding),
      cmocka_unit_test(test_cancel_and_background_runs),
      cmocka_unit_test(test_enum_names),
      cmocka_unit_test(test_protocol_presets),
      cmocka_unit_test(test_metrics_json),
      cmocka_unit_test(test_export),
      cmocka_unit_test(test_untrained_control),
      cmocka_unit_test(test_adaptive_search_and_refinement),
      cmocka_unit_test(test_waypoint_routes),
      cmocka_unit_test(test_end_to_end_recovery),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
