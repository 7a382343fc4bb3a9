/* Status codes, status strings, the thread-local last error and the version macros. */
#define _POSIX_C_SOURCE 200809L

#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include <mofb.h>

#include "expect.h"

static const mofb_status kAllStatuses[] = {
    MOFB_OK,      MOFB_EINVAL, MOFB_ENOMEM,    MOFB_ERANGE,    MOFB_ESTATE,    MOFB_EVERSION,
    MOFB_ENOTSUP, MOFB_EIO,    MOFB_ECALLBACK, MOFB_ECANCELED, MOFB_EINTERNAL, MOFB_ENOTFOUND,
};
#define NUM_STATUSES (sizeof(kAllStatuses) / sizeof(kAllStatuses[0]))

/* The values are pinned forever (errors.h). */
static void test_status_values_pinned(void **state) {
  (void)state;
  assert_int_equal(MOFB_OK, 0);
  assert_int_equal(MOFB_EINVAL, -1);
  assert_int_equal(MOFB_ENOMEM, -2);
  assert_int_equal(MOFB_ERANGE, -3);
  assert_int_equal(MOFB_ESTATE, -4);
  assert_int_equal(MOFB_EVERSION, -5);
  assert_int_equal(MOFB_ENOTSUP, -6);
  assert_int_equal(MOFB_EIO, -7);
  assert_int_equal(MOFB_ECALLBACK, -8);
  assert_int_equal(MOFB_ECANCELED, -9);
  assert_int_equal(MOFB_EINTERNAL, -10);
  assert_int_equal(MOFB_ENOTFOUND, -11);
}

static void test_status_str_every_code(void **state) {
  size_t i, j;
  (void)state;
  for (i = 0; i < NUM_STATUSES; ++i) {
    const char *s = mofb_status_str(kAllStatuses[i]);
    assert_non_null(s);
    assert_true(strlen(s) > 0);
    assert_string_not_equal(s, "unknown status");
    /* Stable across calls (static storage). */
    assert_ptr_equal(s, mofb_status_str(kAllStatuses[i]));
    for (j = 0; j < i; ++j) assert_string_not_equal(s, mofb_status_str(kAllStatuses[j]));
  }
  /* The one description the header quotes. */
  assert_string_equal(mofb_status_str(MOFB_EINVAL), "invalid argument");
}

static void test_status_str_unknown(void **state) {
  static const int unknown[] = {1, 2, -12, -13, -99, -100, 100, 12345, -2147483647 - 1, 2147483647};
  size_t i;
  (void)state;
  for (i = 0; i < sizeof(unknown) / sizeof(unknown[0]); ++i) {
    const char *s = mofb_status_str((mofb_status)unknown[i]);
    assert_non_null(s);
    assert_string_equal(s, "unknown status");
  }
}

static void test_last_error_lifecycle(void **state) {
  const char *id = NULL;
  (void)state;
  mofb_clear_error();
  assert_non_null(mofb_last_error());
  assert_string_equal(mofb_last_error(), "");
  assert_int_equal(mofb_last_status(), MOFB_OK);

  /* A failure records its status and a message naming the argument and the function. */
  assert_int_equal(mofb_env_builtin_id(NULL, 0), MOFB_EINVAL);
  assert_int_equal(mofb_last_status(), MOFB_EINVAL);
  assert_non_null(mofb_last_error());
  assert_non_null(strstr(mofb_last_error(), "out"));
  assert_non_null(strstr(mofb_last_error(), "mofb_env_builtin_id"));

  /* A second failure replaces the first. */
  assert_int_equal(mofb_env_builtin_id(&id, 1000), MOFB_ERANGE);
  assert_int_equal(mofb_last_status(), MOFB_ERANGE);
  assert_non_null(strstr(mofb_last_error(), "index"));
  assert_non_null(strstr(mofb_last_error(), "1000"));

  mofb_clear_error();
  assert_non_null(mofb_last_error());
  assert_string_equal(mofb_last_error(), "");
  assert_int_equal(mofb_last_status(), MOFB_OK);

  /* Clearing twice is harmless. */
  mofb_clear_error();
  assert_string_equal(mofb_last_error(), "");
  assert_int_equal(mofb_last_status(), MOFB_OK);
}

/* The expect_error helper itself, on a few calls of different kinds. */
static void test_expect_error_helper(void **state) {
  mofb_env *env = (mofb_env *)&env; /* a non-NULL sentinel */
  mofb_env_options opts;
  size_t count = 7;
  (void)state;
  expect_error(mofb_env_builtin_id(NULL, 0), MOFB_EINVAL, "out");
  expect_error(mofb_env_create(&env, "no-such-env", NULL), MOFB_ENOTFOUND, "no-such-env");
  assert_null(env);
  expect_error(mofb_env_options_init(&opts, 0), MOFB_EVERSION, "struct_size");
  expect_error(mofb_pareto_cardinality(&count, NULL, 3, 2), MOFB_EINVAL, "points");
  expect_error(mofb_weights_simplex_lattice_count(&count, 0, 3), MOFB_EINVAL, "dim");
}

/* Minimal callbacks for a user-defined environment whose reset can fail. */
static int tiny_reset(void *user_data, uint64_t seed, double *obs, size_t obs_len) {
  (void)seed;
  (void)obs_len;
  obs[0] = 0.0;
  return *(int *)user_data;
}

static int tiny_step(void *user_data, int32_t action, double *obs, size_t obs_len, double *reward,
                     size_t reward_len, int32_t *terminated, int32_t *truncated) {
  (void)user_data, (void)action, (void)obs_len, (void)reward_len, (void)truncated;
  obs[0] = 1.0;
  reward[0] = 1.0;
  *terminated = 1;
  return 0;
}

/* Every status the API can produce without exhausting memory is reported by
 * mofb_last_status() and described by mofb_status_str(). */
static void test_each_reachable_status(void **state) {
  mofb_env *dst = NULL, *custom = NULL, *copy = NULL;
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks cb = MOFB_ENV_CALLBACKS_INIT;
  mofb_env_options opts = MOFB_ENV_OPTIONS_INIT;
  int reset_code = 0;
  double obs[2], reward[2];
  size_t num = 0;
  (void)state;
  expect_ok(mofb_env_create(&dst, "dst-convex", NULL));
  spec.obs_dim = 1;
  spec.num_actions = 1;
  spec.reward_dim = 1;
  cb.reset = tiny_reset;
  cb.step = tiny_step;
  expect_ok(mofb_env_create_custom(&custom, &spec, &cb, &reset_code));

  expect_error(mofb_env_reset(NULL, 2, dst, 0), MOFB_EINVAL, "obs_out");
  expect_error(mofb_env_reset(obs, 1, dst, 0), MOFB_ERANGE, "obs_len");
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, dst, 0), MOFB_ESTATE, "reset");
  opts.struct_size = 1;
  expect_error(mofb_env_create(&copy, "dst-convex", &opts), MOFB_EVERSION, "struct_size");
  expect_error(mofb_env_clone(&copy, custom), MOFB_ENOTSUP, "clone");
  expect_error(mofb_env_reference_front(NULL, 0, &num, custom, 1.0, NULL, 0, 0), MOFB_ENOTSUP,
               "reference front");
  reset_code = 3;
  expect_error(mofb_env_reset(obs, 1, custom, 0), MOFB_ECALLBACK, "code 3");
  expect_error(mofb_env_create(&copy, "dst-nowhere", NULL), MOFB_ENOTFOUND, "dst-nowhere");
  assert_null(copy);
  /* The message starts with the function's name. */
  assert_true(strncmp(mofb_last_error(), "mofb_env_create: ", 17) == 0);
  mofb_env_destroy(dst);
  mofb_env_destroy(custom);
}

static void test_version_macros(void **state) {
  char buffer[64];
  (void)state;
  assert_int_equal(mofb_version(), MOFB_VERSION_NUMBER);
  assert_int_equal(MOFB_VERSION_NUMBER,
                   MOFB_VERSION_MAJOR * 10000 + MOFB_VERSION_MINOR * 100 + MOFB_VERSION_PATCH);
  assert_non_null(mofb_version_string());
  assert_string_equal(mofb_version_string(), MOFB_VERSION_STRING);
  snprintf(buffer, sizeof buffer, "%d.%d.%d", MOFB_VERSION_MAJOR, MOFB_VERSION_MINOR,
           MOFB_VERSION_PATCH);
  assert_string_equal(buffer, MOFB_VERSION_STRING);
  assert_true(MOFB_VERSION_MINOR < 100 && MOFB_VERSION_PATCH < 100);
  assert_true(MOFB_SOVERSION >= 1);
  /* Static storage: the same pointer every time. */
  assert_ptr_equal(mofb_version_string(), mofb_version_string());
}

static void test_version_check(void **state) {
  (void)state;
  assert_true(MOFB_VERSION_CHECK(MOFB_VERSION_MAJOR, MOFB_VERSION_MINOR, MOFB_VERSION_PATCH));
  assert_true(MOFB_VERSION_CHECK(0, 0, 0));
  assert_true(MOFB_VERSION_CHECK(MOFB_VERSION_MAJOR, 0, 0));
  assert_false(MOFB_VERSION_CHECK(MOFB_VERSION_MAJOR, MOFB_VERSION_MINOR, MOFB_VERSION_PATCH + 1));
  assert_false(MOFB_VERSION_CHECK(MOFB_VERSION_MAJOR, MOFB_VERSION_MINOR + 1, 0));
  assert_false(MOFB_VERSION_CHECK(MOFB_VERSION_MAJOR + 1, 0, 0));
  if (MOFB_VERSION_MAJOR > 0) {
    assert_true(MOFB_VERSION_CHECK(MOFB_VERSION_MAJOR - 1, 99, 99));
  }
  /* Usable in #if. */
#if !MOFB_VERSION_CHECK(MOFB_VERSION_MAJOR, MOFB_VERSION_MINOR, MOFB_VERSION_PATCH)
  fail_msg("MOFB_VERSION_CHECK is false in the preprocessor");
#endif
#if MOFB_VERSION_CHECK(MOFB_VERSION_MAJOR + 1, 0, 0)
  fail_msg("MOFB_VERSION_CHECK(major + 1) is true in the preprocessor");
#endif
}

/* --- Thread-locality ------------------------------------------------------------------------ */

typedef struct {
  int saw_clean_start;      /* "" and MOFB_OK when the thread started */
  int own_error_ok;         /* its own failure was recorded on it */
  int main_error_invisible; /* the main thread's failure never showed */
} ThreadReport;

static void *thread_fails_differently(void *arg) {
  ThreadReport *report = (ThreadReport *)arg;
  size_t count = 0;
  report->saw_clean_start = strcmp(mofb_last_error(), "") == 0 && mofb_last_status() == MOFB_OK;
  report->main_error_invisible = strstr(mofb_last_error(), "no-such-env") == NULL;
  report->own_error_ok = mofb_weights_simplex_lattice_count(&count, 2, 0) == MOFB_EINVAL &&
                         mofb_last_status() == MOFB_EINVAL &&
                         strstr(mofb_last_error(), "divisions") != NULL;
  return NULL;
}

static void test_errors_are_thread_local(void **state) {
  mofb_env *env = NULL;
  pthread_t thread;
  ThreadReport report = {0, 0, 0};
  char before[256];
  (void)state;

  mofb_clear_error();
  assert_int_equal(mofb_env_create(&env, "no-such-env", NULL), MOFB_ENOTFOUND);
  assert_null(env);
  snprintf(before, sizeof before, "%s", mofb_last_error());
  assert_non_null(strstr(before, "no-such-env"));

  assert_int_equal(pthread_create(&thread, NULL, thread_fails_differently, &report), 0);
  assert_int_equal(pthread_join(thread, NULL), 0);
  assert_true(report.saw_clean_start);
  assert_true(report.main_error_invisible);
  assert_true(report.own_error_ok);

  /* The other thread's failure did not overwrite this thread's error. */
  assert_int_equal(mofb_last_status(), MOFB_ENOTFOUND);
  assert_string_equal(mofb_last_error(), before);
  assert_null(strstr(mofb_last_error(), "divisions"));

  /* Clearing on this thread does not need the other thread. */
  mofb_clear_error();
  assert_string_equal(mofb_last_error(), "");
}

/* Two threads failing concurrently, each always reading back its own error. */
#define RACE_ITERATIONS 2000

typedef struct {
  pthread_barrier_t *barrier;
  int which;
  int mismatches;
} RaceArg;

static void *race_thread(void *arg) {
  RaceArg *a = (RaceArg *)arg;
  int i;
  pthread_barrier_wait(a->barrier);
  for (i = 0; i < RACE_ITERATIONS; ++i) {
    if (a->which == 0) {
      const char *id = NULL;
      if (mofb_env_builtin_id(&id, 99) != MOFB_ERANGE || mofb_last_status() != MOFB_ERANGE ||
          strstr(mofb_last_error(), "index 99") == NULL) {
        ++a->mismatches;
      }
    } else {
      double hv = 0.0;
      const double point[2] = {1.0, 2.0};
      if (mofb_pareto_hypervolume(&hv, point, 1, 2, NULL, 2) != MOFB_EINVAL ||
          mofb_last_status() != MOFB_EINVAL || strstr(mofb_last_error(), "ref") == NULL ||
          strstr(mofb_last_error(), "index") != NULL) {
        ++a->mismatches;
      }
    }
    if (i % 7 == 0) {
      mofb_clear_error();
      if (mofb_last_status() != MOFB_OK || mofb_last_error()[0] != '\0') ++a->mismatches;
    }
  }
  return NULL;
}

static void test_errors_concurrent_threads(void **state) {
  pthread_barrier_t barrier;
  pthread_t threads[2];
  RaceArg args[2];
  int i;
  (void)state;
  assert_int_equal(pthread_barrier_init(&barrier, NULL, 2), 0);
  for (i = 0; i < 2; ++i) {
    args[i].barrier = &barrier;
    args[i].which = i;
    args[i].mismatches = 0;
    assert_int_equal(pthread_create(&threads[i], NULL, race_thread, &args[i]), 0);
  }
  for (i = 0; i < 2; ++i) assert_int_equal(pthread_join(threads[i], NULL), 0);
  pthread_barrier_destroy(&barrier);
  assert_int_equal(args[0].mismatches, 0);
  assert_int_equal(args[1].mismatches, 0);
}

/* mofb_status_str and the version functions are thread-safe; call them from a thread. */
static void *thread_reads_statics(void *arg) {
  int *ok = (int *)arg;
  *ok = strcmp(mofb_status_str((mofb_status)-77), "unknown status") == 0 &&
        strcmp(mofb_status_str(MOFB_OK), mofb_status_str(MOFB_EINVAL)) != 0 &&
        mofb_version() == MOFB_VERSION_NUMBER &&
        strcmp(mofb_version_string(), MOFB_VERSION_STRING) == 0;
  return NULL;
}

static void test_statics_from_thread(void **state) {
  pthread_t thread;
  int ok = 0;
  (void)state;
  assert_int_equal(pthread_create(&thread, NULL, thread_reads_statics, &ok), 0);
  assert_int_equal(pthread_join(thread, NULL), 0);
  assert_true(ok);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_status_values_pinned),
      cmocka_unit_test(test_status_str_every_code),
      cmocka_unit_test(test_status_str_unknown),
      cmocka_unit_test(test_last_error_lifecycle),
      cmocka_unit_test(test_expect_error_helper),
      cmocka_unit_test(test_each_reachable_status),
      cmocka_unit_test(test_version_macros),
      cmocka_unit_test(test_version_check),
      cmocka_unit_test(test_errors_are_thread_local),
      cmocka_unit_test(test_errors_concurrent_threads),
      cmocka_unit_test(test_statics_from_thread),
  };
  return cmocka_run_group_tests(tests, NULL, expect_report_teardown);
}
