/*
 * Continuous action spaces (since 1.2): the built-in mo-mountaincarcontinuous against an
 * independent transcription of Gymnasium's dynamics, user-defined continuous environments
 * (single and batched callbacks), the rules of a continuous spec, the 1.1 caller's view, and
 * the discrete agent's refusal.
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

#include "expect.h"

static mofb_env *make_car(int32_t obs_mode) {
  mofb_env *env = NULL;
  mofb_env_options opts = MOFB_ENV_OPTIONS_INIT;
  opts.obs_mode = obs_mode;
  expect_ok(mofb_env_create(&env, "mo-mountaincarcontinuous-v0", &opts));
  return env;
}

/* Gymnasium's Continuous_MountainCarEnv.step, transcribed: float64 arithmetic on the state,
 * which numpy then stores as float32. */
static int reference_step(double *position, double *velocity, double action) {
  const double force = action < -1.0 ? -1.0 : action > 1.0 ? 1.0 : action;
  double v = *velocity + force * 0.0015 - 0.0025 * cos(3.0 * *position);
  double x;
  if (v > 0.07) v = 0.07;
  if (v < -0.07) v = -0.07;
  x = *position + v;
  if (x > 0.6) x = 0.6;
  if (x < -1.2) x = -1.2;
  if (x == -1.2 && v < 0) v = 0;
  *position = (float)x;
  *velocity = (float)v;
  return x >= 0.45 && v >= 0.0;
}

static void test_spec_of_the_builtin(void **state) {
  mofb_env *env = make_car(MOFB_OBS_RAW);
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  double low[1], high[1];
  (void)state;
  expect_ok(mofb_env_get_spec(&spec, env));
  assert_string_equal(spec.name, "mo-mountaincarcontinuous");
  assert_int_equal(spec.obs_dim, 2);
  assert_int_equal(spec.num_actions, 0);
  assert_int_equal(spec.action_dim, 1);
  assert_int_equal(spec.reward_dim, 2);
  assert_int_equal(spec.max_steps, 999);
  assert_string_equal(spec.objective_names[0], "time");
  assert_string_equal(spec.objective_names[1], "fuel");
  assert_true(spec.action_low[0] == -1.0 && spec.action_high[0] == 1.0);
  assert_true(spec.reward_low[1] == -1.0 && spec.reward_high[1] == 0.0);
  expect_ok(mofb_env_action_bounds(low, high, 1, env));
  assert_true(low[0] == -1.0 && high[0] == 1.0);
  mofb_env_destroy(env);
}

/* A 1.1 caller's spec (72 bytes) gets the fields it knows, and nothing past them. */
static void test_a_1_1_caller_reads_its_part_of_the_spec(void **state) {
  mofb_env *env = make_car(MOFB_OBS_RAW);
  union {
    mofb_env_spec spec;
    unsigned char bytes[sizeof(mofb_env_spec)];
  } out;
  size_t i;
  const size_t size_1_1 = offsetof(mofb_env_spec, action_dim);
  (void)state;
  memset(&out, 0xCD, sizeof out);
  out.spec.struct_size = (uint32_t)size_1_1;
  expect_ok(mofb_env_get_spec(&out.spec, env));
  assert_int_equal(out.spec.obs_dim, 2);
  assert_int_equal(out.spec.num_actions, 0); /* its one sign that the actions are not discrete */
  for (i = size_1_1; i < sizeof out; ++i) assert_int_equal(out.bytes[i], 0xCD);
  mofb_env_destroy(env);
}

/* Every step equals the transcription above, bit for bit: full throttle right, then a
 * bang-bang policy that pumps energy and reaches the goal, then the left wall. */
static void test_dynamics_match_gymnasium(void **state) {
  mofb_env *env = make_car(MOFB_OBS_RAW);
  double obs[2], reward[2], x, v;
  int32_t terminated = 0, truncated = 0;
  int t, done = 0;
  (void)state;
  expect_ok(mofb_env_reset(obs, 2, env, 7));
  assert_true(obs[0] >= -0.6 && obs[0] < -0.4 && obs[1] == 0.0);
  assert_true(obs[0] == (double)(float)obs[0]); /* observations are float32 values */
  /* The reset state is float64 until the first step stores it as float32; the observation is
   * its float32 rounding. The same seed gives the same start. */
  x = obs[0];
  v = 0.0;
  {
    double again[2];
    expect_ok(mofb_env_reset(again, 2, env, 7));
    assert_true(again[0] == obs[0]);
  }
  for (t = 0; t < 999 && !done; ++t) {
    const double action = t < 3 ? 1.0 : (v >= 0 ? 1.0 : -1.0) * (t % 2 ? 0.75 : 1.0);
    double position = x, velocity = v;
    int reference_done;
    expect_ok(
        mofb_env_step_continuous(obs, 2, reward, 2, &terminated, &truncated, env, &action, 1));
    reference_done = reference_step(&position, &velocity, action);
    if (t == 0) {
      /* The first step started from the float64 reset position, which the float32 observation
       * rounded: allow that rounding once, then demand the bits. */
      assert_true(fabs(obs[0] - position) < 1e-7 && fabs(obs[1] - velocity) < 1e-7);
      x = obs[0];
      v = obs[1];
    } else {
      assert_true(obs[0] == position && obs[1] == velocity);
      x = position;
      v = velocity;
    }
    assert_true(reward[1] == (double)(float)(-action * action));
    assert_int_equal(terminated, reference_done);
    assert_true(reward[0] == (terminated ? 0.0 : -1.0));
    done = terminated || truncated;
  }
  assert_int_equal(terminated, 1); /* the pump reaches the flag well within 999 steps */
  assert_int_equal(truncated, 0);
  assert_true(obs[0] >= 0.45 && t < 300);

  /* Pumping on the left side only (braking on the right) swings the car into the left wall,
   * which stops it. */
  expect_ok(mofb_env_reset(obs, 2, env, 1));
  x = obs[0];
  v = 0.0;
  for (t = 0, done = 0; t < 999 && !done; ++t) {
    const double action = v < 0 ? -1.0 : x < -0.6 ? 1.0 : -0.2;
    double position = x, velocity = v;
    reference_step(&position, &velocity, action);
    expect_ok(
        mofb_env_step_continuous(obs, 2, reward, 2, &terminated, &truncated, env, &action, 1));
    if (t > 0) assert_true(obs[0] == position && obs[1] == velocity);
    x = obs[0];
    v = obs[1];
    done = obs[0] == (double)(float)-1.2 || terminated || truncated;
  }
  assert_true(obs[0] == (double)(float)-1.2 && obs[1] == 0.0 && !terminated);
  mofb_env_destroy(env);
}

static void test_truncation_and_scaled_observations(void **state) {
  mofb_env *env = make_car(MOFB_OBS_SCALED);
  double obs[2], reward[2], zero = 0.0;
  int32_t terminated = 0, truncated = 0;
  int t;
  (void)state;
  expect_ok(mofb_env_reset(obs, 2, env, 0));
  for (t = 0; t < 999; ++t) {
    expect_ok(mofb_env_step_continuous(obs, 2, reward, 2, &terminated, &truncated, env, &zero, 1));
    assert_true(obs[0] >= 0.0 && obs[0] <= 1.0 && obs[1] >= 0.0 && obs[1] <= 1.0);
    assert_true(reward[1] == 0.0); /* coasting costs no fuel */
    if (t < 998) assert_int_equal(truncated, 0);
  }
  assert_int_equal(terminated, 0); /* coasting never leaves the valley */
  assert_int_equal(truncated, 1);
  expect_error(mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, env, &zero, 1), MOFB_ESTATE,
               "reset");
  mofb_env_destroy(env);
}

static void test_the_discrete_agent_refuses_continuous_actions(void **state) {
  mofb_env *env = make_car(MOFB_OBS_SCALED);
  mofb_agent *agent = (mofb_agent *)(uintptr_t)1;
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  mofb_job *job = NULL;
  mofb_job_options job_opts = MOFB_JOB_OPTIONS_INIT;
  int32_t kind = -1;
  (void)state;
  job_opts.flags = MOFB_JOB_ALLOW_UNTRAINED;
  /* mofb_agent_create gives the environment the kind it needs (tests/c/test_continuous_agent.c). */
  expect_ok(mofb_agent_create(&agent, env, &opts));
  expect_ok(mofb_agent_get_kind(&kind, agent));
  assert_int_equal(kind, MOFB_AGENT_CONTINUOUS);
  mofb_agent_destroy(agent);
  /* An agent for discrete spaces of the same observation size cannot be given it. */
  opts.encoding = MOFB_ENCODING_RAW;
  expect_ok(mofb_agent_create_for_spaces(&agent, 2, 3, NULL, NULL, 0, &opts));
  expect_error(mofb_agent_train(agent, env, 10, 0, NULL, NULL), MOFB_ENOTSUP, "continuous actions");
  expect_error(mofb_job_create(&job, agent, env, &job_opts), MOFB_ENOTSUP, "continuous actions");
  assert_null(job);
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

/* --- User-defined continuous environments ------------------------------------------------ */

/* A point in the plane pushed by a 2-D force in [-1, 1] x [-0.5, 0.5]; reward (x, -|a|^2). */
typedef struct {
  double x, y;
  int steps, batch_calls;
} Point;

static int point_reset(void *user_data, uint64_t seed, double *obs, size_t obs_len) {
  Point *p = (Point *)user_data;
  (void)seed;
  (void)obs_len;
  p->x = p->y = 0.0;
  obs[0] = obs[1] = 0.0;
  return 0;
}

static void point_move(Point *p, const double *a, double *obs, double *reward) {
  p->x += a[0];
  p->y += a[1];
  ++p->steps;
  obs[0] = p->x;
  obs[1] = p->y;
  reward[0] = p->x;
  reward[1] = -(a[0] * a[0] + a[1] * a[1]);
}

static int point_step(void *user_data, const double *action, size_t action_len, double *obs,
                      size_t obs_len, double *reward, size_t reward_len, int32_t *terminated,
                      int32_t *truncated) {
  (void)obs_len;
  (void)reward_len;
  (void)truncated;
  if (action_len != 2) return 99;
  point_move((Point *)user_data, action, obs, reward);
  *terminated = ((Point *)user_data)->x >= 3.0;
  return 0;
}

static int point_step_batch(void *const *user_data, size_t count, const double *actions,
                            size_t actions_len, double *obs, size_t obs_len, double *rewards,
                            size_t rewards_len, int32_t *terminated, int32_t *truncated) {
  size_t i;
  (void)obs_len;
  (void)rewards_len;
  (void)truncated;
  if (actions_len != 2 * count) return 98;
  for (i = 0; i < count; ++i) {
    Point *p = (Point *)user_data[i];
    point_move(p, actions + 2 * i, obs + 2 * i, rewards + 2 * i);
    ++p->batch_calls;
    terminated[i] = p->x >= 3.0;
  }
  return 0;
}

static int point_clone(void *user_data, void **clone_out) {
  Point *copy = (Point *)calloc(1, sizeof *copy);
  (void)user_data;
  if (copy == NULL) return 1;
  *clone_out = copy;
  return 0;
}

/* Discrete callbacks, only ever refused here (never called). */
static int discrete_step(void *user_data, int32_t action, double *obs, size_t obs_len,
                         double *reward, size_t reward_len, int32_t *terminated,
                         int32_t *truncated) {
  (void)user_data, (void)action, (void)obs, (void)obs_len, (void)reward, (void)reward_len;
  (void)terminated, (void)truncated;
  return 97;
}

static int discrete_step_batch(void *const *user_data, size_t count, const int32_t *actions,
                               double *obs, size_t obs_len, double *rewards, size_t rewards_len,
                               int32_t *terminated, int32_t *truncated) {
  (void)user_data, (void)count, (void)actions, (void)obs, (void)obs_len, (void)rewards;
  (void)rewards_len, (void)terminated, (void)truncated;
  return 96;
}

/* A continuous step that returns a NaN observation: the library refuses what it returned. */
static int nan_step(void *user_data, const double *action, size_t action_len, double *obs,
                    size_t obs_len, double *reward, size_t reward_len, int32_t *terminated,
                    int32_t *truncated) {
  (void)user_data, (void)action, (void)action_len, (void)obs_len, (void)reward, (void)reward_len;
  (void)terminated, (void)truncated;
  obs[0] = NAN;
  obs[1] = 0.0;
  return 0;
}

static const double kActionLow[2] = {-1.0, -0.5}, kActionHigh[2] = {1.0, 0.5};

static mofb_env_spec point_spec(void) {
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  spec.obs_dim = 2;
  spec.reward_dim = 2;
  spec.max_steps = 50;
  spec.name = "user-point";
  spec.action_dim = 2;
  spec.action_low = kActionLow;
  spec.action_high = kActionHigh;
  return spec;
}

static mofb_env_callbacks point_callbacks(int batched) {
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  callbacks.reset = point_reset;
  callbacks.step_continuous = point_step;
  callbacks.clone = point_clone;
  callbacks.destroy = free;
  if (batched) callbacks.step_batch_continuous = point_step_batch;
  return callbacks;
}

static mofb_status create_point(mofb_env **out, const mofb_env_spec *spec,
                                const mofb_env_callbacks *callbacks, Point **state_out) {
  Point *p = (Point *)calloc(1, sizeof *p);
  assert_non_null(p);
  if (state_out != NULL) *state_out = p;
  return mofb_env_create_custom(out, spec, callbacks, p);
}

static void test_a_user_environment_steps_with_vectors(void **state) {
  const mofb_env_spec declared = point_spec();
  const mofb_env_callbacks callbacks = point_callbacks(0);
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env *env = NULL, *copy = NULL;
  Point *p = NULL;
  double obs[2], reward[2], action[2] = {0.75, -0.5};
  int32_t terminated = 0, truncated = 0;
  (void)state;
  expect_ok(create_point(&env, &declared, &callbacks, &p));
  expect_ok(mofb_env_get_spec(&spec, env));
  assert_int_equal(spec.action_dim, 2);
  assert_int_equal(spec.num_actions, 0);
  assert_true(spec.action_low != kActionLow); /* copied at creation */
  assert_true(spec.action_low[1] == -0.5 && spec.action_high[0] == 1.0);
  expect_ok(mofb_env_reset(obs, 2, env, 0));
  expect_ok(mofb_env_step_continuous(obs, 2, reward, 2, &terminated, &truncated, env, action, 2));
  assert_true(obs[0] == 0.75 && obs[1] == -0.5 && reward[1] == -(0.75 * 0.75 + 0.25));
  /* Out of the box: refused before the callback runs. */
  action[1] = 0.6;
  expect_error(mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, env, action, 2), MOFB_ERANGE,
               "action[1] = 0.6 is outside [-0.5, 0.5]");
  assert_int_equal(p->steps, 1);
  expect_error(mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 0), MOFB_EINVAL,
               "continuous actions");
  {
    /* What a continuous step callback returns is checked as a discrete one's. */
    mofb_env_callbacks bad = point_callbacks(0);
    mofb_env *broken = NULL;
    bad.step_continuous = nan_step;
    bad.clone = NULL;
    expect_ok(create_point(&broken, &declared, &bad, NULL));
    expect_ok(mofb_env_reset(obs, 2, broken, 0));
    action[1] = 0.0;
    expect_error(mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, broken, action, 2),
                 MOFB_ECALLBACK, "non-finite observation value at index 0");
    mofb_env_destroy(broken);
  }
  /* A clone is independent. */
  expect_ok(mofb_env_clone(&copy, env));
  expect_ok(mofb_env_get_spec(&spec, copy));
  assert_int_equal(spec.action_dim, 2);
  mofb_env_destroy(copy);
  mofb_env_destroy(env);
}

/* Copies with step_batch_continuous are stepped by one call to it; without it, one by one. */
static void test_batches_of_user_environments(void **state) {
  const mofb_env_spec spec = point_spec();
  int batched;
  (void)state;
  for (batched = 0; batched <= 1; ++batched) {
    const mofb_env_callbacks callbacks = point_callbacks(batched);
    mofb_env *env = NULL, *copy = NULL, *envs[2];
    Point *p = NULL;
    double obs[4], reward[4], actions[4] = {1.0, 0.0, -1.0, 0.5};
    int32_t terminated[2], truncated[2];
    int t;
    expect_ok(create_point(&env, &spec, &callbacks, &p));
    expect_ok(mofb_env_clone(&copy, env));
    envs[0] = env;
    envs[1] = copy;
    expect_ok(mofb_env_reset_batch(obs, 4, envs, 2, 0));
    for (t = 0; t < 3; ++t) {
      expect_ok(mofb_env_step_batch_continuous(obs, 4, reward, 4, terminated, truncated, 2, envs, 2,
                                               actions, 4));
    }
    assert_true(obs[0] == 3.0 && obs[2] == -3.0 && obs[3] == 1.5);
    assert_int_equal(terminated[0], 1);
    assert_int_equal(terminated[1], 0);
    assert_int_equal(p->steps, 3);
    assert_int_equal(p->batch_calls, batched ? 3 : 0);
    /* The ended episode is refused for the whole batch, before anything moves. */
    expect_error(
        mofb_env_step_batch_continuous(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, actions, 4),
        MOFB_ESTATE, "envs[0] has no running episode");
    mofb_env_destroy(copy);
    mofb_env_destroy(env);
  }
}

static void test_invalid_continuous_specs_are_refused_by_name(void **state) {
  mofb_env *env = (mofb_env *)(uintptr_t)1;
  mofb_env_spec spec;
  mofb_env_callbacks callbacks;
  const double infinite[2] = {-INFINITY, 0.0}, reversed_low[2] = {1.0, 0.0},
               reversed_high[2] = {0.0, 1.0};
  (void)state;

  spec = point_spec();
  callbacks = point_callbacks(0);
  spec.num_actions = 4;
  expect_error(create_point(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "both num_actions (4) and action_dim (2)");
  assert_null(env);

  spec = point_spec();
  spec.action_high = NULL;
  expect_error(create_point(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "spec->action_high is NULL");
  spec = point_spec();
  spec.action_low = infinite;
  expect_error(create_point(&env, &spec, &callbacks, NULL), MOFB_EINVAL, "must be finite");
  spec = point_spec();
  spec.action_low = reversed_low;
  spec.action_high = reversed_high;
  expect_error(create_point(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "spec.action_low[0] = 1 is above spec.action_high[0] = 0");
  spec = point_spec();
  spec.action_dim = 5000;
  expect_error(create_point(&env, &spec, &callbacks, NULL), MOFB_ERANGE,
               "spec->action_dim is 5000");

  /* The callbacks of the other kind. */
  spec = point_spec();
  callbacks.step_continuous = NULL;
  expect_error(create_point(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "callbacks->step_continuous is NULL");
  callbacks = point_callbacks(1);
  spec.action_dim = 0;
  spec.action_low = spec.action_high = NULL;
  spec.num_actions = 2;
  expect_error(create_point(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "callbacks->step_continuous is set but spec->action_dim is 0");
  /* Bounds without a dimension are a mistake too (given a discrete step, so that the spec
   * itself is what is refused). */
  spec = point_spec();
  spec.action_dim = 0;
  spec.num_actions = 2;
  callbacks = point_callbacks(0);
  callbacks.step_continuous = NULL;
  callbacks.step = discrete_step;
  expect_error(create_point(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "spec->action_low is set but spec->action_dim is 0");
  spec.action_low = NULL;
  expect_error(create_point(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "spec->action_high is set but spec->action_dim is 0");
  /* A continuous spec with a discrete batched step. */
  spec = point_spec();
  callbacks = point_callbacks(0);
  callbacks.step_batch = discrete_step_batch;
  expect_error(create_point(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "callbacks->step_batch is set but spec->action_dim is 2");
  assert_null(env);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_spec_of_the_builtin),
      cmocka_unit_test(test_a_1_1_caller_reads_its_part_of_the_spec),
      cmocka_unit_test(test_dynamics_match_gymnasium),
      cmocka_unit_test(test_truncation_and_scaled_observations),
      cmocka_unit_test(test_the_discrete_agent_refuses_continuous_actions),
      cmocka_unit_test(test_a_user_environment_steps_with_vectors),
      cmocka_unit_test(test_batches_of_user_environments),
      cmocka_unit_test(test_invalid_continuous_specs_are_refused_by_name),
  };
  return cmocka_run_group_tests(tests, NULL, expect_report_teardown);
}
