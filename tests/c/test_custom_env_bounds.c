/*
 * Declared bounds of user-defined environments (mofb_env_spec.obs_low ... reward_high, since
 * 1.1): reported back, checked against what the environment emits, and what lets one-hot and
 * scaled agents train on, and extract from, a user's grid.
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

/* A 5 x 5 grid: obs (row, col) from (0, 0); actions up, down, left, right (walls stop);
 * reward (treasure, -1 per step): the treasures 3 at (4, 0), 6 at (0, 4) and 10 at (4, 4) end
 * the episode. `escape` makes it emit an observation or a reward outside its bounds. */
enum { SIZE = 5, ESCAPE_NONE = 0, ESCAPE_OBS, ESCAPE_REWARD };

typedef struct {
  int row, col;
  int escape;
} Grid;

static int grid_reset(void *user_data, uint64_t seed, double *obs, size_t obs_len) {
  Grid *g = (Grid *)user_data;
  (void)seed;
  (void)obs_len;
  g->row = g->col = 0;
  obs[0] = obs[1] = 0.0;
  return 0;
}

static int grid_step(void *user_data, int32_t action, double *obs, size_t obs_len, double *reward,
                     size_t reward_len, int32_t *terminated, int32_t *truncated) {
  Grid *g = (Grid *)user_data;
  (void)obs_len;
  (void)reward_len;
  (void)truncated;
  if (action == 0 && g->row > 0) g->row--;
  if (action == 1 && g->row < SIZE - 1) g->row++;
  if (action == 2 && g->col > 0) g->col--;
  if (action == 3 && g->col < SIZE - 1) g->col++;
  reward[1] = -1.0;
  if (g->row == SIZE - 1 && g->col == 0) reward[0] = 3.0;
  if (g->row == 0 && g->col == SIZE - 1) reward[0] = 6.0;
  if (g->row == SIZE - 1 && g->col == SIZE - 1) reward[0] = 10.0;
  *terminated = reward[0] != 0.0;
  obs[0] = g->row;
  obs[1] = g->col;
  if (g->escape == ESCAPE_OBS) obs[1] = SIZE; /* one column past the grid */
  if (g->escape == ESCAPE_REWARD) reward[1] = -2.0;
  return 0;
}

static int grid_clone(void *user_data, void **clone_out) {
  Grid *copy = (Grid *)malloc(sizeof *copy);
  if (copy == NULL) return 1;
  *copy = *(const Grid *)user_data;
  *clone_out = copy;
  return 0;
}

static const double kObsLow[2] = {0, 0}, kObsHigh[2] = {SIZE - 1, SIZE - 1};
static const double kRewardLow[2] = {0, -1}, kRewardHigh[2] = {10, 0};

static mofb_env_spec grid_spec(void) {
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  spec.obs_dim = 2;
  spec.num_actions = 4;
  spec.reward_dim = 2;
  spec.max_steps = 30;
  spec.name = "user-grid";
  spec.obs_low = kObsLow;
  spec.obs_high = kObsHigh;
  spec.reward_low = kRewardLow;
  spec.reward_high = kRewardHigh;
  return spec;
}

static mofb_status create_grid(mofb_env **out, const mofb_env_spec *spec, int escape) {
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  Grid *g = (Grid *)calloc(1, sizeof *g);
  assert_non_null(g);
  g->escape = escape;
  callbacks.reset = grid_reset;
  callbacks.step = grid_step;
  callbacks.clone = grid_clone;
  callbacks.destroy = free;
  return mofb_env_create_custom(out, spec, &callbacks, g);
}

static void test_declared_bounds_are_reported_and_cloned(void **state) {
  const mofb_env_spec declared = grid_spec();
  mofb_env *env = NULL, *copy = NULL;
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  double low[2], high[2];
  (void)state;
  expect_ok(create_grid(&env, &declared, ESCAPE_NONE));
  expect_ok(mofb_env_clone(&copy, env));
  expect_ok(mofb_env_get_spec(&spec, copy));
  assert_non_null(spec.obs_low);
  assert_true(spec.obs_low != kObsLow); /* copied at creation, not borrowed from the caller */
  assert_memory_equal(spec.obs_low, kObsLow, sizeof kObsLow);
  assert_memory_equal(spec.obs_high, kObsHigh, sizeof kObsHigh);
  assert_memory_equal(spec.reward_low, kRewardLow, sizeof kRewardLow);
  assert_memory_equal(spec.reward_high, kRewardHigh, sizeof kRewardHigh);
  expect_ok(mofb_env_obs_bounds(low, high, 2, env));
  assert_memory_equal(low, kObsLow, sizeof low);
  assert_memory_equal(high, kObsHigh, sizeof high);
  expect_ok(mofb_env_reward_bounds(low, high, 2, env));
  assert_memory_equal(low, kRewardLow, sizeof low);
  assert_memory_equal(high, kRewardHigh, sizeof high);
  mofb_env_destroy(copy);
  mofb_env_destroy(env);
}

static void must_not_be_destroyed(void *user_data) {
  (void)user_data;
  fail_msg("destroy was read from a callback table of a size no header has");
}

/* A struct_size that ends inside a field (no header has one) is refused, never read: the
 * library once took the first byte of obs_high for a pointer (found by fuzz_c_api). Every
 * size from the 1.0 size up to the whole struct that is not a multiple of its alignment. */
static void test_a_struct_size_inside_a_field_is_refused(void **state) {
  mofb_env_spec spec = grid_spec();
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  mofb_env *env = NULL;
  uint32_t size;
  (void)state;
  for (size = (uint32_t)offsetof(mofb_env_spec, obs_low); size <= sizeof spec; ++size) {
    spec.struct_size = size;
    if (size == offsetof(mofb_env_spec, obs_high) || size == offsetof(mofb_env_spec, reward_high)) {
      /* A whole field, but half of a pair of bounds: refused for what it says. */
      expect_error(create_grid(&env, &spec, ESCAPE_NONE), MOFB_EINVAL, "both bounds or neither");
    } else if (size % sizeof(void *) == 0) {
      expect_ok(create_grid(&env, &spec, ESCAPE_NONE));
      mofb_env_destroy(env);
    } else {
      expect_error(create_grid(&env, &spec, ESCAPE_NONE), MOFB_EVERSION, "not a multiple of 8");
      assert_null(env);
    }
  }
  /* The callback table too (a cut function pointer would be called), and its destroy is not
   * read from a table of a size no header has: the caller keeps its user data. */
  callbacks.reset = grid_reset;
  callbacks.step = grid_step;
  callbacks.destroy = must_not_be_destroyed;
  callbacks.struct_size = (uint32_t)offsetof(mofb_env_callbacks, step_batch) + 4u;
  spec = grid_spec();
  expect_error(mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EVERSION, "callbacks");
  /* Output structs: a spec of such a size is not written. */
  expect_ok(create_grid(&env, &spec, ESCAPE_NONE));
  memset(&spec, 0xAB, sizeof spec);
  spec.struct_size = (uint32_t)offsetof(mofb_env_spec, obs_low) + 1u;
  expect_error(mofb_env_get_spec(&spec, env), MOFB_EVERSION, "struct_size");
  assert_int_equal(spec.obs_dim, 0xABABABABu);
  mofb_env_destroy(env);
}

static void test_unbounded_without_declaration_and_for_a_1_0_caller(void **state) {
  mofb_env_spec spec = grid_spec();
  mofb_env *env = NULL;
  double low[2], high[2];
  (void)state;
  /* Bounds only one way round: either pair may be left out. */
  spec.obs_low = spec.obs_high = NULL;
  expect_ok(create_grid(&env, &spec, ESCAPE_NONE));
  expect_ok(mofb_env_obs_bounds(low, high, 2, env));
  assert_true(isinf(low[0]) && low[0] < 0 && isinf(high[1]) && high[1] > 0);
  expect_ok(mofb_env_reward_bounds(low, high, 2, env));
  assert_true(low[1] == -1.0 && high[0] == 10.0);
  mofb_env_destroy(env);
  /* A caller compiled against 1.0 has a 40-byte spec: what lies beyond is not its to give. */
  spec = grid_spec();
  spec.struct_size = (uint32_t)offsetof(mofb_env_spec, obs_low);
  expect_ok(create_grid(&env, &spec, ESCAPE_NONE));
  expect_ok(mofb_env_obs_bounds(low, high, 2, env));
  assert_true(isinf(low[0]) && isinf(high[0]));
  mofb_env_destroy(env);
}

static void test_invalid_bounds_are_refused_naming_them(void **state) {
  const double reversed_high[2] = {4, -1}, with_nan[2] = {0, NAN};
  mofb_env_spec spec = grid_spec();
  mofb_env *env = NULL;
  (void)state;
  spec.obs_high = reversed_high;
  expect_error(create_grid(&env, &spec, ESCAPE_NONE), MOFB_EINVAL, "obs_low[1]");
  assert_null(env);
  spec = grid_spec();
  spec.reward_low = with_nan;
  expect_error(create_grid(&env, &spec, ESCAPE_NONE), MOFB_EINVAL, "reward_low[1] is NaN");
  spec = grid_spec();
  spec.obs_high = NULL;
  expect_error(create_grid(&env, &spec, ESCAPE_NONE), MOFB_EINVAL, "obs_high is NULL");
  spec = grid_spec();
  spec.reward_low = NULL;
  expect_error(create_grid(&env, &spec, ESCAPE_NONE), MOFB_EINVAL, "reward_low is NULL");
}

static void test_values_outside_the_declared_bounds_fail_the_call(void **state) {
  const mofb_env_spec spec = grid_spec();
  mofb_env *env = NULL;
  double obs[2], reward[2];
  int32_t terminated = 0, truncated = 0;
  (void)state;
  expect_ok(create_grid(&env, &spec, ESCAPE_OBS));
  expect_ok(mofb_env_reset(obs, 2, env, 0));
  expect_error(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 1), MOFB_ECALLBACK,
               "observation[1] = 5, outside its declared bounds [0, 4]");
  mofb_env_destroy(env);
  expect_ok(create_grid(&env, &spec, ESCAPE_REWARD));
  expect_ok(mofb_env_reset(obs, 2, env, 0));
  expect_error(mofb_env_step(obs, 2, reward, 2, &terminated, &truncated, env, 1), MOFB_ECALLBACK,
               "reward[1] = -2, outside its declared bounds [-1, 0]");
  mofb_env_destroy(env);
}

/* Trains `agent` briefly on env and extracts a front; returns its number of points. */
static size_t train_and_extract(mofb_agent *agent, mofb_env *env) {
  mofb_job_options job_options = MOFB_JOB_OPTIONS_INIT;
  mofb_job *job = NULL;
  size_t points = 0;
  /* Small batches: this test also runs under valgrind, where every update is slow. */
  expect_ok(mofb_agent_set_param(agent, "random_steps", 200));
  expect_ok(mofb_agent_set_param(agent, "batch_size", 16));
  expect_ok(mofb_agent_train(agent, env, 600, 0, NULL, NULL));
  job_options.pool_episodes = 16;
  job_options.gaussian_count = 64;
  expect_ok(mofb_job_create(&job, agent, env, &job_options));
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_get_front(NULL, 0, &points, job, MOFB_FRONT_ARCHIVE));
  mofb_job_destroy(job);
  return points;
}

static void test_one_hot_and_scaled_agents_train_on_a_user_grid(void **state) {
  const mofb_env_spec spec = grid_spec();
  mofb_env *env = NULL;
  mofb_agent *agent = NULL;
  mofb_agent_options options = MOFB_AGENT_OPTIONS_INIT;
  mofb_agent_info info = MOFB_AGENT_INFO_INIT;
  (void)state;
  expect_ok(create_grid(&env, &spec, ESCAPE_NONE));
  options.z_dim = 8;
  options.f_hidden = options.b_hidden = 32;
  /* One-hot from the environment's declared bounds: 25 cells. */
  options.encoding = MOFB_ENCODING_ONE_HOT;
  expect_ok(mofb_agent_create(&agent, env, &options));
  assert_true(train_and_extract(agent, env) >= 1);
  expect_ok(mofb_agent_get_info(&info, agent));
  assert_true(info.updates > 0);
  mofb_agent_destroy(agent);
  /* The same layout declared on the agent's side (offline-style creation), trained online. */
  expect_ok(mofb_agent_create_for_spaces(&agent, 2, 4, kObsLow, kObsHigh, 2, &options));
  expect_ok(mofb_agent_set_param(agent, "batch_size", 16));
  expect_ok(mofb_agent_train(agent, env, 300, 0, NULL, NULL));
  mofb_agent_destroy(agent);
  /* Scaled by the declared box. */
  options.encoding = MOFB_ENCODING_SCALED;
  expect_ok(mofb_agent_create(&agent, env, &options));
  assert_true(train_and_extract(agent, env) >= 1);
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

static void test_an_undeclared_user_grid_still_refuses_one_hot(void **state) {
  mofb_env_spec spec = grid_spec();
  mofb_env *env = NULL;
  mofb_agent *agent = NULL;
  mofb_agent_options options = MOFB_AGENT_OPTIONS_INIT;
  (void)state;
  spec.obs_low = spec.obs_high = NULL;
  expect_ok(create_grid(&env, &spec, ESCAPE_NONE));
  options.encoding = MOFB_ENCODING_ONE_HOT;
  expect_error(mofb_agent_create(&agent, env, &options), MOFB_EINVAL, "bounds");
  assert_null(agent);
  mofb_env_destroy(env);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_declared_bounds_are_reported_and_cloned),
      cmocka_unit_test(test_unbounded_without_declaration_and_for_a_1_0_caller),
      cmocka_unit_test(test_a_struct_size_inside_a_field_is_refused),
      cmocka_unit_test(test_invalid_bounds_are_refused_naming_them),
      cmocka_unit_test(test_values_outside_the_declared_bounds_fail_the_call),
      cmocka_unit_test(test_one_hot_and_scaled_agents_train_on_a_user_grid),
      cmocka_unit_test(test_an_undeclared_user_grid_still_refuses_one_hot),
  };
  return cmocka_run_group_tests(tests, NULL, expect_report_teardown);
}
