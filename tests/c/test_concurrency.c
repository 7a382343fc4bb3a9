/*
 * What is safe to do from several threads (docs/conventions.md, "Threads"), exercised with real
 * threads so that ThreadSanitizer (scripts/test-sanitizers.sh) can check it:
 *  - many extraction jobs on one shared agent, each job and environment used by one thread,
 *    give the same results as the same jobs run one after another;
 *  - queries (act, q_values, embed) on that agent from several threads while jobs run;
 *  - mofb_job_cancel racing a background run's completion, at every kind of moment;
 *  - a progress callback that itself calls into the library, including cancelling its job;
 *  - training on the agent's own threads (its chunked products) equals training on one.
 */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <pthread.h>
#include <stdlib.h>
#include <time.h>

#include "agent_fixture.h"
#include "expect.h"

#define JOBS 4
#define WEIGHTS 11
#define MAX_POINTS 64

static mofb_agent *g_agent;

static int setup(void **state) {
  const agent_fixture f = {.encoding = MOFB_ENCODING_SCALED,
                           .z_dim = 16,
                           .hidden = 32,
                           .seed = 3,
                           .batch_size = 32,
                           .random_steps = 500,
                           .steps = 2000};
  (void)state;
  g_agent = agent_fixture_train(&f);
  return 0;
}

static int teardown(void **state) {
  (void)state;
  mofb_agent_destroy(g_agent);
  return 0;
}

static const char *const kLayouts[JOBS] = {"dst-convex", "dst-concave", "dst-mirrored",
                                           "dst-concave"};

typedef struct job_run {
  const char *layout;
  uint64_t seed;
  uint32_t threads;
  mofb_status status;
  size_t points;
  double front[2 * MAX_POINTS];
} job_run;

/* One whole extraction with its own environment and job: what each thread does. */
static void *run_job(void *arg) {
  job_run *r = (job_run *)arg;
  mofb_env *env = NULL;
  mofb_job *job = NULL;
  mofb_job_options opts = MOFB_JOB_OPTIONS_INIT;
  opts.pool_episodes = 16;
  opts.gaussian_count = 256;
  opts.seed = r->seed;
  opts.num_threads = r->threads;
  r->status = mofb_env_create(&env, r->layout, NULL);
  if (r->status == MOFB_OK) r->status = mofb_job_create(&job, g_agent, env, &opts);
  if (r->status == MOFB_OK)
    r->status = mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, WEIGHTS, 0);
  if (r->status == MOFB_OK) r->status = mofb_job_run(job, NULL, NULL);
  if (r->status == MOFB_OK) {
    r->status = mofb_job_get_front(r->front, 2 * MAX_POINTS, &r->points, job, MOFB_FRONT_ARCHIVE);
  }
  mofb_job_destroy(job);
  mofb_env_destroy(env);
  return NULL;
}

typedef struct query_load {
  int stop; /* read and written with __atomic builtins: the test itself must be race-free */
  unsigned long queries;
  mofb_status status;
} query_load;

/* Queries the shared agent in a loop until told to stop. */
static void *query_agent(void *arg) {
  query_load *q = (query_load *)arg;
  double obs[4] = {0.0, 0.0, 0.3, 0.2}, z[32], qv[8];
  int32_t actions[2];
  while (!__atomic_load_n(&q->stop, __ATOMIC_ACQUIRE) && q->status == MOFB_OK) {
    q->status = mofb_agent_embed(z, 32, g_agent, obs, 4, 2);
    if (q->status == MOFB_OK) q->status = mofb_agent_act(actions, 2, g_agent, obs, 4, z, 32);
    if (q->status == MOFB_OK) q->status = mofb_agent_q_values(qv, 8, g_agent, obs, 4, z, 32, 2);
    q->queries += 1;
  }
  return NULL;
}

static void test_jobs_on_a_shared_agent_match_sequential_runs(void **state) {
  job_run sequential[JOBS], parallel[JOBS];
  pthread_t threads[JOBS], queriers[2];
  query_load load[2];
  int i;
  (void)state;
  for (i = 0; i < JOBS; ++i) {
    memset(&sequential[i], 0, sizeof sequential[i]);
    sequential[i].layout = kLayouts[i];
    sequential[i].seed = (uint64_t)i;
    sequential[i].threads = 1;
    run_job(&sequential[i]);
    expect_ok(sequential[i].status);
    parallel[i] = sequential[i];
    parallel[i].points = 0;
    parallel[i].threads = (uint32_t)(1 + i % 2); /* some jobs use threads of their own */
  }
  for (i = 0; i < 2; ++i) {
    memset(&load[i], 0, sizeof load[i]);
    assert_int_equal(pthread_create(&queriers[i], NULL, query_agent, &load[i]), 0);
  }
  for (i = 0; i < JOBS; ++i)
    assert_int_equal(pthread_create(&threads[i], NULL, run_job, &parallel[i]), 0);
  for (i = 0; i < JOBS; ++i) assert_int_equal(pthread_join(threads[i], NULL), 0);
  for (i = 0; i < 2; ++i) {
    __atomic_store_n(&load[i].stop, 1, __ATOMIC_RELEASE);
    assert_int_equal(pthread_join(queriers[i], NULL), 0);
    expect_ok(load[i].status);
    assert_true(load[i].queries > 0);
  }
  for (i = 0; i < JOBS; ++i) {
    expect_ok(parallel[i].status);
    assert_int_equal(parallel[i].points, sequential[i].points);
    assert_memory_equal(parallel[i].front, sequential[i].front,
                        2 * sequential[i].points * sizeof(double));
  }
  printf(
      "concurrency: %d jobs on one agent in parallel with %lu + %lu queries: identical to "
      "sequential runs\n",
      JOBS, load[0].queries, load[1].queries);
}

static void test_cancel_races_completion(void **state) {
  mofb_env *env = NULL;
  mofb_job_options opts = MOFB_JOB_OPTIONS_INIT;
  unsigned round, ok = 0, canceled = 0;
  long run_us = 0;
  (void)state;
  opts.pool_episodes = 2;
  opts.gaussian_count = 32;
  expect_ok(mofb_env_create(&env, "dst-concave", NULL));
  {
    /* How long one run takes here (instrumented builds are several times slower). */
    mofb_job *probe = NULL;
    struct timespec t0, t1;
    expect_ok(mofb_job_create(&probe, g_agent, env, &opts));
    clock_gettime(CLOCK_MONOTONIC, &t0);
    expect_ok(mofb_job_run(probe, NULL, NULL));
    clock_gettime(CLOCK_MONOTONIC, &t1);
    run_us = (long)((t1.tv_sec - t0.tv_sec) * 1000000L + (t1.tv_nsec - t0.tv_nsec) / 1000L) + 1;
    mofb_job_destroy(probe);
  }
  srand(7);
  for (round = 0; round < 60; ++round) {
    /* A fresh job each round (a finished one would answer from its cache at once), cancelled
     * between 0 and twice a run's duration after it starts: before it runs, while it runs, or
     * after it finished. */
    long wait_us = rand() % (2 * run_us);
    struct timespec pause = {wait_us / 1000000L, (wait_us % 1000000L) * 1000L};
    mofb_job *job = NULL;
    mofb_status status;
    mofb_job_info info = MOFB_JOB_INFO_INIT;
    opts.seed = round;
    expect_ok(mofb_job_create(&job, g_agent, env, &opts));
    expect_ok(mofb_job_start(job, NULL, NULL));
    nanosleep(&pause, NULL);
    expect_ok(mofb_job_cancel(job));
    if (round % 3 == 0) expect_ok(mofb_job_cancel(job)); /* twice is fine */
    status = mofb_job_wait(job);
    assert_true(status == MOFB_OK || status == MOFB_ECANCELED);
    expect_ok(mofb_job_get_info(&info, job));
    assert_int_equal(info.state, status == MOFB_OK ? MOFB_JOB_SUCCEEDED : MOFB_JOB_CANCELED);
    if (status == MOFB_OK)
      ++ok;
    else
      ++canceled;
    expect_ok(mofb_job_cancel(job));                                /* nothing running: a no-op */
    if (round % 5 == 0) expect_ok(mofb_job_run(job, NULL, NULL));   /* still usable */
    if (round % 7 == 0) expect_ok(mofb_job_start(job, NULL, NULL)); /* destroyed running */
    mofb_job_destroy(job);
  }
  mofb_env_destroy(env);
  printf(
      "concurrency: cancel raced 60 background runs of about %ld us: %u completed first, %u "
      "were cancelled\n",
      run_us, ok, canceled);
}

typedef struct reentrant {
  mofb_job *job;
  unsigned calls;
  int cancel_at;
  mofb_status status;
} reentrant;

/* A progress callback that calls into the library: the job's own read-only functions, the
 * shared agent, other objects, and finally cancels its own job. */
static int reentrant_progress(const mofb_job_progress *p, void *user_data) {
  reentrant *r = (reentrant *)user_data;
  mofb_job_progress snapshot = MOFB_JOB_PROGRESS_INIT;
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  mofb_env *other = NULL;
  double obs[2] = {0.0, 0.1}, z[16];
  int32_t action;
  (void)p;
  r->calls += 1;
  if (r->status == MOFB_OK) r->status = mofb_job_get_progress(&snapshot, r->job);
  if (r->status == MOFB_OK) r->status = mofb_job_get_info(&info, r->job);
  if (r->status == MOFB_OK && info.state != MOFB_JOB_RUNNING) r->status = MOFB_EINTERNAL;
  if (r->status == MOFB_OK) r->status = mofb_agent_embed(z, 16, g_agent, obs, 2, 1);
  if (r->status == MOFB_OK) r->status = mofb_agent_act(&action, 1, g_agent, obs, 2, z, 16);
  if (r->status == MOFB_OK) r->status = mofb_env_create(&other, "ftn-5", NULL);
  mofb_env_destroy(other);
  /* Changing the running job's preferences is refused, not a deadlock. */
  if (r->status == MOFB_OK &&
      mofb_job_generate_weights(r->job, MOFB_WEIGHTS_EVENLY_SPACED, 3, 0) != MOFB_ESTATE) {
    r->status = MOFB_EINTERNAL;
  }
  if (r->cancel_at > 0 && (int)r->calls == r->cancel_at) mofb_job_cancel(r->job);
  return 0;
}

static void test_progress_callback_calls_into_the_library(void **state) {
  mofb_env *env = NULL;
  mofb_job_options opts = MOFB_JOB_OPTIONS_INIT;
  reentrant r;
  (void)state;
  opts.pool_episodes = 16;
  opts.gaussian_count = 512;
  expect_ok(mofb_env_create(&env, "dst-convex", NULL));
  memset(&r, 0, sizeof r);
  expect_ok(mofb_job_create(&r.job, g_agent, env, &opts));
  expect_ok(mofb_job_run(r.job, reentrant_progress, &r));
  expect_ok(r.status);
  assert_true(r.calls > 1);
  mofb_job_destroy(r.job);
  /* The same from a background run (a fresh job), cancelling itself from its callback. */
  r.calls = 0;
  r.cancel_at = 2;
  expect_ok(mofb_job_create(&r.job, g_agent, env, &opts));
  expect_ok(mofb_job_start(r.job, reentrant_progress, &r));
  expect_error(mofb_job_wait(r.job), MOFB_ECANCELED, "cancel");
  expect_ok(r.status);
  mofb_job_destroy(r.job);
  mofb_env_destroy(env);
}

/* An agent wide enough that its products are split into chunks across threads. */
static mofb_agent *wide_agent_trained(uint32_t threads) {
  const agent_fixture f = {.encoding = MOFB_ENCODING_SCALED,
                           .z_dim = 32,
                           .hidden = 256,
                           .num_threads = threads,
                           .seed = 11,
                           .batch_size = 64,
                           .random_steps = 100,
                           .steps = 300};
  return agent_fixture_train(&f);
}

static void test_training_on_two_threads_matches_one(void **state) {
  mofb_agent *one = wide_agent_trained(1), *two = wide_agent_trained(2);
  double obs[2 * 8], z[32 * 8], q_one[4 * 8], q_two[4 * 8];
  size_t i;
  (void)state;
  for (i = 0; i < 8; ++i) {
    obs[2 * i] = 0.1 * (double)i;
    obs[2 * i + 1] = 0.05 * (double)i;
  }
  expect_ok(mofb_agent_embed(z, 32 * 8, one, obs, 2 * 8, 8));
  expect_ok(mofb_agent_q_values(q_one, 4 * 8, one, obs, 2 * 8, z, 32 * 8, 8));
  expect_ok(mofb_agent_q_values(q_two, 4 * 8, two, obs, 2 * 8, z, 32 * 8, 8));
  assert_memory_equal(q_one, q_two, sizeof q_one); /* bit-identical */
  mofb_agent_destroy(one);
  mofb_agent_destroy(two);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_jobs_on_a_shared_agent_match_sequential_runs),
      cmocka_unit_test(test_cancel_races_completion),
      cmocka_unit_test(test_progress_callback_calls_into_the_library),
      cmocka_unit_test(test_training_on_two_threads_matches_one),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
