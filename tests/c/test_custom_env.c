/* User-defined environments (<mofb/sys/env_impl.h>): callbacks, ownership of user_data,
 * the episode bookkeeping libmofb does for them, clone, and their use in batches. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <mofb.h>

#include "expect.h"

#define ARRAY_LEN(a) (sizeof(a) / sizeof((a)[0]))
#define SENTINEL_ENV ((mofb_env *)(uintptr_t)0x1)

/* What a model does wrong on purpose. */
enum {
  BAD_NONE = 0,
  BAD_OBS_NAN_ON_STEP,
  BAD_OBS_INF_ON_STEP,
  BAD_REWARD_NAN,
  BAD_REWARD_INF,
  BAD_REWARD_NEG_INF,
  BAD_OBS_NAN_ON_RESET,
  BAD_OBS_INF_ON_RESET
};

/* Counters that outlive a model (the model is freed by its destroy callback). */
typedef struct {
  int destroyed;
  int clones;
} Tracker;

/* A model environment: obs_dim 3, 3 actions, 2 objectives.
 *   reset:  obs = (seed mod 1000, 0.5, -1)
 *   step:   t += 1; obs = (t, action, 0.25 * id); reward = (1.5 * action, -t);
 *           action 2 terminates; with truncate_at > 0, step truncate_at reports truncated. */
typedef struct {
  Tracker *tracker;
  int id;
  int t;
  int reset_calls;
  int step_calls;
  uint64_t last_seed;
  int reset_code; /* returned by reset (0 = success) */
  int step_code;  /* returned by step */
  int clone_code; /* returned by clone */
  int bad;        /* a BAD_* mode */
  int truncate_at;
  int terminated_value;  /* written for action 2 */
  int flags_were_preset; /* step saw *terminated == *truncated == 0 every time */
  size_t seen_obs_len, seen_reward_len;
} Model;

static Model *model_new(Tracker *tracker, int id) {
  Model *m = (Model *)calloc(1, sizeof *m);
  assert_non_null(m);
  m->tracker = tracker;
  m->id = id;
  m->terminated_value = 1;
  m->flags_were_preset = 1;
  return m;
}

static int model_reset(void *user_data, uint64_t seed, double *obs, size_t obs_len) {
  Model *m = (Model *)user_data;
  m->reset_calls++;
  m->last_seed = seed;
  m->seen_obs_len = obs_len;
  if (m->reset_code != 0) return m->reset_code;
  m->t = 0;
  obs[0] = (double)(seed % 1000u);
  obs[1] = 0.5;
  obs[2] = -1.0;
  if (m->bad == BAD_OBS_NAN_ON_RESET) obs[1] = NAN;
  if (m->bad == BAD_OBS_INF_ON_RESET) obs[2] = -INFINITY;
  return 0;
}

static int model_step(void *user_data, int32_t action, double *obs, size_t obs_len, double *reward,
                      size_t reward_len, int32_t *terminated, int32_t *truncated) {
  Model *m = (Model *)user_data;
  m->step_calls++;
  m->seen_obs_len = obs_len;
  m->seen_reward_len = reward_len;
  if (terminated == NULL || truncated == NULL || *terminated != 0 || *truncated != 0) {
    m->flags_were_preset = 0;
  }
  if (m->step_code != 0) return m->step_code;
  m->t++;
  obs[0] = (double)m->t;
  obs[1] = (double)action;
  obs[2] = 0.25 * m->id;
  reward[0] = 1.5 * action;
  reward[1] = -(double)m->t;
  switch (m->bad) {
    case BAD_OBS_NAN_ON_STEP:
      obs[2] = NAN;
      break;
    case BAD_OBS_INF_ON_STEP:
      obs[0] = INFINITY;
      break;
    case BAD_REWARD_NAN:
      reward[1] = NAN;
      break;
    case BAD_REWARD_INF:
      reward[0] = INFINITY;
      break;
    case BAD_REWARD_NEG_INF:
      reward[1] = -INFINITY;
      break;
    default:
      break;
  }
  if (action == 2) *terminated = m->terminated_value;
  if (m->truncate_at > 0 && m->t == m->truncate_at) *truncated = 1;
  return 0;
}

static int model_clone(void *user_data, void **clone_out) {
  Model *m = (Model *)user_data;
  Model *copy;
  if (m->clone_code != 0) return m->clone_code;
  copy = (Model *)malloc(sizeof *copy);
  if (copy == NULL) return -1;
  *copy = *m;
  copy->id = m->id + 100;
  copy->t = 0;
  copy->reset_calls = 0;
  copy->step_calls = 0;
  m->tracker->clones++;
  *clone_out = copy;
  return 0;
}

static void model_destroy(void *user_data) {
  Model *m = (Model *)user_data;
  m->tracker->destroyed++;
  free(m);
}

/* A destroy for user data the test owns: counts, frees nothing. */
static void count_only_destroy(void *user_data) {
  Model *m = (Model *)user_data;
  m->tracker->destroyed++;
}

static int always_fails_step(void *user_data, int32_t action, double *obs, size_t obs_len,
                             double *reward, size_t reward_len, int32_t *terminated,
                             int32_t *truncated) {
  (void)user_data, (void)action, (void)obs, (void)obs_len, (void)reward, (void)reward_len;
  (void)terminated, (void)truncated;
  return 99;
}

/* A step that fails with its own message (mofb_error_set), as a callback author would. */
static int step_fails_with_message(void *user_data, int32_t action, double *obs, size_t obs_len,
                                   double *reward, size_t reward_len, int32_t *terminated,
                                   int32_t *truncated) {
  (void)user_data, (void)action, (void)obs, (void)obs_len, (void)reward, (void)reward_len;
  (void)terminated, (void)truncated;
  assert_int_equal(mofb_error_set(MOFB_EIO, "sensor offline"), MOFB_EIO);
  return 2;
}

static mofb_env_callbacks model_callbacks(int with_clone) {
  mofb_env_callbacks cb = MOFB_ENV_CALLBACKS_INIT;
  cb.reset = model_reset;
  cb.step = model_step;
  cb.clone = with_clone ? model_clone : NULL;
  cb.destroy = model_destroy;
  return cb;
}

static mofb_env_spec model_spec(void) {
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  spec.obs_dim = 3;
  spec.num_actions = 3;
  spec.reward_dim = 2;
  return spec;
}

static mofb_env *make_model_env(Model *m, int with_clone, uint32_t max_steps) {
  mofb_env_spec spec = model_spec();
  mofb_env_callbacks cb = model_callbacks(with_clone);
  mofb_env *env = SENTINEL_ENV;
  spec.max_steps = max_steps;
  expect_ok(mofb_env_create_custom(&env, &spec, &cb, m));
  assert_non_null(env);
  assert_true(env != SENTINEL_ENV);
  return env;
}

static uint64_t steps_of(const mofb_env *env) {
  uint64_t n = 0xdeadbeef;
  expect_ok(mofb_env_episode_steps(&n, env));
  return n;
}

static mofb_status step3(mofb_env *env, int32_t action, double *obs, double *reward,
                         int32_t *terminated, int32_t *truncated) {
  return mofb_env_step(obs, 3, reward, 2, terminated, truncated, env, action);
}

/* --- Round trip ---------------------------------------------------------------------------- */

static void test_round_trip(void **state) {
  Tracker tracker = {0, 0};
  Model *m = model_new(&tracker, 4);
  char name[] = "my-env";
  char alpha[] = "alpha";
  char beta[] = "beta";
  const char *names[2];
  mofb_env_spec spec = model_spec();
  mofb_env_callbacks cb = model_callbacks(0);
  mofb_env *env = NULL;
  mofb_env_spec got = MOFB_ENV_SPEC_INIT;
  double obs[3], reward[2], low[3], high[3];
  int32_t terminated = -1, truncated = -1;
  const char *objective = NULL;
  const uint64_t seed = 0x123456789abcdef0ull;
  (void)state;

  names[0] = alpha;
  names[1] = beta;
  spec.name = name;
  spec.objective_names = names;
  expect_ok(mofb_env_create_custom(&env, &spec, &cb, m));
  assert_non_null(env);

  /* Mutate everything the caller owns: the environment keeps its own copies. */
  name[0] = 'X';
  alpha[0] = 'X';
  beta[0] = 'X';
  names[0] = "changed";
  names[1] = NULL;
  spec.obs_dim = 99;
  cb.step = always_fails_step;
  cb.destroy = NULL;

  expect_ok(mofb_env_get_spec(&got, env));
  assert_int_equal(got.obs_dim, 3);
  assert_int_equal(got.num_actions, 3);
  assert_int_equal(got.reward_dim, 2);
  assert_int_equal(got.max_steps, 0);
  assert_string_equal(got.name, "my-env");
  assert_true(got.name != name);
  assert_string_equal(got.objective_names[0], "alpha");
  assert_string_equal(got.objective_names[1], "beta");
  expect_ok(mofb_env_objective_name(&objective, env, 1));
  assert_string_equal(objective, "beta");
  expect_error(mofb_env_objective_name(&objective, env, 2), MOFB_ERANGE, "index");

  /* User-defined environments are unbounded. */
  expect_ok(mofb_env_obs_bounds(low, high, 3, env));
  assert_true(isinf(low[0]) && low[0] < 0 && isinf(high[2]) && high[2] > 0);
  expect_ok(mofb_env_reward_bounds(low, high, 2, env));
  assert_true(isinf(low[1]) && low[1] < 0 && isinf(high[0]) && high[0] > 0);

  /* The seed reaches the reset callback unchanged; values come back exactly. */
  expect_ok(mofb_env_reset(obs, 3, env, seed));
  assert_int_equal(m->reset_calls, 1);
  assert_true(m->last_seed == seed);
  assert_int_equal(m->seen_obs_len, 3);
  expect_double_eq(obs[0], (double)(seed % 1000u));
  expect_double_eq(obs[1], 0.5);
  expect_double_eq(obs[2], -1.0);

  expect_ok(step3(env, 1, obs, reward, &terminated, &truncated));
  assert_int_equal(m->step_calls, 1); /* the original step callback, not always_fails_step */
  assert_int_equal(m->seen_obs_len, 3);
  assert_int_equal(m->seen_reward_len, 2);
  expect_double_eq(obs[0], 1.0);
  expect_double_eq(obs[1], 1.0);
  expect_double_eq(obs[2], 1.0);
  expect_double_eq(reward[0], 1.5);
  expect_double_eq(reward[1], -1.0);
  assert_int_equal(terminated, 0);
  assert_int_equal(truncated, 0);
  expect_ok(step3(env, 0, obs, reward, NULL, NULL));
  expect_double_eq(reward[1], -2.0);
  assert_int_equal(steps_of(env), 2);

  /* A callback's non-zero flag comes back as exactly 1. */
  m->terminated_value = 7;
  expect_ok(step3(env, 2, obs, reward, &terminated, &truncated));
  assert_int_equal(terminated, 1);
  assert_int_equal(truncated, 0);
  expect_double_eq(reward[0], 3.0);
  assert_true(m->flags_were_preset);
  expect_error(step3(env, 0, obs, reward, NULL, NULL), MOFB_ESTATE, "ended");
  assert_int_equal(m->step_calls, 3);

  assert_int_equal(tracker.destroyed, 0);
  mofb_env_destroy(env);
  assert_int_equal(tracker.destroyed, 1);
}

static void test_default_names(void **state) {
  Tracker tracker = {0, 0};
  Model *m = model_new(&tracker, 0);
  mofb_env *env = make_model_env(m, 0, 0);
  mofb_env_spec got = MOFB_ENV_SPEC_INIT;
  const char *name = NULL;
  (void)state;
  expect_ok(mofb_env_get_spec(&got, env));
  assert_string_equal(got.name, "custom");
  assert_string_equal(got.objective_names[0], "objective_0");
  assert_string_equal(got.objective_names[1], "objective_1");
  expect_ok(mofb_env_objective_name(&name, env, 0));
  assert_string_equal(name, "objective_0");
  mofb_env_destroy(env);
  assert_int_equal(tracker.destroyed, 1);
}

static void test_library_guards_the_callbacks(void **state) {
  Tracker tracker = {0, 0};
  Model *m = model_new(&tracker, 0);
  mofb_env *env = make_model_env(m, 0, 0);
  double obs[3], reward[2];
  (void)state;
  expect_error(step3(env, 0, obs, reward, NULL, NULL), MOFB_ESTATE, "before the first reset");
  assert_int_equal(m->step_calls, 0);
  expect_error(mofb_env_reset(obs, 2, env, 0), MOFB_ERANGE, "obs_len");
  expect_error(mofb_env_reset(NULL, 3, env, 0), MOFB_EINVAL, "obs_out");
  assert_int_equal(m->reset_calls, 0);
  expect_ok(mofb_env_reset(obs, 3, env, 0));
  expect_error(step3(env, -1, obs, reward, NULL, NULL), MOFB_ERANGE, "action -1");
  expect_error(step3(env, 3, obs, reward, NULL, NULL), MOFB_ERANGE, "[0, 3)");
  expect_error(mofb_env_step(obs, 3, reward, 3, NULL, NULL, env, 0), MOFB_ERANGE, "reward_len");
  expect_error(mofb_env_step(obs, 4, reward, 2, NULL, NULL, env, 0), MOFB_ERANGE, "obs_len");
  assert_int_equal(m->step_calls, 0);
  /* The episode survived the rejected calls. */
  expect_ok(step3(env, 0, obs, reward, NULL, NULL));
  assert_int_equal(m->step_calls, 1);
  mofb_env_destroy(env);
}

static void test_max_steps_truncation(void **state) {
  Tracker tracker = {0, 0};
  Model *m = model_new(&tracker, 0);
  mofb_env *env = make_model_env(m, 0, 3);
  mofb_env_spec got = MOFB_ENV_SPEC_INIT;
  double obs[3], reward[2];
  int32_t terminated, truncated;
  int k;
  (void)state;
  expect_ok(mofb_env_get_spec(&got, env));
  assert_int_equal(got.max_steps, 3);
  expect_ok(mofb_env_reset(obs, 3, env, 1));
  for (k = 1; k <= 3; ++k) {
    terminated = truncated = -1;
    expect_ok(step3(env, 1, obs, reward, &terminated, &truncated));
    assert_int_equal(terminated, 0);
    assert_int_equal(truncated, k == 3);
  }
  expect_error(step3(env, 1, obs, reward, NULL, NULL), MOFB_ESTATE, "reset");
  assert_int_equal(m->step_calls, 3);
  /* Terminating on the last allowed step reports both flags. */
  expect_ok(mofb_env_reset(obs, 3, env, 1));
  expect_ok(step3(env, 1, obs, reward, NULL, NULL));
  expect_ok(step3(env, 1, obs, reward, NULL, NULL));
  expect_ok(step3(env, 2, obs, reward, &terminated, &truncated));
  assert_int_equal(terminated, 1);
  assert_int_equal(truncated, 1);
  mofb_env_destroy(env);

  /* A callback's own truncation ends the episode too. */
  m = model_new(&tracker, 0);
  m->truncate_at = 2;
  env = make_model_env(m, 0, 0);
  expect_ok(mofb_env_reset(obs, 3, env, 1));
  expect_ok(step3(env, 0, obs, reward, &terminated, &truncated));
  assert_int_equal(truncated, 0);
  expect_ok(step3(env, 0, obs, reward, &terminated, &truncated));
  assert_int_equal(truncated, 1);
  assert_int_equal(terminated, 0);
  expect_error(step3(env, 0, obs, reward, NULL, NULL), MOFB_ESTATE, "ended");
  mofb_env_destroy(env);
  assert_int_equal(tracker.destroyed, 2);
}

/* --- Failing callbacks --------------------------------------------------------------------- */

static void test_failing_reset(void **state) {
  Tracker tracker = {0, 0};
  Model *m = model_new(&tracker, 0);
  mofb_env_spec spec = model_spec();
  mofb_env_callbacks cb = model_callbacks(0);
  mofb_env *env = NULL;
  double obs[3], reward[2];
  (void)state;
  spec.name = "flaky";
  expect_ok(mofb_env_create_custom(&env, &spec, &cb, m));
  m->reset_code = 7;
  expect_error(mofb_env_reset(obs, 3, env, 0), MOFB_ECALLBACK, "'reset'");
  assert_non_null(strstr(mofb_last_error(), "code 7"));
  assert_non_null(strstr(mofb_last_error(), "flaky"));
  expect_error(step3(env, 0, obs, reward, NULL, NULL), MOFB_ESTATE, "reset");
  m->reset_code = -2147483647 - 1;
  expect_error(mofb_env_reset(obs, 3, env, 0), MOFB_ECALLBACK, "-2147483648");
  m->reset_code = 0;
  expect_ok(mofb_env_reset(obs, 3, env, 5));
  expect_ok(step3(env, 0, obs, reward, NULL, NULL));
  /* A failed reset in the middle of an episode ends it. */
  m->reset_code = 1;
  expect_error(mofb_env_reset(obs, 3, env, 0), MOFB_ECALLBACK, "reset");
  assert_int_equal(steps_of(env), 0);
  expect_error(step3(env, 0, obs, reward, NULL, NULL), MOFB_ESTATE, "ended");
  mofb_env_destroy(env);
  assert_int_equal(tracker.destroyed, 1);
}

/* A callback's own message (mofb_error_set) reaches the caller after the library's; a callback
 * that fails without one gets none, even when the thread recorded an older error. */
static void test_callback_message(void **state) {
  Tracker tracker = {0, 0};
  Model *m = model_new(&tracker, 0);
  mofb_env_spec spec = model_spec();
  mofb_env_callbacks cb = model_callbacks(0);
  mofb_env *env = NULL;
  double obs[3], reward[2];
  (void)state;
  cb.step = step_fails_with_message;
  expect_ok(mofb_env_create_custom(&env, &spec, &cb, m));
  expect_ok(mofb_env_reset(obs, 3, env, 0));
  expect_error(step3(env, 0, obs, reward, NULL, NULL), MOFB_ECALLBACK,
               "'step' of environment 'custom' failed with code 2: sensor offline");
  mofb_env_destroy(env);

  m = model_new(&tracker, 1);
  env = make_model_env(m, 0, 0);
  expect_ok(mofb_env_reset(obs, 3, env, 0));
  expect_error(mofb_env_reset(obs, 2, env, 0), MOFB_ERANGE, "obs_len"); /* an older error */
  expect_ok(mofb_env_reset(obs, 3, env, 0));
  m->step_code = 7;
  expect_error(step3(env, 0, obs, reward, NULL, NULL), MOFB_ECALLBACK, "failed with code 7");
  assert_null(strstr(mofb_last_error(), "code 7:"));
  mofb_env_destroy(env);
  assert_int_equal(tracker.destroyed, 2);
}

/* mofb_error_set records what a failing call records, and refuses to record success. */
static void test_error_set(void **state) {
  (void)state;
  mofb_clear_error();
  assert_int_equal(mofb_error_set(MOFB_ERANGE, "len is 3, expected 4"), MOFB_ERANGE);
  assert_int_equal(mofb_last_status(), MOFB_ERANGE);
  assert_string_equal(mofb_last_error(), "len is 3, expected 4");
  assert_int_equal(mofb_error_set(MOFB_EIO, NULL), MOFB_EIO);
  assert_string_equal(mofb_last_error(), mofb_status_str(MOFB_EIO));
  assert_int_equal(mofb_error_set(MOFB_OK, "not an error"), MOFB_EINVAL);
  assert_int_equal(mofb_last_status(), MOFB_EINVAL);
  assert_int_equal(mofb_error_set((mofb_status)12345, "x"), MOFB_EINVAL);
  mofb_clear_error();
  assert_int_equal(mofb_last_status(), MOFB_OK);
}

static void test_failing_step(void **state) {
  Tracker tracker = {0, 0};
  Model *m = model_new(&tracker, 0);
  mofb_env *env = make_model_env(m, 0, 0);
  double obs[3], reward[2];
  int32_t terminated = 5, truncated = 5;
  (void)state;
  expect_ok(mofb_env_reset(obs, 3, env, 0));
  expect_ok(step3(env, 0, obs, reward, NULL, NULL));
  m->step_code = -42;
  expect_error(step3(env, 0, obs, reward, &terminated, &truncated), MOFB_ECALLBACK, "'step'");
  assert_non_null(strstr(mofb_last_error(), "code -42"));
  assert_non_null(strstr(mofb_last_error(), "custom"));
  /* The flags are not written by a failed step; the episode has ended. */
  assert_int_equal(terminated, 5);
  assert_int_equal(truncated, 5);
  assert_int_equal(steps_of(env), 1);
  m->step_code = 0;
  expect_error(step3(env, 0, obs, reward, NULL, NULL), MOFB_ESTATE, "reset");
  assert_int_equal(m->step_calls, 2);
  expect_ok(mofb_env_reset(obs, 3, env, 0));
  expect_ok(step3(env, 0, obs, reward, NULL, NULL));
  m->step_code = 1;
  expect_error(step3(env, 1, obs, reward, NULL, NULL), MOFB_ECALLBACK, "code 1");
  mofb_env_destroy(env);
  assert_int_equal(tracker.destroyed, 1);
}

static void test_non_finite_outputs(void **state) {
  static const struct {
    int bad;
    const char *what;
  } cases[] = {{BAD_OBS_NAN_ON_STEP, "observation"},
               {BAD_OBS_INF_ON_STEP, "observation"},
               {BAD_REWARD_NAN, "reward"},
               {BAD_REWARD_INF, "reward"},
               {BAD_REWARD_NEG_INF, "reward"}};
  Tracker tracker = {0, 0};
  size_t i;
  double obs[3], reward[2];
  (void)state;
  for (i = 0; i < ARRAY_LEN(cases); ++i) {
    Model *m = model_new(&tracker, 0);
    mofb_env *env = make_model_env(m, 0, 0);
    expect_ok(mofb_env_reset(obs, 3, env, 0));
    expect_ok(step3(env, 0, obs, reward, NULL, NULL));
    m->bad = cases[i].bad;
    expect_error(step3(env, 1, obs, reward, NULL, NULL), MOFB_ECALLBACK, cases[i].what);
    assert_non_null(strstr(mofb_last_error(), "non-finite"));
    /* The episode must be reset before stepping again. */
    m->bad = BAD_NONE;
    expect_error(step3(env, 1, obs, reward, NULL, NULL), MOFB_ESTATE, "reset");
    assert_int_equal(steps_of(env), 1);
    expect_ok(mofb_env_reset(obs, 3, env, 0));
    expect_ok(step3(env, 1, obs, reward, NULL, NULL));
    mofb_env_destroy(env);
  }
  /* Non-finite observations from reset. */
  {
    const int reset_cases[2] = {BAD_OBS_NAN_ON_RESET, BAD_OBS_INF_ON_RESET};
    for (i = 0; i < 2; ++i) {
      Model *m = model_new(&tracker, 0);
      mofb_env *env = make_model_env(m, 0, 0);
      m->bad = reset_cases[i];
      expect_error(mofb_env_reset(obs, 3, env, 0), MOFB_ECALLBACK, "observation");
      expect_error(step3(env, 0, obs, reward, NULL, NULL), MOFB_ESTATE, "reset");
      assert_int_equal(m->step_calls, 0);
      m->bad = BAD_NONE;
      expect_ok(mofb_env_reset(obs, 3, env, 0));
      expect_ok(step3(env, 0, obs, reward, NULL, NULL));
      mofb_env_destroy(env);
    }
  }
  assert_int_equal(tracker.destroyed, (int)ARRAY_LEN(cases) + 2);
}

/* --- Ownership of user_data ---------------------------------------------------------------- */

static void test_destroy_once_on_failed_create(void **state) {
  Tracker tracker = {0, 0};
  mofb_env *env;
  const char *names_with_null[2];
  mofb_env_spec spec;
  mofb_env_callbacks cb;
  int expected = 0;
  (void)state;
  names_with_null[0] = "ok";
  names_with_null[1] = NULL;

#define CREATE_FAILS(out_ptr, spec_ptr, cb_ptr, status, text)                                     \
  do {                                                                                            \
    env = SENTINEL_ENV;                                                                           \
    expect_error(mofb_env_create_custom((out_ptr), (spec_ptr), (cb_ptr), model_new(&tracker, 0)), \
                 (status), (text));                                                               \
    assert_null(env);                                                                             \
    ++expected;                                                                                   \
    assert_int_equal(tracker.destroyed, expected);                                                \
  } while (0)

  spec = model_spec();
  cb = model_callbacks(1);
  expect_error(mofb_env_create_custom(NULL, &spec, &cb, model_new(&tracker, 0)), MOFB_EINVAL,
               "out");
  ++expected;
  assert_int_equal(tracker.destroyed, expected);

  CREATE_FAILS(&env, NULL, &cb, MOFB_EINVAL, "spec");

  spec = model_spec();
  spec.obs_dim = 0;
  CREATE_FAILS(&env, &spec, &cb, MOFB_EINVAL, "obs_dim");
  spec = model_spec();
  spec.num_actions = 0;
  CREATE_FAILS(&env, &spec, &cb, MOFB_EINVAL, "num_actions");
  spec = model_spec();
  spec.reward_dim = 0;
  CREATE_FAILS(&env, &spec, &cb, MOFB_EINVAL, "reward_dim");

  spec = model_spec();
  cb = model_callbacks(1);
  cb.reset = NULL;
  CREATE_FAILS(&env, &spec, &cb, MOFB_EINVAL, "reset");
  cb = model_callbacks(1);
  cb.step = NULL;
  CREATE_FAILS(&env, &spec, &cb, MOFB_EINVAL, "step");

  cb = model_callbacks(1);
  spec = model_spec();
  spec.objective_names = names_with_null;
  CREATE_FAILS(&env, &spec, &cb, MOFB_EINVAL, "objective_names[1]");

  spec = model_spec();
  spec.struct_size = 0;
  CREATE_FAILS(&env, &spec, &cb, MOFB_EVERSION, "struct_size");
  spec.struct_size = offsetof(mofb_env_spec, obs_low) - 1; /* short of the 1.0 size */
  CREATE_FAILS(&env, &spec, &cb, MOFB_EVERSION, "struct_size");
  spec.struct_size = 8;
  CREATE_FAILS(&env, &spec, &cb, MOFB_EVERSION, "spec");

  /* A callbacks table larger than this library knows, with a set unknown field: refused,
   * and its destroy (at the known offset) still runs once. */
  {
    struct {
      mofb_env_callbacks cb;
      void (*future)(void *);
    } big;
    memset(&big, 0, sizeof big);
    big.cb = model_callbacks(0);
    big.cb.struct_size = sizeof big;
    big.future = model_destroy;
    spec = model_spec();
    CREATE_FAILS(&env, &spec, &big.cb, MOFB_EVERSION, "callbacks");
    /* With the unknown field zero it is accepted. */
    big.future = NULL;
    env = NULL;
    expect_ok(mofb_env_create_custom(&env, &spec, &big.cb, model_new(&tracker, 0)));
    assert_non_null(env);
    mofb_env_destroy(env);
    ++expected;
    assert_int_equal(tracker.destroyed, expected);
  }
  /* A spec larger than this library knows: zero tail accepted, non-zero refused. */
  {
    struct {
      mofb_env_spec spec;
      uint64_t future;
    } big;
    memset(&big, 0, sizeof big);
    big.spec = model_spec();
    big.spec.struct_size = sizeof big;
    env = NULL;
    expect_ok(mofb_env_create_custom(&env, &big.spec, &cb, model_new(&tracker, 0)));
    mofb_env_destroy(env);
    ++expected;
    assert_int_equal(tracker.destroyed, expected);
    big.future = 1;
    CREATE_FAILS(&env, &big.spec, &cb, MOFB_EVERSION, "unknown fields");
  }
#undef CREATE_FAILS

  /* Without a callbacks table there is no destroy to call: user_data stays the caller's. */
  {
    Model local;
    memset(&local, 0, sizeof local);
    local.tracker = &tracker;
    spec = model_spec();
    env = SENTINEL_ENV;
    expect_error(mofb_env_create_custom(&env, &spec, NULL, &local), MOFB_EINVAL, "callbacks");
    assert_null(env);
    assert_int_equal(tracker.destroyed, expected);
  }
  /* A callbacks table too small to hold a destroy member: refused without calling it. */
  {
    Model local;
    memset(&local, 0, sizeof local);
    local.tracker = &tracker;
    cb = model_callbacks(0);
    cb.destroy = count_only_destroy;
    cb.struct_size = 4;
    env = SENTINEL_ENV;
    expect_error(mofb_env_create_custom(&env, &spec, &cb, &local), MOFB_EVERSION, "struct_size");
    assert_null(env);
    assert_int_equal(tracker.destroyed, expected);
  }
  /* No destroy callback at all: failure and success are both fine. */
  {
    Model local;
    memset(&local, 0, sizeof local);
    cb = model_callbacks(0);
    cb.destroy = NULL;
    spec = model_spec();
    spec.reward_dim = 0;
    expect_error(mofb_env_create_custom(&env, &spec, &cb, &local), MOFB_EINVAL, "reward_dim");
    spec = model_spec();
    expect_ok(mofb_env_create_custom(&env, &spec, &cb, &local));
    mofb_env_destroy(env);
  }
  assert_true(expected >= 14);
  assert_int_equal(tracker.destroyed, expected);
}

static void test_destroy_once_on_env_destroy(void **state) {
  Tracker tracker = {0, 0};
  mofb_env *a = make_model_env(model_new(&tracker, 1), 0, 0);
  mofb_env *b = make_model_env(model_new(&tracker, 2), 1, 0);
  double obs[3];
  (void)state;
  expect_ok(mofb_env_reset(obs, 3, a, 0));
  assert_int_equal(tracker.destroyed, 0);
  mofb_env_destroy(a);
  assert_int_equal(tracker.destroyed, 1);
  mofb_env_destroy(b);
  assert_int_equal(tracker.destroyed, 2);
  mofb_env_destroy(NULL);
  assert_int_equal(tracker.destroyed, 2);
}

/* --- Clone --------------------------------------------------------------------------------- */

static void test_clone_without_callback(void **state) {
  Tracker tracker = {0, 0};
  mofb_env *env = make_model_env(model_new(&tracker, 0), 0, 0);
  mofb_env *copy = SENTINEL_ENV;
  (void)state;
  expect_error(mofb_env_clone(&copy, env), MOFB_ENOTSUP, "clone");
  assert_null(copy);
  assert_non_null(strstr(mofb_last_error(), "custom"));
  expect_error(mofb_env_clone(NULL, env), MOFB_EINVAL, "out");
  mofb_env_destroy(env);
  assert_int_equal(tracker.destroyed, 1);
  assert_int_equal(tracker.clones, 0);
}

static void test_clone_with_callback(void **state) {
  Tracker tracker = {0, 0};
  Model *m = model_new(&tracker, 1);
  mofb_env_spec spec = model_spec();
  mofb_env_callbacks cb = model_callbacks(1);
  const char *names[2] = {"left", "right"};
  mofb_env *env = NULL, *copy = NULL, *copy2 = NULL;
  mofb_env_spec got = MOFB_ENV_SPEC_INIT;
  double obs[3], reward[2];
  (void)state;
  spec.name = "clonable";
  spec.objective_names = names;
  spec.max_steps = 10;
  expect_ok(mofb_env_create_custom(&env, &spec, &cb, m));
  expect_ok(mofb_env_reset(obs, 3, env, 0));
  expect_ok(step3(env, 1, obs, reward, NULL, NULL));

  expect_ok(mofb_env_clone(&copy, env));
  assert_non_null(copy);
  assert_int_equal(tracker.clones, 1);
  expect_ok(mofb_env_get_spec(&got, copy));
  assert_string_equal(got.name, "clonable");
  assert_string_equal(got.objective_names[1], "right");
  assert_int_equal(got.max_steps, 10);

  /* The copy starts fresh. */
  assert_int_equal(steps_of(copy), 0);
  expect_error(step3(copy, 0, obs, reward, NULL, NULL), MOFB_ESTATE, "before the first reset");
  expect_ok(mofb_env_reset(obs, 3, copy, 0));
  expect_ok(step3(copy, 0, obs, reward, NULL, NULL));
  /* Its own user data: id 101. */
  expect_double_eq(obs[2], 0.25 * 101);
  expect_double_eq(obs[0], 1.0);
  /* The original's model was not touched by the copy. */
  assert_int_equal(m->step_calls, 1);
  assert_int_equal(m->t, 1);
  expect_ok(step3(env, 1, obs, reward, NULL, NULL));
  expect_double_eq(obs[0], 2.0);
  expect_double_eq(obs[2], 0.25);
  assert_int_equal(steps_of(copy), 1);

  /* Clone of a clone; destroying in any order destroys each user_data once. */
  expect_ok(mofb_env_clone(&copy2, copy));
  assert_int_equal(tracker.clones, 2);
  mofb_env_destroy(env);
  assert_int_equal(tracker.destroyed, 1);
  expect_ok(mofb_env_reset(obs, 3, copy2, 3));
  expect_ok(step3(copy2, 0, obs, reward, NULL, NULL));
  expect_double_eq(obs[2], 0.25 * 201);
  mofb_env_destroy(copy2);
  assert_int_equal(tracker.destroyed, 2);
  mofb_env_destroy(copy);
  assert_int_equal(tracker.destroyed, 3);
}

static void test_clone_failing_callback(void **state) {
  Tracker tracker = {0, 0};
  Model *m = model_new(&tracker, 0);
  mofb_env *env = make_model_env(m, 1, 0);
  mofb_env *copy = SENTINEL_ENV;
  double obs[3], reward[2];
  (void)state;
  expect_ok(mofb_env_reset(obs, 3, env, 0));
  m->clone_code = 13;
  expect_error(mofb_env_clone(&copy, env), MOFB_ECALLBACK, "'clone'");
  assert_non_null(strstr(mofb_last_error(), "code 13"));
  assert_null(copy);
  assert_int_equal(tracker.clones, 0);
  assert_int_equal(tracker.destroyed, 0);
  /* The original is unaffected, its episode included. */
  expect_ok(step3(env, 0, obs, reward, NULL, NULL));
  m->clone_code = 0;
  expect_ok(mofb_env_clone(&copy, env));
  mofb_env_destroy(copy);
  mofb_env_destroy(env);
  assert_int_equal(tracker.destroyed, 2);
}

/* --- Reference front ----------------------------------------------------------------------- */

static void test_reference_front_not_supported(void **state) {
  Tracker tracker = {0, 0};
  mofb_env *env = make_model_env(model_new(&tracker, 0), 0, 0);
  double points[4];
  size_t num = 5;
  const uint32_t one[1] = {0};
  (void)state;
  expect_error(mofb_env_reference_front(NULL, 0, &num, env, 1.0, NULL, 0, 0), MOFB_ENOTSUP,
               "reference front");
  assert_int_equal(num, 0);
  expect_error(
      mofb_env_reference_front(points, 4, &num, env, 0.99, one, 1, MOFB_FRONT_NONDOMINATED),
      MOFB_ENOTSUP, "custom");
  /* Argument errors are still reported as such. */
  expect_error(mofb_env_reference_front(points, 4, &num, env, 1.0, NULL, 1, 0), MOFB_EINVAL,
               "objectives");
  expect_error(mofb_env_reference_front(points, 4, &num, env, 1.0, NULL, 0, 4), MOFB_EINVAL,
               "flags");
  mofb_env_destroy(env);
}

/* --- Batches ------------------------------------------------------------------------------- */

static void test_custom_batch(void **state) {
  Tracker tracker = {0, 0};
  Model *models[3];
  mofb_env *envs[3];
  double obs[9], reward[6];
  int32_t term[3], trunc[3];
  int32_t actions[3] = {0, 1, 2};
  size_t i;
  (void)state;
  for (i = 0; i < 3; ++i) {
    models[i] = model_new(&tracker, (int)i);
    envs[i] = make_model_env(models[i], 0, 0);
  }
  /* Environment i gets seed + i. */
  expect_ok(mofb_env_reset_batch(obs, 9, envs, 3, 500));
  for (i = 0; i < 3; ++i) {
    assert_true(models[i]->last_seed == 500 + i);
    expect_double_eq(obs[3 * i], (double)(500 + i));
    expect_double_eq(obs[3 * i + 1], 0.5);
  }
  /* Seeds wrap around like unsigned arithmetic. */
  expect_ok(mofb_env_reset_batch(obs, 9, envs, 3, UINT64_MAX));
  assert_true(models[0]->last_seed == UINT64_MAX);
  assert_true(models[1]->last_seed == 0);
  assert_true(models[2]->last_seed == 1);

  expect_ok(mofb_env_step_batch(obs, 9, reward, 6, term, trunc, 3, envs, 3, actions, 3));
  for (i = 0; i < 3; ++i) {
    expect_double_eq(obs[3 * i], 1.0);
    expect_double_eq(obs[3 * i + 1], (double)actions[i]);
    expect_double_eq(obs[3 * i + 2], 0.25 * (double)i);
    expect_double_eq(reward[2 * i], 1.5 * actions[i]);
    expect_double_eq(reward[2 * i + 1], -1.0);
    assert_int_equal(term[i], actions[i] == 2);
    assert_int_equal(trunc[i], 0);
    assert_int_equal(models[i]->step_calls, 1);
  }
  /* envs[2] terminated: a rejected batch calls no callback. */
  expect_error(mofb_env_step_batch(obs, 9, reward, 6, term, trunc, 3, envs, 3, actions, 3),
               MOFB_ESTATE, "envs[2]");
  for (i = 0; i < 3; ++i) assert_int_equal(models[i]->step_calls, 1);
  {
    int32_t bad[3] = {0, 3, 0};
    expect_ok(mofb_env_reset_batch(obs, 9, envs, 3, 0));
    expect_error(mofb_env_step_batch(obs, 9, reward, 6, NULL, NULL, 0, envs, 3, bad, 3),
                 MOFB_ERANGE, "actions[1] = 3");
    for (i = 0; i < 3; ++i) assert_int_equal(models[i]->step_calls, 1);
  }
  /* A callback failing mid-batch: the earlier environments have advanced, later ones not. */
  models[1]->step_code = 5;
  {
    int32_t zeros[3] = {0, 0, 0};
    expect_error(mofb_env_step_batch(obs, 9, reward, 6, NULL, NULL, 0, envs, 3, zeros, 3),
                 MOFB_ECALLBACK, "step");
    assert_int_equal(steps_of(envs[0]), 1);
    assert_int_equal(steps_of(envs[1]), 0);
    assert_int_equal(steps_of(envs[2]), 0);
    assert_int_equal(models[2]->step_calls, 1);
  }
  models[1]->step_code = 0;
  /* A reset callback failing mid-batch: the earlier environments were reset, the later ones
   * were not reached. */
  {
    const int before = models[2]->reset_calls;
    models[1]->reset_code = 3;
    expect_error(mofb_env_reset_batch(obs, 9, envs, 3, 0), MOFB_ECALLBACK, "'reset'");
    assert_non_null(strstr(mofb_last_error(), "code 3"));
    assert_int_equal(models[2]->reset_calls, before);
    assert_int_equal(steps_of(envs[0]), 0);
    {
      double o[3], r[2];
      expect_ok(step3(envs[0], 0, o, r, NULL, NULL));
      expect_error(step3(envs[1], 0, o, r, NULL, NULL), MOFB_ESTATE, "reset");
    }
    models[1]->reset_code = 0;
  }
  for (i = 0; i < 3; ++i) mofb_env_destroy(envs[i]);
  assert_int_equal(tracker.destroyed, 3);
}

/* A custom environment with DST's dimensions batches together with a built-in DST. */
typedef struct {
  int t;
} Walker;

static int walker_reset(void *user_data, uint64_t seed, double *obs, size_t obs_len) {
  Walker *w = (Walker *)user_data;
  (void)seed;
  (void)obs_len;
  w->t = 0;
  obs[0] = 0.0;
  obs[1] = 0.0;
  return 0;
}

static int walker_step(void *user_data, int32_t action, double *obs, size_t obs_len, double *reward,
                       size_t reward_len, int32_t *terminated, int32_t *truncated) {
  Walker *w = (Walker *)user_data;
  (void)obs_len, (void)reward_len, (void)terminated, (void)truncated;
  w->t++;
  obs[0] = (double)w->t;
  obs[1] = (double)action;
  reward[0] = 0.0;
  reward[1] = -1.0;
  return 0;
}

static void test_custom_and_builtin_batch(void **state) {
  Walker walker = {0};
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks cb;
  mofb_env *envs[2] = {NULL, NULL};
  mofb_env *ftn = NULL;
  mofb_env *mixed[2];
  double obs[4], reward[4];
  int32_t actions[2] = {3, 2};
  (void)state;
  expect_ok(mofb_env_callbacks_init(&cb, sizeof cb));
  cb.reset = walker_reset;
  cb.step = walker_step;
  spec.obs_dim = 2;
  spec.num_actions = 4;
  spec.reward_dim = 2;
  expect_ok(mofb_env_create(&envs[0], "dst-convex", NULL));
  expect_ok(mofb_env_create_custom(&envs[1], &spec, &cb, &walker));
  expect_ok(mofb_env_reset_batch(obs, 4, envs, 2, 0));
  expect_ok(mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, actions, 2));
  expect_double_eq(obs[0], 0.0);
  expect_double_eq(obs[1], 1.0);
  expect_double_eq(obs[2], 1.0);
  expect_double_eq(obs[3], 2.0);
  expect_double_eq(reward[1], -1.0);
  expect_double_eq(reward[3], -1.0);
  assert_int_equal(walker.t, 1);

  /* Different num_actions from the built-in: refused. */
  expect_ok(mofb_env_create(&ftn, "ftn-5", NULL));
  mixed[0] = ftn;
  mixed[1] = envs[1];
  expect_error(mofb_env_reset_batch(obs, 4, mixed, 2, 0), MOFB_EINVAL, "different dimensions");
  mofb_env_destroy(ftn);
  mofb_env_destroy(envs[0]);
  mofb_env_destroy(envs[1]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_default_names),
      cmocka_unit_test(test_library_guards_the_callbacks),
      cmocka_unit_test(test_max_steps_truncation),
      cmocka_unit_test(test_failing_reset),
      cmocka_unit_test(test_failing_step),
      cmocka_unit_test(test_callback_message),
      cmocka_unit_test(test_error_set),
      cmocka_unit_test(test_non_finite_outputs),
      cmocka_unit_test(test_destroy_once_on_failed_create),
      cmocka_unit_test(test_destroy_once_on_env_destroy),
      cmocka_unit_test(test_clone_without_callback),
      cmocka_unit_test(test_clone_with_callback),
      cmocka_unit_test(test_clone_failing_callback),
      cmocka_unit_test(test_reference_front_not_supported),
      cmocka_unit_test(test_custom_batch),
      cmocka_unit_test(test_custom_and_builtin_batch),
  };
  return cmocka_run_group_tests(tests, NULL, expect_report_teardown);
}
