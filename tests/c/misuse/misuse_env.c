/* Misuse of env.h and sys/env_impl.h. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <mofb.h>

#include "misuse/misuse.h"

#define HUGE_LEN ((size_t)-1)
#define SENTINEL_ENV ((mofb_env *)(uintptr_t)0x1)

static void options_and_struct_inits(void **state) {
  mofb_env_options opts;
  mofb_env_spec spec;
  mofb_env_callbacks callbacks;
  const size_t bad_sizes[] = {0, 4, sizeof(mofb_env_options) - 1, sizeof(mofb_env_options) + 8,
                              HUGE_LEN};
  size_t i;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_env_options_init(NULL, sizeof opts), MOFB_EINVAL, "opts is NULL");
  MISUSE(MISUSE_NULL, mofb_env_spec_init(NULL, sizeof spec), MOFB_EINVAL, "spec is NULL");
  MISUSE(MISUSE_NULL, mofb_env_callbacks_init(NULL, sizeof callbacks), MOFB_EINVAL,
         "callbacks is NULL");
  for (i = 0; i < MISUSE_ARRAY_LEN(bad_sizes); ++i) {
    MISUSE(MISUSE_VERSION, mofb_env_options_init(&opts, bad_sizes[i]), MOFB_EVERSION,
           "struct_size");
    MISUSE(MISUSE_VERSION, mofb_env_spec_init(&spec, bad_sizes[i]), MOFB_EVERSION, "struct_size");
    MISUSE(MISUSE_VERSION, mofb_env_callbacks_init(&callbacks, bad_sizes[i]), MOFB_EVERSION,
           "struct_size");
  }
}

static void builtin_ids(void **state) {
  const char *id = "untouched";
  const size_t count = mofb_env_builtin_count();
  (void)state;
  /* No arguments to get wrong; the count is fixed, whatever happened before. */
  MISUSE_SAFE(
      MISUSE_ORDER, mofb_env_builtin_count(),
      (mofb_env_builtin_id(&id, HUGE_LEN), mofb_env_builtin_count() == count && count == 10));
  MISUSE_SAFE(MISUSE_ORDER, mofb_env_builtin_count_all(),
              (mofb_env_builtin_id_all(&id, HUGE_LEN), mofb_env_builtin_count_all() == 11));
  MISUSE(MISUSE_NULL, mofb_env_builtin_id_all(NULL, 0), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_VALUE, mofb_env_builtin_id_all(&id, 11), MOFB_ERANGE, "index 11");
  MISUSE(MISUSE_NULL, mofb_env_builtin_id(NULL, 0), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_VALUE, mofb_env_builtin_id(&id, count), MOFB_ERANGE, "index 10");
  MISUSE(MISUSE_VALUE, mofb_env_builtin_id(&id, HUGE_LEN), MOFB_ERANGE, "out of range");
  assert_null(id); /* a failed call sets *out to NULL */
}

static void create(void **state) {
  mofb_env *env = SENTINEL_ENV;
  mofb_env_options opts = MOFB_ENV_OPTIONS_INIT;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_env_create(NULL, "dst-convex", NULL), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_create(&env, NULL, NULL), MOFB_EINVAL, "id is NULL");
  assert_null(env); /* failures set *out to NULL */
  env = SENTINEL_ENV;
  MISUSE(MISUSE_VALUE, mofb_env_create(&env, "", NULL), MOFB_ENOTFOUND, "unknown environment");
  assert_null(env);
  MISUSE(MISUSE_VALUE, mofb_env_create(&env, "dst-convex\n", NULL), MOFB_ENOTFOUND,
         "unknown environment");
  opts.obs_mode = -1;
  MISUSE(MISUSE_VALUE, mofb_env_create(&env, "dst-convex", &opts), MOFB_EINVAL, "obs_mode");
  opts.obs_mode = 2;
  MISUSE(MISUSE_VALUE, mofb_env_create(&env, "ftn-5", &opts), MOFB_EINVAL, "obs_mode");
  opts.obs_mode = MOFB_OBS_RAW;
  opts.struct_size = 0;
  MISUSE(MISUSE_VERSION, mofb_env_create(&env, "dst-convex", &opts), MOFB_EVERSION, "struct_size");
  opts.struct_size = 4; /* (larger sizes with a set tail: test_env_api.c) */
  MISUSE(MISUSE_VERSION, mofb_env_create(&env, "dst-convex", &opts), MOFB_EVERSION, "struct_size");
  assert_null(env);
}

static void clone_and_destroy(void **state) {
  mofb_env *custom = misuse_custom_env(3);
  mofb_env *copy = SENTINEL_ENV;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_env_clone(NULL, custom), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_clone(&copy, NULL), MOFB_EINVAL, "env is NULL");
  assert_null(copy);
  copy = SENTINEL_ENV;
  MISUSE(MISUSE_ORDER, mofb_env_clone(&copy, custom), MOFB_ENOTSUP, "no clone callback");
  assert_null(copy);
  MISUSE_SAFE(MISUSE_NULL, mofb_env_destroy(NULL), (mofb_env_destroy(NULL), 1));
  mofb_env_destroy(custom);
}

static void description(void **state) {
  mofb_env *env = misuse_env("dst-convex");
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  const char *name = "untouched";
  double low[3], high[3];
  (void)state;
  MISUSE(MISUSE_NULL, mofb_env_get_spec(NULL, env), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_get_spec(&spec, NULL), MOFB_EINVAL, "env is NULL");
  spec.struct_size = 0;
  MISUSE(MISUSE_VERSION, mofb_env_get_spec(&spec, env), MOFB_EVERSION, "struct_size");
  spec.struct_size = 3;
  MISUSE(MISUSE_VERSION, mofb_env_get_spec(&spec, env), MOFB_EVERSION, "struct_size");

  MISUSE(MISUSE_NULL, mofb_env_objective_name(NULL, env, 0), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_objective_name(&name, NULL, 0), MOFB_EINVAL, "env is NULL");
  MISUSE(MISUSE_VALUE, mofb_env_objective_name(&name, env, 2), MOFB_ERANGE, "index 2");
  MISUSE(MISUSE_VALUE, mofb_env_objective_name(&name, env, HUGE_LEN), MOFB_ERANGE, "out of range");
  assert_null(name);

  MISUSE(MISUSE_NULL, mofb_env_obs_bounds(NULL, high, 2, env), MOFB_EINVAL, "low_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_obs_bounds(low, NULL, 2, env), MOFB_EINVAL, "high_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_obs_bounds(low, high, 2, NULL), MOFB_EINVAL, "env is NULL");
  MISUSE(MISUSE_LENGTH, mofb_env_obs_bounds(low, high, 0, env), MOFB_ERANGE, "len is 0");
  MISUSE(MISUSE_LENGTH, mofb_env_obs_bounds(low, high, 3, env), MOFB_ERANGE, "len is 3");
  MISUSE(MISUSE_LENGTH, mofb_env_obs_bounds(low, high, HUGE_LEN, env), MOFB_ERANGE, "len is");
  MISUSE(MISUSE_NULL, mofb_env_reward_bounds(NULL, high, 2, env), MOFB_EINVAL, "low_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_reward_bounds(low, NULL, 2, env), MOFB_EINVAL, "high_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_reward_bounds(low, high, 2, NULL), MOFB_EINVAL, "env is NULL");
  MISUSE(MISUSE_LENGTH, mofb_env_reward_bounds(low, high, 1, env), MOFB_ERANGE, "len is 1");
  MISUSE(MISUSE_LENGTH, mofb_env_reward_bounds(low, high, HUGE_LEN, env), MOFB_ERANGE, "len is");
  mofb_env_destroy(env);
}

static void reset_and_step(void **state) {
  mofb_env *env = misuse_env("dst-convex");
  double obs[2], reward[2];
  int32_t terminated = 0, truncated = 0;
  uint64_t steps = 99;
  (void)state;
  /* Stepping needs a running episode. */
  MISUSE(MISUSE_ORDER, mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 0),
         MOFB_ESTATE, "reset");
  MISUSE(MISUSE_NULL, mofb_env_reset(NULL, 2, env, 0), MOFB_EINVAL, "obs_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_reset(obs, 2, NULL, 0), MOFB_EINVAL, "env is NULL");
  MISUSE(MISUSE_LENGTH, mofb_env_reset(obs, 0, env, 0), MOFB_ERANGE, "obs_len is 0");
  MISUSE(MISUSE_LENGTH, mofb_env_reset(obs, 1, env, 0), MOFB_ERANGE, "obs_len is 1");
  MISUSE(MISUSE_LENGTH, mofb_env_reset(obs, HUGE_LEN, env, 0), MOFB_ERANGE, "obs_len");
  expect_ok(mofb_env_reset(obs, 2, env, 0));

  MISUSE(MISUSE_NULL, mofb_env_step(NULL, 2, reward, 2, NULL, NULL, env, 0), MOFB_EINVAL,
         "obs_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_step(obs, 2, NULL, 2, NULL, NULL, env, 0), MOFB_EINVAL,
         "reward_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_step(obs, 2, reward, 2, NULL, NULL, NULL, 0), MOFB_EINVAL,
         "env is NULL");
  MISUSE(MISUSE_LENGTH, mofb_env_step(obs, 3, reward, 2, NULL, NULL, env, 0), MOFB_ERANGE,
         "obs_len is 3");
  MISUSE(MISUSE_LENGTH, mofb_env_step(obs, 2, reward, 0, NULL, NULL, env, 0), MOFB_ERANGE,
         "reward_len is 0");
  MISUSE(MISUSE_LENGTH, mofb_env_step(obs, 2, reward, HUGE_LEN, NULL, NULL, env, 0), MOFB_ERANGE,
         "reward_len");
  MISUSE(MISUSE_VALUE, mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, -1), MOFB_ERANGE,
         "action -1 is out of range");
  MISUSE(MISUSE_VALUE, mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, 4), MOFB_ERANGE,
         "action 4 is out of range");
  MISUSE(MISUSE_VALUE, mofb_env_step(obs, 2, reward, 2, NULL, NULL, env, INT32_MAX), MOFB_ERANGE,
         "out of range");
  /* None of the failed steps advanced the episode. */
  expect_ok(mofb_env_episode_steps(&steps, env));
  assert_int_equal(steps, 0);

  /* Down from the start reaches the first treasure: the episode ends, stepping is refused. */
  expect_ok(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 1));
  assert_int_equal(terminated, 1);
  MISUSE(MISUSE_ORDER, mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 1),
         MOFB_ESTATE, "reset");

  MISUSE(MISUSE_NULL, mofb_env_episode_steps(NULL, env), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_episode_steps(&steps, NULL), MOFB_EINVAL, "env is NULL");
  mofb_env_destroy(env);
}

/* Continuous actions (since 1.2): the wrong kind of step either way, lengths, NaN, infinities
 * and values outside the box, none of which advances the episode. */
static mofb_status misuse_factory(mofb_env **out, const mofb_env_options *opts, void *data) {
  (void)opts, (void)data;
  *out = NULL;
  return MOFB_OK; /* "succeeds" without an environment: the registry must refuse that */
}

/* Registered environments and outcome features (since 1.2). */
static void registry_and_features(void **state) {
  mofb_env *env = (mofb_env *)(uintptr_t)1, *car = misuse_env("mo-mountaincarcontinuous");
  const char *id = NULL;
  double features[1], obs[2], reward[2], action = 0.1;
  char long_id[300];
  (void)state;
  memset(long_id, 'x', sizeof long_id - 1);
  long_id[sizeof long_id - 1] = '\0';
  MISUSE(MISUSE_NULL, mofb_env_register(NULL, misuse_factory, NULL), MOFB_EINVAL, "id is NULL");
  MISUSE(MISUSE_NULL, mofb_env_register("misuse-x", NULL, NULL), MOFB_EINVAL, "factory is NULL");
  MISUSE(MISUSE_LENGTH, mofb_env_register(long_id, misuse_factory, NULL), MOFB_ERANGE, "1 to 255");
  MISUSE(MISUSE_VALUE, mofb_env_register("bad\tid", misuse_factory, NULL), MOFB_EINVAL,
         "non-printable");
  MISUSE(MISUSE_VALUE, mofb_env_register("ftn-6", misuse_factory, NULL), MOFB_EINVAL, "built-in");
  expect_ok(mofb_env_register("misuse-null-factory", misuse_factory, NULL));
  MISUSE(MISUSE_VALUE, mofb_env_register("misuse-null-factory", misuse_factory, NULL), MOFB_EINVAL,
         "already registered");
  MISUSE(MISUSE_CALLBACK, mofb_env_create(&env, "misuse-null-factory", NULL), MOFB_ECALLBACK,
         "returned no environment");
  assert_null(env);
  /* A failed registration adds nothing. */
  {
    const size_t count = mofb_env_registered_count();
    MISUSE_SAFE(
        MISUSE_ORDER, mofb_env_registered_count(),
        (mofb_env_register("ftn-6", misuse_factory, NULL), mofb_env_registered_count() == count));
  }
  MISUSE(MISUSE_NULL, mofb_env_registered_id(NULL, 0), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_VALUE, mofb_env_registered_id(&id, mofb_env_registered_count()), MOFB_ERANGE,
         "out of range");
  MISUSE(MISUSE_VALUE, mofb_env_registered_id(&id, (size_t)-1), MOFB_ERANGE, "out of range");

  MISUSE(MISUSE_NULL, mofb_env_outcome_features(features, 1, NULL), MOFB_EINVAL, "env is NULL");
  MISUSE(MISUSE_VALUE, mofb_env_outcome_features(features, 1, car), MOFB_EINVAL,
         "declares no outcome features");
  expect_ok(mofb_env_reset(obs, 2, car, 0));
  expect_ok(mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, car, &action, 1));
  MISUSE(MISUSE_VALUE, mofb_env_outcome_features(NULL, 0, car), MOFB_EINVAL,
         "declares no outcome features");
  mofb_env_destroy(car);
}

static void continuous_actions(void **state) {
  mofb_env *car = misuse_env("mo-mountaincarcontinuous"), *grid = misuse_env("dst-convex");
  mofb_env *copy = NULL, *envs[2], *mixed[2];
  double obs[4], reward[4], low[1], high[1], action[2] = {0.5, 0.5};
  int32_t terminated[2], truncated[2];
  uint64_t steps = 0;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_env_action_bounds(NULL, high, 1, car), MOFB_EINVAL, "low_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_action_bounds(low, NULL, 1, car), MOFB_EINVAL, "high_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_action_bounds(low, high, 1, NULL), MOFB_EINVAL, "env is NULL");
  MISUSE(MISUSE_LENGTH, mofb_env_action_bounds(low, high, 2, car), MOFB_ERANGE, "len is 2");
  MISUSE(MISUSE_VALUE, mofb_env_action_bounds(low, high, 1, grid), MOFB_EINVAL, "discrete actions");
  expect_ok(mofb_env_action_bounds(low, high, 1, car));
  assert_true(low[0] == -1.0 && high[0] == 1.0);

  MISUSE(MISUSE_ORDER, mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, car, action, 1),
         MOFB_ESTATE, "before the first reset");
  expect_ok(mofb_env_reset(obs, 2, car, 3));
  MISUSE(MISUSE_NULL, mofb_env_step_continuous(NULL, 2, reward, 2, NULL, NULL, car, action, 1),
         MOFB_EINVAL, "obs_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_step_continuous(obs, 2, NULL, 2, NULL, NULL, car, action, 1),
         MOFB_EINVAL, "reward_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, NULL, action, 1),
         MOFB_EINVAL, "env is NULL");
  MISUSE(MISUSE_NULL, mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, car, NULL, 1),
         MOFB_EINVAL, "action is NULL");
  MISUSE(MISUSE_LENGTH, mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, car, action, 2),
         MOFB_ERANGE, "action_len is 2");
  MISUSE(MISUSE_LENGTH, mofb_env_step_continuous(obs, 1, reward, 2, NULL, NULL, car, action, 1),
         MOFB_ERANGE, "obs_len is 1");
  action[0] = NAN;
  MISUSE(MISUSE_NUMBER, mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, car, action, 1),
         MOFB_EINVAL, "action[0] is nan, not a finite number");
  action[0] = INFINITY;
  MISUSE(MISUSE_NUMBER, mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, car, action, 1),
         MOFB_EINVAL, "action[0] is inf");
  action[0] = 1.0000001;
  MISUSE(MISUSE_NUMBER, mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, car, action, 1),
         MOFB_ERANGE, "outside [-1, 1]");
  MISUSE(MISUSE_VALUE, mofb_env_step(obs, 2, reward, 2, NULL, NULL, car, 0), MOFB_EINVAL,
         "continuous actions (action_dim 1)");
  expect_ok(mofb_env_reset(obs, 2, grid, 0));
  action[0] = 0.5;
  MISUSE(MISUSE_VALUE, mofb_env_step_continuous(obs, 2, reward, 2, NULL, NULL, grid, action, 1),
         MOFB_EINVAL, "discrete actions");
  /* None of the refused steps advanced either episode. */
  expect_ok(mofb_env_episode_steps(&steps, car));
  assert_int_equal(steps, 0);
  expect_ok(mofb_env_episode_steps(&steps, grid));
  assert_int_equal(steps, 0);

  expect_ok(mofb_env_clone(&copy, car));
  envs[0] = car;
  envs[1] = copy;
  mixed[0] = car;
  mixed[1] = grid;
  expect_ok(mofb_env_reset_batch(obs, 4, envs, 2, 0));
  MISUSE(MISUSE_NULL,
         mofb_env_step_batch_continuous(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, NULL, 2),
         MOFB_EINVAL, "actions is NULL");
  MISUSE(MISUSE_NULL,
         mofb_env_step_batch_continuous(NULL, 4, reward, 4, NULL, NULL, 0, envs, 2, action, 2),
         MOFB_EINVAL, "obs_out is NULL");
  MISUSE(MISUSE_LENGTH,
         mofb_env_step_batch_continuous(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, action, 1),
         MOFB_ERANGE, "actions_len is 1");
  MISUSE(MISUSE_LENGTH,
         mofb_env_step_batch_continuous(obs, 4, reward, 4, terminated, truncated, 1, envs, 2,
                                        action, 2),
         MOFB_ERANGE, "flags_len is 1");
  MISUSE(MISUSE_VALUE,
         mofb_env_step_batch_continuous(obs, 4, reward, 4, NULL, NULL, 0, mixed, 2, action, 2),
         MOFB_EINVAL, "different dimensions");
  action[1] = -2.0;
  MISUSE(MISUSE_NUMBER,
         mofb_env_step_batch_continuous(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, action, 2),
         MOFB_ERANGE, "actions[1] = -2");
  action[1] = NAN;
  MISUSE(MISUSE_NUMBER,
         mofb_env_step_batch_continuous(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, action, 2),
         MOFB_EINVAL, "actions[1] is nan");
  /* A refused batch moved neither environment. */
  expect_ok(mofb_env_episode_steps(&steps, car));
  assert_int_equal(steps, 0);
  expect_ok(mofb_env_episode_steps(&steps, copy));
  assert_int_equal(steps, 0);
  {
    /* A batch of discrete environments refuses continuous actions. */
    mofb_env *grid_copy = NULL, *grids[2];
    expect_ok(mofb_env_clone(&grid_copy, grid));
    grids[0] = grid;
    grids[1] = grid_copy;
    expect_ok(mofb_env_reset_batch(obs, 4, grids, 2, 0));
    MISUSE(MISUSE_VALUE,
           mofb_env_step_batch_continuous(obs, 4, reward, 4, NULL, NULL, 0, grids, 2, action, 2),
           MOFB_EINVAL, "discrete actions: step the batch with action indices");
    mofb_env_destroy(grid_copy);
  }
  action[1] = 0.25;
  MISUSE(MISUSE_VALUE,
         mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, terminated, 2), MOFB_EINVAL,
         "continuous actions");
  expect_ok(mofb_env_step_batch_continuous(obs, 4, reward, 4, terminated, truncated, 2, envs, 2,
                                           action, 2));
  assert_true(reward[0] == -1.0 && reward[1] == -0.25 && reward[3] == (double)(float)-0.0625);
  mofb_env_destroy(copy);
  mofb_env_destroy(grid);
  mofb_env_destroy(car);
}

static void batches(void **state) {
  mofb_env *a = misuse_env("dst-convex"), *b = misuse_env("dst-convex"),
           *other = misuse_env("ftn-5");
  mofb_env *envs[2], *mixed[2], *with_null[2], *repeated[2];
  double obs[4], reward[4];
  int32_t actions[2] = {0, 0}, terminated[2], truncated[2];
  (void)state;
  envs[0] = a;
  envs[1] = b;
  mixed[0] = a;
  mixed[1] = other;
  with_null[0] = a;
  with_null[1] = NULL;
  repeated[0] = a;
  repeated[1] = a;

  MISUSE(MISUSE_NULL, mofb_env_reset_batch(NULL, 4, envs, 2, 0), MOFB_EINVAL, "obs_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_reset_batch(obs, 4, NULL, 2, 0), MOFB_EINVAL, "envs is NULL");
  MISUSE(MISUSE_NULL, mofb_env_reset_batch(obs, 4, with_null, 2, 0), MOFB_EINVAL,
         "envs[1] is NULL");
  MISUSE(MISUSE_LENGTH, mofb_env_reset_batch(obs, 4, envs, 0, 0), MOFB_ERANGE, "num_envs is 0");
  MISUSE(MISUSE_LENGTH, mofb_env_reset_batch(obs, 3, envs, 2, 0), MOFB_ERANGE, "obs_len is 3");
  MISUSE(MISUSE_LENGTH, mofb_env_reset_batch(obs, 4, envs, HUGE_LEN, 0), MOFB_ERANGE, "obs_len");
  MISUSE(MISUSE_VALUE, mofb_env_reset_batch(obs, 4, mixed, 2, 0), MOFB_EINVAL,
         "different dimensions");

  /* Stepping a batch before its environments were reset. */
  MISUSE(MISUSE_ORDER,
         mofb_env_step_batch(obs, 4, reward, 4, terminated, truncated, 2, envs, 2, actions, 2),
         MOFB_ESTATE, "reset it first");
  expect_ok(mofb_env_reset_batch(obs, 4, envs, 2, 0));
  MISUSE(MISUSE_NULL, mofb_env_step_batch(NULL, 4, reward, 4, NULL, NULL, 0, envs, 2, actions, 2),
         MOFB_EINVAL, "obs_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_step_batch(obs, 4, NULL, 4, NULL, NULL, 0, envs, 2, actions, 2),
         MOFB_EINVAL, "reward_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, NULL, 2, actions, 2),
         MOFB_EINVAL, "envs is NULL");
  MISUSE(MISUSE_NULL, mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, NULL, 2),
         MOFB_EINVAL, "actions is NULL");
  MISUSE(MISUSE_NULL,
         mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, with_null, 2, actions, 2),
         MOFB_EINVAL, "envs[1] is NULL");
  MISUSE(MISUSE_LENGTH, mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, envs, 0, actions, 2),
         MOFB_ERANGE, "num_envs is 0");
  MISUSE(MISUSE_LENGTH, mofb_env_step_batch(obs, 2, reward, 4, NULL, NULL, 0, envs, 2, actions, 2),
         MOFB_ERANGE, "obs_len is 2");
  MISUSE(MISUSE_LENGTH, mofb_env_step_batch(obs, 4, reward, 5, NULL, NULL, 0, envs, 2, actions, 2),
         MOFB_ERANGE, "reward_len is 5");
  MISUSE(MISUSE_LENGTH, mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, actions, 1),
         MOFB_ERANGE, "actions_len is 1");
  MISUSE(MISUSE_LENGTH,
         mofb_env_step_batch(obs, 4, reward, 4, terminated, truncated, 1, envs, 2, actions, 2),
         MOFB_ERANGE, "flags_len is 1");
  MISUSE(MISUSE_LENGTH,
         mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, envs, HUGE_LEN, actions, 2),
         MOFB_ERANGE, "len");
  MISUSE(MISUSE_VALUE,
         mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, repeated, 2, actions, 2),
         MOFB_EINVAL, "repeats envs[0]");
  MISUSE(MISUSE_VALUE, mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, mixed, 2, actions, 2),
         MOFB_EINVAL, "different dimensions");
  actions[1] = 7;
  MISUSE(MISUSE_VALUE, mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, actions, 2),
         MOFB_ERANGE, "actions[1] = 7");
  actions[1] = -3;
  MISUSE(MISUSE_VALUE, mofb_env_step_batch(obs, 4, reward, 4, NULL, NULL, 0, envs, 2, actions, 2),
         MOFB_ERANGE, "actions[1] = -3");
  mofb_env_destroy(a);
  mofb_env_destroy(b);
  mofb_env_destroy(other);
}

static void reference_front(void **state) {
  mofb_env *env = misuse_env("dst-convex");
  mofb_env *custom = misuse_custom_env(3);
  double points[4];
  size_t num = 0;
  const uint32_t out_of_range[] = {2}, repeated[] = {0, 0}, three[] = {0, 1, 0};
  const double bad_gammas[] = {0.0, -0.5, 1.5, NAN, INFINITY, -INFINITY};
  size_t i;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_env_reference_front(NULL, 0, NULL, env, 1.0, NULL, 0, 0), MOFB_EINVAL,
         "num_points_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_reference_front(NULL, 0, &num, NULL, 1.0, NULL, 0, 0), MOFB_EINVAL,
         "env is NULL");
  MISUSE(MISUSE_NULL, mofb_env_reference_front(NULL, 4, &num, env, 1.0, NULL, 0, 0), MOFB_EINVAL,
         "points_out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_reference_front(NULL, 0, &num, env, 1.0, NULL, 1, 0), MOFB_EINVAL,
         "objectives is NULL");
  num = 0;
  MISUSE(MISUSE_LENGTH, mofb_env_reference_front(points, 4, &num, env, 1.0, NULL, 0, 0),
         MOFB_ERANGE, "points_len is 4");
  assert_int_equal(num, 10); /* the count is still reported */
  for (i = 0; i < MISUSE_ARRAY_LEN(bad_gammas); ++i)
    MISUSE(MISUSE_NUMBER, mofb_env_reference_front(NULL, 0, &num, env, bad_gammas[i], NULL, 0, 0),
           MOFB_EINVAL, "gamma");
  MISUSE(MISUSE_VALUE, mofb_env_reference_front(NULL, 0, &num, env, 1.0, out_of_range, 1, 0),
         MOFB_ERANGE, "objectives");
  MISUSE(MISUSE_VALUE, mofb_env_reference_front(NULL, 0, &num, env, 1.0, repeated, 2, 0),
         MOFB_EINVAL, "objectives");
  MISUSE(MISUSE_LENGTH, mofb_env_reference_front(NULL, 0, &num, env, 1.0, three, 3, 0), MOFB_ERANGE,
         "num_objectives is 3");
  MISUSE(MISUSE_LENGTH, mofb_env_reference_front(NULL, 0, &num, env, 1.0, three, HUGE_LEN, 0),
         MOFB_ERANGE, "num_objectives is");
  MISUSE(MISUSE_VALUE, mofb_env_reference_front(NULL, 0, &num, env, 1.0, NULL, 0, 0x80u),
         MOFB_EINVAL, "flags has unknown bits");
  MISUSE(MISUSE_ORDER, mofb_env_reference_front(NULL, 0, &num, custom, 1.0, NULL, 0, 0),
         MOFB_ENOTSUP, "reference front");
  mofb_env_destroy(env);
  mofb_env_destroy(custom);
}

/* --- User-defined environments ---------------------------------------------------------- */

static int destroyed;
static void count_destroy(void *user_data) {
  (void)user_data;
  ++destroyed;
}
static int ok_reset(void *user_data, uint64_t seed, double *obs_out, size_t obs_len) {
  size_t i;
  (void)user_data;
  (void)seed;
  for (i = 0; i < obs_len; ++i) obs_out[i] = 0.0;
  return 0;
}
static int failing_reset(void *user_data, uint64_t seed, double *obs_out, size_t obs_len) {
  (void)user_data;
  (void)seed;
  (void)obs_out;
  (void)obs_len;
  return 42;
}
static int nan_reset(void *user_data, uint64_t seed, double *obs_out, size_t obs_len) {
  (void)user_data;
  (void)seed;
  obs_out[obs_len - 1] = NAN;
  return 0;
}
static int inf_reward_step(void *user_data, int32_t action, double *obs_out, size_t obs_len,
                           double *reward_out, size_t reward_len, int32_t *terminated_out,
                           int32_t *truncated_out) {
  (void)user_data;
  (void)action;
  (void)obs_len;
  (void)terminated_out;
  (void)truncated_out;
  obs_out[0] = 1.0;
  reward_out[reward_len - 1] = INFINITY;
  return 0;
}
static int failing_step(void *user_data, int32_t action, double *obs_out, size_t obs_len,
                        double *reward_out, size_t reward_len, int32_t *terminated_out,
                        int32_t *truncated_out) {
  (void)user_data;
  (void)action;
  (void)obs_out;
  (void)obs_len;
  (void)reward_out;
  (void)reward_len;
  (void)terminated_out;
  (void)truncated_out;
  return -7;
}

static void create_custom(void **state) {
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  mofb_env *env = SENTINEL_ENV;
  const char *names[] = {"a", NULL};
  (void)state;
  spec.obs_dim = 1;
  spec.num_actions = 2;
  spec.reward_dim = 2;
  callbacks.reset = ok_reset;
  callbacks.step = inf_reward_step;
  callbacks.destroy = count_destroy;
  destroyed = 0;

  MISUSE(MISUSE_NULL, mofb_env_create_custom(NULL, &spec, &callbacks, NULL), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_NULL, mofb_env_create_custom(&env, NULL, &callbacks, NULL), MOFB_EINVAL,
         "spec is NULL");
  assert_null(env);
  /* Without a readable table, destroy cannot be called: the caller keeps user_data. */
  MISUSE(MISUSE_NULL, mofb_env_create_custom(&env, &spec, NULL, NULL), MOFB_EINVAL,
         "callbacks is NULL");
  assert_int_equal(destroyed, 2); /* the two failures above owned user_data and released it */
  callbacks.reset = NULL;
  MISUSE(MISUSE_NULL, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
         "callbacks->reset is NULL");
  callbacks.reset = ok_reset;
  callbacks.step = NULL;
  MISUSE(MISUSE_NULL, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
         "callbacks->step is NULL");
  callbacks.step = inf_reward_step;
  spec.objective_names = names;
  MISUSE(MISUSE_NULL, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
         "objective_names[1] is NULL");
  spec.objective_names = NULL;

  spec.obs_dim = 0;
  MISUSE(MISUSE_NUMBER, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
         "obs_dim");
  spec.obs_dim = 1;
  spec.num_actions = 0;
  MISUSE(MISUSE_NUMBER, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
         "num_actions");
  spec.num_actions = 2;
  spec.reward_dim = 0;
  MISUSE(MISUSE_NUMBER, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
         "reward_dim");
  spec.reward_dim = 1025;
  MISUSE(MISUSE_NUMBER, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_ERANGE,
         "reward_dim is 1025, above the limit");
  spec.reward_dim = 2;
  spec.obs_dim = 0xFFFFFFFFu;
  MISUSE(MISUSE_NUMBER, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_ERANGE,
         "obs_dim");
  spec.obs_dim = 1;
  spec.num_actions = 0xFFFFFFFFu;
  MISUSE(MISUSE_NUMBER, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_ERANGE,
         "num_actions");
  spec.num_actions = 2;
  spec.struct_size = 0;
  MISUSE(MISUSE_VERSION, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EVERSION,
         "struct_size");
  spec.struct_size = sizeof spec;
  callbacks.struct_size = 0;
  MISUSE(MISUSE_VERSION, mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EVERSION,
         "struct_size");
  callbacks.struct_size = sizeof callbacks;
  assert_null(env);
  /* Every failure with a readable table released user_data exactly once. */
  assert_int_equal(destroyed, 2 + 10);

  /* Callbacks that fail or produce NaN / infinity: MOFB_ECALLBACK, nothing reaches the
   * caller's outputs as valid data, and the environment stays usable. */
  {
    double obs[1] = {5.0}, reward[2];
    expect_ok(mofb_env_create_custom(&env, &spec, &callbacks, NULL));
    expect_ok(mofb_env_reset(obs, 1, env, 0));
    MISUSE(MISUSE_CALLBACK, mofb_env_step(obs, 1, reward, 2, NULL, NULL, env, 0), MOFB_ECALLBACK,
           "reward");
    mofb_env_destroy(env);
    callbacks.reset = failing_reset;
    expect_ok(mofb_env_create_custom(&env, &spec, &callbacks, NULL));
    MISUSE(MISUSE_CALLBACK, mofb_env_reset(obs, 1, env, 0), MOFB_ECALLBACK, "code 42");
    mofb_env_destroy(env);
    callbacks.reset = nan_reset;
    expect_ok(mofb_env_create_custom(&env, &spec, &callbacks, NULL));
    MISUSE(MISUSE_CALLBACK, mofb_env_reset(obs, 1, env, 0), MOFB_ECALLBACK, "observation");
    mofb_env_destroy(env);
    callbacks.reset = ok_reset;
    callbacks.step = failing_step;
    expect_ok(mofb_env_create_custom(&env, &spec, &callbacks, NULL));
    expect_ok(mofb_env_reset(obs, 1, env, 0));
    MISUSE(MISUSE_CALLBACK, mofb_env_step(obs, 1, reward, 2, NULL, NULL, env, 1), MOFB_ECALLBACK,
           "code -7");
    mofb_env_destroy(env);
  }
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(options_and_struct_inits),
    cmocka_unit_test(builtin_ids),
    cmocka_unit_test(create),
    cmocka_unit_test(clone_and_destroy),
    cmocka_unit_test(description),
    cmocka_unit_test(reset_and_step),
    cmocka_unit_test(batches),
    cmocka_unit_test(continuous_actions),
    cmocka_unit_test(registry_and_features),
    cmocka_unit_test(reference_front),
    cmocka_unit_test(create_custom),
};

const struct misuse_group misuse_env_group = {"misuse: environments", tests,
                                              MISUSE_ARRAY_LEN(tests), NULL, NULL};
