/* Misuse of extract.h: options, preferences, runs, results and export, in every job state
 * (never run, running in the background, succeeded, failed). */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include <mofb.h>

#include "misuse/misuse.h"

#define HUGE_LEN ((size_t)-1)
#define SENTINEL_JOB ((mofb_job *)(uintptr_t)0x1)
#define Z_DIM 8 /* misuse_trained_agent() */

static mofb_agent *g_agent;
static mofb_env *g_env; /* dst-convex */

static int group_setup(void **state) {
  (void)state;
  g_agent = misuse_trained_agent();
  g_env = misuse_env("dst-convex");
  return 0;
}

static int group_teardown(void **state) {
  (void)state;
  mofb_env_destroy(g_env);
  mofb_agent_destroy(g_agent);
  return 0;
}

static mofb_job_options small_options(void) {
  mofb_job_options o = MOFB_JOB_OPTIONS_INIT;
  o.pool_episodes = 4;
  o.pool_size = 16;
  o.gaussian_count = 16;
  return o;
}

static mofb_job *new_job(void) {
  const mofb_job_options o = small_options();
  mofb_job *job = NULL;
  expect_ok(mofb_job_create(&job, g_agent, g_env, &o));
  return job;
}

static mofb_job *succeeded_job(void) {
  mofb_job *job = new_job();
  expect_ok(mofb_job_run(job, NULL, NULL));
  return job;
}

static void options_init_and_create(void **state) {
  mofb_job_options o;
  mofb_job *job = SENTINEL_JOB;
  mofb_env *ftn = misuse_env("ftn-5"), *mirrored = misuse_env("dst-mirrored");
  mofb_agent *untrained = NULL;
  /* Below the 1.0 size (everything before the 1.1 field `flags`), or above this library's. */
  const size_t bad_sizes[] = {0, 4, offsetof(mofb_job_options, flags) - 1, sizeof o + 8, HUGE_LEN};
  size_t i;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_job_options_init(NULL, sizeof o), MOFB_EINVAL, "opts is NULL");
  for (i = 0; i < MISUSE_ARRAY_LEN(bad_sizes); ++i)
    MISUSE(MISUSE_VERSION, mofb_job_options_init(&o, bad_sizes[i]), MOFB_EVERSION, "struct_size");

  o = small_options();
  MISUSE(MISUSE_NULL, mofb_job_create(NULL, g_agent, g_env, &o), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_job_create(&job, NULL, g_env, &o), MOFB_EINVAL, "agent is NULL");
  assert_null(job); /* failures set *out to NULL */
  MISUSE(MISUSE_NULL, mofb_job_create(&job, g_agent, NULL, &o), MOFB_EINVAL, "env is NULL");
  MISUSE(MISUSE_VALUE, mofb_job_create(&job, g_agent, ftn, &o), MOFB_EINVAL, "actions");
  MISUSE(MISUSE_VALUE, mofb_job_create(&job, g_agent, mirrored, &o), MOFB_EINVAL, "layout");
  {
    mofb_agent_options ao = MOFB_AGENT_OPTIONS_INIT;
    ao.z_dim = 4;
    ao.f_hidden = ao.b_hidden = 8;
    expect_ok(mofb_agent_create(&untrained, g_env, &ao));
    MISUSE(MISUSE_ORDER, mofb_job_create(&job, untrained, g_env, &o), MOFB_ESTATE, "untrained");
    o.flags = 16; /* not a mofb_job_flag */
    MISUSE(MISUSE_VALUE, mofb_job_create(&job, untrained, g_env, &o), MOFB_EINVAL, "flags");
    o.flags = (uint64_t)MOFB_JOB_ALLOW_UNTRAINED |
              (uint64_t)MOFB_JOB_NORMALISE_OVER_ALL_CANDIDATES |
              (uint64_t)MOFB_JOB_SELECT_DISCOUNTED | 8u;
    MISUSE(MISUSE_VALUE, mofb_job_create(&job, g_agent, g_env, &o), MOFB_EINVAL, "flags");
    o = small_options();
    mofb_agent_destroy(untrained);
  }

#define BAD_OPTION(kind, field, value, status, needle)                             \
  do {                                                                             \
    o = small_options();                                                           \
    o.field = (value);                                                             \
    MISUSE((kind), mofb_job_create(&job, g_agent, g_env, &o), (status), (needle)); \
  } while (0)
  BAD_OPTION(MISUSE_VERSION, struct_size, 0u, MOFB_EVERSION, "struct_size");
  BAD_OPTION(MISUSE_VERSION, struct_size, 4u, MOFB_EVERSION, "struct_size");
  BAD_OPTION(MISUSE_VALUE, strategy, 5, MOFB_EINVAL, "strategy");
  BAD_OPTION(MISUSE_VALUE, strategy, -1, MOFB_EINVAL, "strategy");
  BAD_OPTION(MISUSE_LENGTH, pool_size, 0u, MOFB_ERANGE, "pool_size is 0");
  BAD_OPTION(MISUSE_LENGTH, pool_size, 0xFFFFFFFFu, MOFB_ERANGE, "above the limit");
  BAD_OPTION(MISUSE_LENGTH, gaussian_count, 0xFFFFFFFFu, MOFB_ERANGE, "above the limit");
  BAD_OPTION(MISUSE_LENGTH, pool_episodes, 0u, MOFB_ERANGE, "pool_episodes is 0");
  BAD_OPTION(MISUSE_LENGTH, pool_episodes, 0xFFFFFFFFu, MOFB_ERANGE, "pool_episodes");
  BAD_OPTION(MISUSE_LENGTH, episodes_per_candidate, 0u, MOFB_ERANGE, "episodes_per_candidate");
  BAD_OPTION(MISUSE_LENGTH, eval_episodes, 0u, MOFB_ERANGE, "eval_episodes is 0");
  BAD_OPTION(MISUSE_LENGTH, eval_episodes, 0xFFFFFFFFu, MOFB_ERANGE, "eval_episodes");
  BAD_OPTION(MISUSE_LENGTH, horizon, 1000000000u, MOFB_ERANGE, "horizon");
  BAD_OPTION(MISUSE_LENGTH, horizon, UINT64_MAX, MOFB_ERANGE, "horizon");
  BAD_OPTION(MISUSE_LENGTH, prescore_horizon, UINT64_MAX, MOFB_ERANGE, "prescore_horizon");
  o = small_options();
  o.prescore_horizon = 5;
  o.top_k = 0;
  MISUSE(MISUSE_LENGTH, mofb_job_create(&job, g_agent, g_env, &o), MOFB_ERANGE, "top_k is 0");
  BAD_OPTION(MISUSE_NUMBER, pool_epsilon, NAN, MOFB_EINVAL, "pool_epsilon");
  BAD_OPTION(MISUSE_NUMBER, pool_epsilon, -0.1, MOFB_EINVAL, "pool_epsilon");
  BAD_OPTION(MISUSE_NUMBER, pool_epsilon, 1.5, MOFB_EINVAL, "pool_epsilon");
  BAD_OPTION(MISUSE_NUMBER, pool_epsilon, INFINITY, MOFB_EINVAL, "pool_epsilon");
  BAD_OPTION(MISUSE_NUMBER, gamma, 0.0, MOFB_EINVAL, "gamma");
  BAD_OPTION(MISUSE_NUMBER, gamma, 1.0000001, MOFB_EINVAL, "gamma");
  BAD_OPTION(MISUSE_NUMBER, gamma, NAN, MOFB_EINVAL, "gamma");
  BAD_OPTION(MISUSE_NUMBER, gamma, -INFINITY, MOFB_EINVAL, "gamma");
  BAD_OPTION(MISUSE_NUMBER, match_tolerance, -1e-9, MOFB_EINVAL, "match_tolerance");
  BAD_OPTION(MISUSE_NUMBER, match_tolerance, NAN, MOFB_EINVAL, "match_tolerance");
  BAD_OPTION(MISUSE_NUMBER, match_tolerance, INFINITY, MOFB_EINVAL, "match_tolerance");
  BAD_OPTION(MISUSE_NUMBER, num_threads, 1025u, MOFB_ERANGE, "num_threads");
  /* The 1.1 fields: the search's settings are checked whatever the strategy. */
  BAD_OPTION(MISUSE_NUMBER, search_initial_step, NAN, MOFB_EINVAL, "search_initial_step");
  BAD_OPTION(MISUSE_NUMBER, search_min_step, INFINITY, MOFB_EINVAL, "search_min_step");
  BAD_OPTION(MISUSE_NUMBER, search_min_step, -0.5, MOFB_EINVAL, "search_min_step");
  BAD_OPTION(MISUSE_NUMBER, search_min_step, 3.0, MOFB_EINVAL, "min_step <= initial_step");
  BAD_OPTION(MISUSE_NUMBER, pool_restart_ratio, NAN, MOFB_EINVAL, "pool_restart_ratio");
  BAD_OPTION(MISUSE_NUMBER, pool_restart_ratio, 1.5, MOFB_EINVAL, "pool_restart_ratio");
  BAD_OPTION(MISUSE_NUMBER, waypoint_max_hop, INFINITY, MOFB_EINVAL, "waypoint_max_hop");
  BAD_OPTION(MISUSE_NUMBER, waypoint_max_hop, -1.0, MOFB_EINVAL, "waypoint_max_hop");
  BAD_OPTION(MISUSE_NUMBER, waypoint_radius, NAN, MOFB_EINVAL, "waypoint_radius");
  BAD_OPTION(MISUSE_LENGTH, waypoint_checks, 100000u, MOFB_ERANGE, "waypoint_checks");
  BAD_OPTION(MISUSE_LENGTH, search_children, 0xFFFFFFFFu, MOFB_ERANGE, "search_children");
  BAD_OPTION(MISUSE_LENGTH, search_parents, 0xFFFFFFFFu, MOFB_ERANGE, "search_parents");
  o = small_options();
  o.strategy = MOFB_CANDIDATES_ADAPTIVE;
  o.subset_size = 96;
  MISUSE(MISUSE_VALUE, mofb_job_create(&job, g_agent, g_env, &o), MOFB_EINVAL, "subset_size");
  o.subset_size = 0;
  o.prescore_horizon = 5;
  MISUSE(MISUSE_VALUE, mofb_job_create(&job, g_agent, g_env, &o), MOFB_EINVAL, "prescore_horizon");
#undef BAD_OPTION
  assert_null(job);
  mofb_env_destroy(ftn);
  mofb_env_destroy(mirrored);
  MISUSE_SAFE(MISUSE_NULL, mofb_job_destroy(NULL), (mofb_job_destroy(NULL), 1));
}

static void preferences(void **state) {
  mofb_job *job = new_job();
  const uint32_t out_of_range[] = {2}, repeated[] = {1, 1}, three[] = {0, 1, 0};
  const double w[] = {0.5, 0.5, 1.0, 0.0};
  const double w_negative[] = {0.5, -0.5, 1.0, 0.0}, w_nan[] = {NAN, 0.5, 1.0, 0.0};
  const double w_inf[] = {0.5, 0.5, INFINITY, 0.0}, w_zero_row[] = {0.5, 0.5, 0.0, 0.0};
  const double ref[] = {0.0, -25.0}, ref_nan[] = {0.0, NAN}, ref_inf[] = {-INFINITY, 0.0};
  (void)state;
  MISUSE(MISUSE_NULL, mofb_job_set_objectives(NULL, NULL, 0), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_set_objectives(job, NULL, 1), MOFB_EINVAL, "indices is NULL");
  MISUSE(MISUSE_VALUE, mofb_job_set_objectives(job, out_of_range, 1), MOFB_ERANGE, "2");
  MISUSE(MISUSE_VALUE, mofb_job_set_objectives(job, repeated, 2), MOFB_EINVAL, "1");
  MISUSE(MISUSE_LENGTH, mofb_job_set_objectives(job, three, 3), MOFB_ERANGE, "count is 3");
  MISUSE(MISUSE_LENGTH, mofb_job_set_objectives(job, three, HUGE_LEN), MOFB_ERANGE, "count is");

  MISUSE(MISUSE_NULL, mofb_job_set_weights(NULL, w, 4, 2), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_set_weights(job, NULL, 4, 2), MOFB_EINVAL, "weights is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_set_weights(job, w, 4, 0), MOFB_ERANGE, "num_weights is 0");
  MISUSE(MISUSE_LENGTH, mofb_job_set_weights(job, w, 3, 2), MOFB_ERANGE, "weights_len is 3");
  MISUSE(MISUSE_LENGTH, mofb_job_set_weights(job, w, 4, HUGE_LEN), MOFB_ERANGE, "above the limit");
  MISUSE(MISUSE_NUMBER, mofb_job_set_weights(job, w_negative, 4, 2), MOFB_EINVAL,
         "weights[1] is negative");
  MISUSE(MISUSE_NUMBER, mofb_job_set_weights(job, w_nan, 4, 2), MOFB_EINVAL,
         "weights[0] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_job_set_weights(job, w_inf, 4, 2), MOFB_EINVAL,
         "weights[2] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_job_set_weights(job, w_zero_row, 4, 2), MOFB_EINVAL, "zero");

  MISUSE(MISUSE_NULL, mofb_job_generate_weights(NULL, MOFB_WEIGHTS_RANDOM, 4, 0), MOFB_EINVAL,
         "job is NULL");
  MISUSE(MISUSE_VALUE, mofb_job_generate_weights(job, 3, 4, 0), MOFB_EINVAL,
         "not a mofb_weight_scheme");
  MISUSE(MISUSE_VALUE, mofb_job_generate_weights(job, -1, 4, 0), MOFB_EINVAL,
         "not a mofb_weight_scheme");
  MISUSE(MISUSE_LENGTH, mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 1, 0),
         MOFB_ERANGE, "count is 1");
  MISUSE(MISUSE_LENGTH, mofb_job_generate_weights(job, MOFB_WEIGHTS_SIMPLEX_LATTICE, 0, 0),
         MOFB_ERANGE, "count (divisions) is 0");
  MISUSE(MISUSE_LENGTH, mofb_job_generate_weights(job, MOFB_WEIGHTS_RANDOM, 0, 0), MOFB_ERANGE,
         "count is 0");
  MISUSE(MISUSE_LENGTH, mofb_job_generate_weights(job, MOFB_WEIGHTS_RANDOM, 0xFFFFFFFFu, 0),
         MOFB_ERANGE, "above the limit");
  MISUSE(MISUSE_LENGTH, mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 0xFFFFFFFFu, 0),
         MOFB_ERANGE, "above the limit");

  MISUSE(MISUSE_NULL, mofb_job_set_utility(NULL, MOFB_UTILITY_LINEAR, NULL, 0), MOFB_EINVAL,
         "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_set_utility(job, MOFB_UTILITY_CHEBYSHEV, NULL, 2), MOFB_EINVAL,
         "reference is NULL");
  MISUSE(MISUSE_VALUE, mofb_job_set_utility(job, 2, NULL, 0), MOFB_EINVAL,
         "not a mofb_utility_kind");
  MISUSE(MISUSE_LENGTH, mofb_job_set_utility(job, MOFB_UTILITY_LINEAR, ref, 2), MOFB_EINVAL,
         "reference_len must be 0");
  MISUSE(MISUSE_LENGTH, mofb_job_set_utility(job, MOFB_UTILITY_CHEBYSHEV, ref, 1), MOFB_ERANGE,
         "reference_len is 1");
  MISUSE(MISUSE_LENGTH, mofb_job_set_utility(job, MOFB_UTILITY_CHEBYSHEV, ref, HUGE_LEN),
         MOFB_ERANGE, "reference_len");
  MISUSE(MISUSE_NUMBER, mofb_job_set_utility(job, MOFB_UTILITY_CHEBYSHEV, ref_nan, 2), MOFB_EINVAL,
         "reference[1] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_job_set_utility(job, MOFB_UTILITY_CHEBYSHEV, ref_inf, 2), MOFB_EINVAL,
         "reference[0] is not finite");

  MISUSE(MISUSE_NULL, mofb_job_set_utility_fn(NULL, NULL, NULL), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_set_utility_fn(job, NULL, NULL), MOFB_EINVAL, "fn is NULL");

  MISUSE(MISUSE_NULL, mofb_job_set_search_budget(NULL, 1000), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_VALUE, mofb_job_set_search_budget(job, 1000), MOFB_EINVAL, "adaptive strategy");
  MISUSE(MISUSE_NULL, mofb_job_set_hv_reference(NULL, ref, 2), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_set_hv_reference(job, NULL, 2), MOFB_EINVAL, "ref is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_set_hv_reference(job, ref, 1), MOFB_ERANGE, "len is 1");
  MISUSE(MISUSE_LENGTH, mofb_job_set_hv_reference(job, ref, HUGE_LEN), MOFB_ERANGE, "len");
  MISUSE(MISUSE_NUMBER, mofb_job_set_hv_reference(job, ref_nan, 2), MOFB_EINVAL,
         "ref[1] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_job_set_hv_reference(job, ref_inf, 2), MOFB_EINVAL,
         "ref[0] is not finite");
  mofb_job_destroy(job);
}

/* Every result function before the job has run. */
static void results_before_a_run(void **state) {
  mofb_job *job = new_job();
  uint32_t objectives[2];
  double values[64];
  size_t n;
  uint64_t hops = 0;
  mofb_front_metrics metrics = MOFB_FRONT_METRICS_INIT;
  (void)state;
  MISUSE(MISUSE_ORDER, mofb_job_get_objectives(objectives, 2, job), MOFB_ESTATE, "has not run yet");
  MISUSE(MISUSE_ORDER, mofb_job_get_weights(values, 22, job), MOFB_ESTATE, "has not run yet");
  MISUSE(MISUSE_ORDER, mofb_job_get_selection(NULL, 0, NULL, 0, NULL, 0, job), MOFB_ESTATE,
         "has not run yet");
  MISUSE(MISUSE_ORDER, mofb_job_get_route(&hops, NULL, 0, NULL, 0, NULL, 0, job, 0), MOFB_ESTATE,
         "has not run yet");
  MISUSE(MISUSE_ORDER, mofb_job_get_front(NULL, 0, &n, job, MOFB_FRONT_SELECTED), MOFB_ESTATE,
         "has not run yet");
  MISUSE(MISUSE_ORDER, mofb_job_get_metrics(&metrics, job, MOFB_FRONT_ARCHIVE), MOFB_ESTATE,
         "has not run yet");
  MISUSE(MISUSE_ORDER, mofb_job_get_hv_reference(values, 2, job), MOFB_ESTATE, "has not run yet");
  MISUSE(MISUSE_ORDER, mofb_job_export(job, "/tmp/mofb-misuse.json", MOFB_EXPORT_JSON), MOFB_ESTATE,
         "has not run yet");
  /* Waiting or cancelling with no run is a documented no-op; a never-run job has no error. */
  MISUSE_SAFE(MISUSE_ORDER, mofb_job_wait(job), mofb_job_wait(job) == MOFB_OK);
  MISUSE_SAFE(MISUSE_ORDER, mofb_job_cancel(job), mofb_job_cancel(job) == MOFB_OK);
  MISUSE_SAFE(MISUSE_ORDER, mofb_job_error(job), strcmp(mofb_job_error(job), "") == 0);
  MISUSE_SAFE(MISUSE_NULL, mofb_job_error(NULL), strcmp(mofb_job_error(NULL), "") == 0);
  /* The cancel above does not stick: the next run completes. */
  expect_ok(mofb_job_run(job, NULL, NULL));
  mofb_job_destroy(job);
}

static void results_after_a_run(void **state) {
  mofb_job *job = succeeded_job();
  uint32_t objectives[3];
  double values[64], ref[3];
  uint64_t hops = 99, budgets[4];
  size_t n = 0;
  mofb_front_metrics metrics = MOFB_FRONT_METRICS_INIT;
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  mofb_job_progress progress = MOFB_JOB_PROGRESS_INIT;
  (void)state;
  /* 11 default weights, 2 objectives, z_dim 8, reward_dim 2. */
  MISUSE(MISUSE_NULL, mofb_job_get_objectives(NULL, 2, job), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_objectives(objectives, 2, NULL), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_get_objectives(objectives, 3, job), MOFB_ERANGE, "out_len is 3");
  MISUSE(MISUSE_LENGTH, mofb_job_get_objectives(objectives, 0, job), MOFB_ERANGE, "out_len is 0");

  MISUSE(MISUSE_NULL, mofb_job_get_weights(NULL, 22, job), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_weights(values, 22, NULL), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_get_weights(values, 21, job), MOFB_ERANGE, "out_len is 21");
  MISUSE(MISUSE_LENGTH, mofb_job_get_weights(values, HUGE_LEN, job), MOFB_ERANGE, "out_len");

  MISUSE(MISUSE_NULL, mofb_job_get_selection(NULL, 0, NULL, 0, NULL, 0, NULL), MOFB_EINVAL,
         "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_selection(NULL, 11 * Z_DIM, NULL, 0, NULL, 0, job), MOFB_EINVAL,
         "latents_out is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_selection(NULL, 0, NULL, 22, NULL, 0, job), MOFB_EINVAL,
         "estimated_out is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_selection(NULL, 0, NULL, 0, NULL, 22, job), MOFB_EINVAL,
         "evaluated_out is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_get_selection(values, 8, NULL, 0, NULL, 0, job), MOFB_ERANGE,
         "latents_len is 8");
  MISUSE(MISUSE_LENGTH, mofb_job_get_selection(NULL, 0, values, 21, NULL, 0, job), MOFB_ERANGE,
         "estimated_len is 21");
  MISUSE(MISUSE_LENGTH, mofb_job_get_selection(NULL, 0, NULL, 0, values, HUGE_LEN, job),
         MOFB_ERANGE, "evaluated_len");

  /* The fixture's job has no waypoint candidates: every route has 0 hops. */
  MISUSE(MISUSE_NULL, mofb_job_get_route(NULL, NULL, 0, NULL, 0, NULL, 0, job, 0), MOFB_EINVAL,
         "num_hops is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_route(&hops, NULL, 0, NULL, 0, NULL, 0, NULL, 0), MOFB_EINVAL,
         "job is NULL");
  MISUSE(MISUSE_VALUE, mofb_job_get_route(&hops, NULL, 0, NULL, 0, NULL, 0, job, 11), MOFB_ERANGE,
         "weight 11 is not below the 11 weights");
  MISUSE(MISUSE_VALUE, mofb_job_get_route(&hops, NULL, 0, NULL, 0, NULL, 0, job, UINT64_MAX),
         MOFB_ERANGE, "weight");
  MISUSE(MISUSE_LENGTH, mofb_job_get_route(&hops, values, 8, NULL, 0, NULL, 0, job, 0), MOFB_ERANGE,
         "latents_len is 8, expected 0");
  MISUSE(MISUSE_LENGTH, mofb_job_get_route(&hops, NULL, 0, values, HUGE_LEN, NULL, 0, job, 0),
         MOFB_ERANGE, "waypoints_len");
  MISUSE(MISUSE_LENGTH, mofb_job_get_route(&hops, NULL, 0, NULL, 0, budgets, 1, job, 0),
         MOFB_ERANGE, "budgets_len is 1, expected 0");
  assert_int_equal(hops, 0);
  MISUSE(MISUSE_NULL, mofb_job_get_front(values, 64, NULL, job, MOFB_FRONT_SELECTED), MOFB_EINVAL,
         "num_points is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_front(values, 64, &n, NULL, MOFB_FRONT_SELECTED), MOFB_EINVAL,
         "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_front(NULL, 64, &n, job, MOFB_FRONT_SELECTED), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_get_front(values, 1, &n, job, MOFB_FRONT_ARCHIVE), MOFB_ERANGE,
         "out_len is 1, need");
  assert_true(n >= 1); /* the count is reported even so */
  MISUSE(MISUSE_VALUE, mofb_job_get_front(values, 64, &n, job, 2), MOFB_EINVAL,
         "not a mofb_front_kind");
  MISUSE(MISUSE_VALUE, mofb_job_get_front(values, 64, &n, job, -1), MOFB_EINVAL,
         "not a mofb_front_kind");

  MISUSE(MISUSE_NULL, mofb_job_get_metrics(NULL, job, MOFB_FRONT_SELECTED), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_metrics(&metrics, NULL, MOFB_FRONT_SELECTED), MOFB_EINVAL,
         "job is NULL");
  MISUSE(MISUSE_VALUE, mofb_job_get_metrics(&metrics, job, 7), MOFB_EINVAL,
         "not a mofb_front_kind");
  metrics.struct_size = 0;
  MISUSE(MISUSE_VERSION, mofb_job_get_metrics(&metrics, job, MOFB_FRONT_SELECTED), MOFB_EVERSION,
         "struct_size");
  metrics.struct_size = 6;
  MISUSE(MISUSE_VERSION, mofb_job_get_metrics(&metrics, job, MOFB_FRONT_SELECTED), MOFB_EVERSION,
         "struct_size");

  MISUSE(MISUSE_NULL, mofb_job_get_hv_reference(NULL, 2, job), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_hv_reference(ref, 2, NULL), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_get_hv_reference(ref, 3, job), MOFB_ERANGE, "out_len is 3");

  MISUSE(MISUSE_NULL, mofb_job_get_info(NULL, job), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_info(&info, NULL), MOFB_EINVAL, "job is NULL");
  info.struct_size = 0;
  MISUSE(MISUSE_VERSION, mofb_job_get_info(&info, job), MOFB_EVERSION, "struct_size");
  info.struct_size = 4;
  MISUSE(MISUSE_VERSION, mofb_job_get_info(&info, job), MOFB_EVERSION, "struct_size");

  MISUSE(MISUSE_NULL, mofb_job_get_progress(NULL, job), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_job_get_progress(&progress, NULL), MOFB_EINVAL, "job is NULL");
  progress.struct_size = 2;
  MISUSE(MISUSE_VERSION, mofb_job_get_progress(&progress, job), MOFB_EVERSION, "struct_size");

  MISUSE(MISUSE_NULL, mofb_job_export(NULL, "/tmp/x.json", MOFB_EXPORT_JSON), MOFB_EINVAL,
         "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_export(job, NULL, MOFB_EXPORT_JSON), MOFB_EINVAL, "path is NULL");
  MISUSE(MISUSE_VALUE, mofb_job_export(job, "", MOFB_EXPORT_JSON), MOFB_EINVAL, "path is empty");
  MISUSE(MISUSE_VALUE, mofb_job_export(job, "/tmp/x.json", 3), MOFB_EINVAL,
         "not a mofb_export_format");
  MISUSE(MISUSE_IO, mofb_job_export(job, MISUSE_MISSING_PATH, MOFB_EXPORT_CSV), MOFB_EIO,
         MISUSE_MISSING_PATH);
  MISUSE(MISUSE_IO, mofb_job_export(job, "/tmp", MOFB_EXPORT_JSON), MOFB_EIO, "/tmp");
  MISUSE(MISUSE_IO, mofb_job_export(job, MISUSE_MISSING_PATH, MOFB_EXPORT_HTML), MOFB_EIO,
         MISUSE_MISSING_PATH);

  MISUSE(MISUSE_NULL, mofb_job_run(NULL, NULL, NULL), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_start(NULL, NULL, NULL), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_wait(NULL), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_cancel(NULL), MOFB_EINVAL, "job is NULL");
  mofb_job_destroy(job);
}

/* --- A run held in progress: what may and may not be called meanwhile ------------------- */

struct gate {
  int entered; /* __atomic builtins: the progress callback runs on the job's thread */
  int release;
};

static int hold_progress(const mofb_job_progress *progress, void *user_data) {
  struct gate *gate = (struct gate *)user_data;
  const struct timespec pause = {0, 1000000};
  (void)progress;
  __atomic_store_n(&gate->entered, 1, __ATOMIC_RELEASE);
  while (!__atomic_load_n(&gate->release, __ATOMIC_ACQUIRE)) nanosleep(&pause, NULL);
  return 0;
}

static double linear_utility(const double *returns, const double *weight, size_t n,
                             void *user_data) {
  double u = 0.0;
  size_t i;
  (void)user_data;
  for (i = 0; i < n; ++i) u += returns[i] * weight[i];
  return u;
}

static void while_running(void **state) {
  mofb_job *job = new_job();
  struct gate gate = {0, 0};
  const struct timespec pause = {0, 1000000};
  const uint32_t objectives[] = {0, 1};
  const double w[] = {0.5, 0.5}, ref[] = {0.0, -25.0};
  double values[64];
  size_t n;
  mofb_front_metrics metrics = MOFB_FRONT_METRICS_INIT;
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  mofb_job_progress progress = MOFB_JOB_PROGRESS_INIT;
  uint32_t out_objectives[2];
  (void)state;
  expect_ok(mofb_job_start(job, hold_progress, &gate));
  while (!__atomic_load_n(&gate.entered, __ATOMIC_ACQUIRE)) nanosleep(&pause, NULL);

  MISUSE(MISUSE_ORDER, mofb_job_run(job, NULL, NULL), MOFB_ESTATE, "already running");
  MISUSE(MISUSE_ORDER, mofb_job_start(job, NULL, NULL), MOFB_ESTATE, "already running");
  MISUSE(MISUSE_ORDER, mofb_job_set_objectives(job, objectives, 2), MOFB_ESTATE, "running");
  MISUSE(MISUSE_ORDER, mofb_job_set_weights(job, w, 2, 1), MOFB_ESTATE, "running");
  MISUSE(MISUSE_ORDER, mofb_job_generate_weights(job, MOFB_WEIGHTS_RANDOM, 3, 0), MOFB_ESTATE,
         "running");
  MISUSE(MISUSE_ORDER, mofb_job_set_utility(job, MOFB_UTILITY_LINEAR, NULL, 0), MOFB_ESTATE,
         "running");
  MISUSE(MISUSE_ORDER, mofb_job_set_utility_fn(job, linear_utility, NULL), MOFB_ESTATE, "running");
  MISUSE(MISUSE_ORDER, mofb_job_set_hv_reference(job, ref, 2), MOFB_ESTATE, "running");
  MISUSE(MISUSE_ORDER, mofb_job_set_search_budget(job, 1000), MOFB_ESTATE, "running");
  MISUSE(MISUSE_ORDER, mofb_job_get_objectives(out_objectives, 2, job), MOFB_ESTATE, "running");
  MISUSE(MISUSE_ORDER, mofb_job_get_weights(values, 22, job), MOFB_ESTATE, "running");
  MISUSE(MISUSE_ORDER, mofb_job_get_selection(NULL, 0, NULL, 0, NULL, 0, job), MOFB_ESTATE,
         "running");
  MISUSE(MISUSE_ORDER, mofb_job_get_front(NULL, 0, &n, job, MOFB_FRONT_SELECTED), MOFB_ESTATE,
         "running");
  MISUSE(MISUSE_ORDER, mofb_job_get_metrics(&metrics, job, MOFB_FRONT_SELECTED), MOFB_ESTATE,
         "running");
  MISUSE(MISUSE_ORDER, mofb_job_get_hv_reference(values, 2, job), MOFB_ESTATE, "running");
  MISUSE(MISUSE_ORDER, mofb_job_export(job, "/tmp/mofb-misuse.json", MOFB_EXPORT_JSON), MOFB_ESTATE,
         "running");
  MISUSE(MISUSE_ORDER, mofb_job_plan(NULL, NULL, NULL, job, NULL, NULL), MOFB_ESTATE, "running");
  MISUSE(MISUSE_ORDER, mofb_job_evaluate_range(job, 0, 0, NULL, NULL), MOFB_ESTATE, "plan");
  /* A job borrows its agent: changing the agent while the job exists is refused. */
  MISUSE(MISUSE_ORDER, mofb_agent_train(g_agent, g_env, 10, 0, NULL, NULL), MOFB_ESTATE,
         "borrowed by 1 extraction job");
  /* These are allowed while it runs. */
  MISUSE_SAFE(MISUSE_ORDER, mofb_job_get_info(&info, job),
              mofb_job_get_info(&info, job) == MOFB_OK && info.state == MOFB_JOB_RUNNING);
  MISUSE_SAFE(MISUSE_ORDER, mofb_job_get_progress(&progress, job),
              mofb_job_get_progress(&progress, job) == MOFB_OK);
  MISUSE_SAFE(MISUSE_ORDER, mofb_job_error(job), strcmp(mofb_job_error(job), "") == 0);

  __atomic_store_n(&gate.release, 1, __ATOMIC_RELEASE);
  expect_ok(mofb_job_wait(job));
  /* Nothing refused above changed the job: its results are those of the default weights. */
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.state, MOFB_JOB_SUCCEEDED);
  assert_int_equal(info.num_weights, 11);
  mofb_job_destroy(job);
}

/* --- Failing and cancelling callbacks ------------------------------------------------------ */

static int cancel_at_once(const mofb_job_progress *progress, void *user_data) {
  (void)progress;
  (void)user_data;
  return 1;
}

static double nan_utility(const double *returns, const double *weight, size_t n, void *user_data) {
  (void)returns;
  (void)weight;
  (void)n;
  (void)user_data;
  return NAN;
}

static int stop_planning(const mofb_job_progress *progress, void *user_data) {
  (void)progress;
  (void)user_data;
  return 1;
}

/* Sharding: the plan, its ranges and the exchanged values (a plan of several chunks). */
static void sharding(void **state) {
  mofb_job_options o = small_options();
  mofb_job *job = NULL;
  uint64_t n = 0, chunk = 0, width = 0, first = 0, count = 0;
  double values[16] = {0}, z[64];
  (void)state;
  o.gaussian_count = 600;
  expect_ok(mofb_job_create(&job, g_agent, g_env, &o));
  MISUSE(MISUSE_NULL, mofb_job_plan(&n, &chunk, &width, NULL, NULL, NULL), MOFB_EINVAL,
         "job is NULL");
  MISUSE(MISUSE_ORDER, mofb_job_shard_range(&first, &count, job, 0, 1), MOFB_ESTATE, "no plan");
  MISUSE(MISUSE_ORDER, mofb_job_evaluate_range(job, 0, 1, NULL, NULL), MOFB_ESTATE, "no plan");
  MISUSE(MISUSE_ORDER, mofb_job_export_range(values, 5, job, 0, 1), MOFB_ESTATE, "no plan");
  MISUSE(MISUSE_ORDER, mofb_job_import_range(job, 0, 1, values, 5), MOFB_ESTATE, "no plan");
  MISUSE(MISUSE_ORDER, mofb_job_get_plan_latents(z, 8, job, 0, 1), MOFB_ESTATE, "no plan");
  MISUSE(MISUSE_CALLBACK, mofb_job_plan(&n, NULL, NULL, job, stop_planning, NULL), MOFB_ECANCELED,
         "cancelled");
  expect_ok(mofb_job_plan(&n, &chunk, &width, job, NULL, NULL));
  assert_true(n > chunk && width == 5);
  MISUSE(MISUSE_NULL, mofb_job_shard_range(&first, &count, NULL, 0, 1), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_shard_range(&first, NULL, job, 0, 1), MOFB_EINVAL,
         "count_out is NULL");
  MISUSE(MISUSE_VALUE, mofb_job_shard_range(&first, &count, job, 3, 3), MOFB_ERANGE,
         "shard 3 is not below num_shards 3");
  MISUSE(MISUSE_LENGTH, mofb_job_shard_range(&first, &count, job, 0, 0), MOFB_EINVAL,
         "num_shards is 0");
  MISUSE(MISUSE_NULL, mofb_job_evaluate_range(NULL, 0, 1, NULL, NULL), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_evaluate_range(job, 0, n + 1, NULL, NULL), MOFB_ERANGE,
         "beyond the plan");
  MISUSE(MISUSE_LENGTH, mofb_job_evaluate_range(job, UINT64_MAX, UINT64_MAX, NULL, NULL),
         MOFB_ERANGE, "beyond the plan");
  MISUSE(MISUSE_VALUE, mofb_job_evaluate_range(job, 1, chunk, NULL, NULL), MOFB_ERANGE,
         "whole chunks");
  MISUSE(MISUSE_CALLBACK, mofb_job_evaluate_range(job, 0, chunk, stop_planning, NULL),
         MOFB_ECANCELED, "cancelled");
  MISUSE(MISUSE_ORDER, mofb_job_export_range(values, 5, job, 0, 1), MOFB_ESTATE,
         "has not been evaluated"); /* the cancelled range kept nothing */
  MISUSE(MISUSE_NULL, mofb_job_export_range(NULL, 5, job, 0, 1), MOFB_EINVAL, "values_out");
  MISUSE(MISUSE_NULL, mofb_job_export_range(values, 5, NULL, 0, 1), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_export_range(values, 4, job, 0, 1), MOFB_ERANGE, "values_len");
  MISUSE(MISUSE_LENGTH, mofb_job_export_range(values, HUGE_LEN, job, 0, 1), MOFB_ERANGE,
         "values_len");
  MISUSE(MISUSE_NULL, mofb_job_import_range(NULL, 0, 1, values, 5), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_NULL, mofb_job_import_range(job, 0, 1, NULL, 5), MOFB_EINVAL, "values is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_import_range(job, 0, 1, values, 6), MOFB_ERANGE, "values_len");
  MISUSE(MISUSE_LENGTH, mofb_job_import_range(job, n, 1, values, 5), MOFB_ERANGE,
         "beyond the plan");
  values[1] = INFINITY;
  MISUSE(MISUSE_NUMBER, mofb_job_import_range(job, 0, 1, values, 5), MOFB_EINVAL,
         "values[1] is not finite");
  values[1] = 0.0;
  values[4] = 0.5;
  MISUSE(MISUSE_NUMBER, mofb_job_import_range(job, 0, 1, values, 5), MOFB_EINVAL,
         "values[4] = 0.5");
  MISUSE(MISUSE_NULL, mofb_job_get_plan_latents(NULL, 8, job, 0, 1), MOFB_EINVAL, "z_out");
  MISUSE(MISUSE_NULL, mofb_job_get_plan_latents(z, 8, NULL, 0, 1), MOFB_EINVAL, "job is NULL");
  MISUSE(MISUSE_LENGTH, mofb_job_get_plan_latents(z, 7, job, 0, 1), MOFB_ERANGE, "z_len");
  MISUSE(MISUSE_LENGTH, mofb_job_get_plan_latents(z, 8, job, n, 1), MOFB_ERANGE, "beyond the plan");
  /* New preferences make the plan stale. */
  expect_ok(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 5, 0));
  MISUSE(MISUSE_ORDER, mofb_job_import_range(job, 0, 1, values, 5), MOFB_ESTATE, "no plan");
  mofb_job_destroy(job);
}

static void failing_callbacks(void **state) {
  mofb_job *job = new_job();
  double values[22];
  (void)state;
  MISUSE(MISUSE_CALLBACK, mofb_job_run(job, cancel_at_once, NULL), MOFB_ECANCELED, "cancel");
  assert_true(strstr(mofb_job_error(job), "cancel") != NULL);
  MISUSE(MISUSE_ORDER, mofb_job_get_weights(values, 22, job), MOFB_ESTATE, "did not succeed");
  expect_ok(mofb_job_start(job, cancel_at_once, NULL));
  MISUSE(MISUSE_CALLBACK, mofb_job_wait(job), MOFB_ECANCELED, "cancel");
  expect_ok(mofb_job_set_utility_fn(job, nan_utility, NULL));
  MISUSE(MISUSE_CALLBACK, mofb_job_run(job, NULL, NULL), MOFB_ECALLBACK, "utility");
  assert_true(strstr(mofb_job_error(job), "utility") != NULL);
  /* The job recovers once given a sound utility. */
  expect_ok(mofb_job_set_utility_fn(job, linear_utility, NULL));
  expect_ok(mofb_job_run(job, NULL, NULL));
  mofb_job_destroy(job);
}

/* --- Lifetimes: what the job keeps alive -------------------------------------------------- */

static void lifetimes(void **state) {
  mofb_job *job = NULL, *second = NULL;
  mofb_agent *agent = misuse_trained_agent();
  mofb_env *env = misuse_env("dst-convex");
  const mofb_job_options o = small_options();
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  (void)state;
  expect_ok(mofb_job_create(&job, agent, env, &o));
  expect_ok(mofb_job_create(&second, agent, env, &o));
  MISUSE(MISUSE_ORDER, mofb_agent_train(agent, env, 10, 0, NULL, NULL), MOFB_ESTATE,
         "borrowed by 2 extraction jobs");
  MISUSE(MISUSE_ORDER, mofb_agent_train_offline(agent, 10, 0, NULL, NULL), MOFB_ESTATE, "borrowed");
  MISUSE(MISUSE_ORDER, mofb_agent_set_param(agent, "learning_rate_f", 1e-3), MOFB_ESTATE,
         "borrowed");
  mofb_job_destroy(second);
  /* Destroying the agent's and the environment's handles before the job is safe: the job
   * holds what it uses. */
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.state, MOFB_JOB_SUCCEEDED);
  mofb_job_destroy(job);

  /* A user-defined environment without a clone callback is used in place: the job keeps it
   * alive after its handle is destroyed, and releases it (its destroy callback) last. */
  {
    int destroyed = 0;
    mofb_env *custom = misuse_custom_env_counted(4, &destroyed);
    mofb_agent_options ao = MOFB_AGENT_OPTIONS_INIT;
    ao.encoding = MOFB_ENCODING_RAW;
    ao.z_dim = 4;
    ao.f_hidden = ao.b_hidden = 8;
    expect_ok(mofb_agent_create(&agent, custom, &ao));
    expect_ok(mofb_agent_set_param(agent, "batch_size", 8));
    expect_ok(mofb_agent_set_param(agent, "random_steps", 20));
    expect_ok(mofb_agent_train(agent, custom, 100, 0, NULL, NULL));
    expect_ok(mofb_job_create(&job, agent, custom, &o));
    mofb_env_destroy(custom);
    mofb_agent_destroy(agent);
    assert_int_equal(destroyed, 0);
    expect_ok(mofb_job_run(job, NULL, NULL));
    mofb_job_destroy(job);
    assert_int_equal(destroyed, 1);
  }
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(options_init_and_create), cmocka_unit_test(preferences),
    cmocka_unit_test(results_before_a_run),    cmocka_unit_test(results_after_a_run),
    cmocka_unit_test(while_running),           cmocka_unit_test(sharding),
    cmocka_unit_test(failing_callbacks),       cmocka_unit_test(lifetimes),
};

const struct misuse_group misuse_job_group = {"misuse: extraction jobs", tests,
                                              MISUSE_ARRAY_LEN(tests), group_setup, group_teardown};
