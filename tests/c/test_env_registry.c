/*
 * Registered environments and plugins (since 1.2): mofb_env_register's rules, ids reached by
 * mofb_env_create, plugins loaded from MOFB_PLUGIN_PATH (one that works, one whose entry point
 * fails, one whose dependency is missing: both named in the error for an unknown id), outcome
 * features of a user-defined environment, and a continuous agent trained on a plugin's
 * environment, whose B reads the features.
 */
#define _POSIX_C_SOURCE 200112L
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

static int factory_calls = 0;

static mofb_status failing_factory(mofb_env **out, const mofb_env_options *opts, void *data) {
  (void)out, (void)opts, (void)data;
  ++factory_calls;
  return mofb_error_set(MOFB_ENOTSUP, "the sensor is offline");
}

static mofb_status dst_factory(mofb_env **out, const mofb_env_options *opts, void *data) {
  ++factory_calls;
  return mofb_env_create(out, (const char *)data, opts);
}

static void test_register_rules(void **state) {
  mofb_env *env = NULL;
  const char *id = NULL;
  size_t i, count;
  int found = 0;
  (void)state;
  expect_error(mofb_env_register(NULL, dst_factory, NULL), MOFB_EINVAL, "id is NULL");
  expect_error(mofb_env_register("x", NULL, NULL), MOFB_EINVAL, "factory is NULL");
  expect_error(mofb_env_register("", dst_factory, NULL), MOFB_ERANGE, "1 to 255");
  expect_error(mofb_env_register("a b", dst_factory, NULL), MOFB_EINVAL, "non-printable");
  expect_error(mofb_env_register("dst-convex", dst_factory, NULL), MOFB_EINVAL, "built-in");
  expect_error(mofb_env_register("deep-sea-treasure-v0", dst_factory, NULL), MOFB_EINVAL,
               "built-in");
  expect_error(mofb_env_register("maze-8x8-k2-s1", dst_factory, NULL), MOFB_EINVAL, "built-in");
  expect_ok(mofb_env_register("test-dst-alias", dst_factory, (void *)"dst-concave"));
  expect_error(mofb_env_register("test-dst-alias", dst_factory, NULL), MOFB_EINVAL,
               "already registered");
  expect_ok(mofb_env_register("test-broken-factory", failing_factory, NULL));

  factory_calls = 0;
  expect_ok(mofb_env_create(&env, "test-dst-alias", NULL));
  assert_int_equal(factory_calls, 1);
  {
    mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
    expect_ok(mofb_env_get_spec(&spec, env));
    assert_string_equal(spec.name, "dst-concave");
  }
  mofb_env_destroy(env);
  env = (mofb_env *)(uintptr_t)1;
  expect_error(mofb_env_create(&env, "test-broken-factory", NULL), MOFB_ENOTSUP,
               "the sensor is offline");
  assert_null(env);

  count = mofb_env_registered_count();
  for (i = 0; i < count; ++i) {
    expect_ok(mofb_env_registered_id(&id, i));
    if (strcmp(id, "test-dst-alias") == 0) found = 1;
  }
  assert_true(found);
  expect_error(mofb_env_registered_id(&id, count), MOFB_ERANGE, "index");
  expect_error(mofb_env_registered_id(NULL, 0), MOFB_EINVAL, "out");
}

static void test_plugins_register_and_failures_are_named(void **state) {
  mofb_env *env = NULL;
  const char *id = NULL;
  size_t i, count = mofb_env_registered_count();
  int found = 0;
  const char *message;
  (void)state;
  for (i = 0; i < count; ++i) {
    expect_ok(mofb_env_registered_id(&id, i));
    if (strcmp(id, "test-walk-v0") == 0) found = 1;
  }
  assert_true(found);
  expect_ok(mofb_env_create(&env, "test-walk-v0", NULL));
  mofb_env_destroy(env);
  expect_error(mofb_env_create(&env, "no-such-env-v9", NULL), MOFB_ENOTFOUND, "no-such-env-v9");
  message = mofb_last_error();
  assert_non_null(strstr(message, "libmofb-failing.so could not be loaded"));
  assert_non_null(strstr(message, "needs a library from the future"));
  assert_non_null(strstr(message, "libmofb-missing.so could not be loaded"));
  assert_non_null(strstr(message, "libmofb_test_missing_dependency.so"));
}

static void test_outcome_features(void **state) {
  mofb_env *walk = NULL, *dst = NULL;
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  double obs[1], reward[2], action = 0.5, feature = 0;
  int32_t terminated = 0, truncated = 0;
  (void)state;
  expect_ok(mofb_env_create(&walk, "test-walk-v0", NULL));
  expect_ok(mofb_env_get_spec(&spec, walk));
  assert_int_equal(spec.feature_dim, 1);
  assert_string_equal(spec.feature_names[0], "velocity");
  expect_ok(mofb_env_reset(obs, 1, walk, 3));
  expect_error(mofb_env_outcome_features(&feature, 1, walk), MOFB_ESTATE, "no step");
  expect_ok(mofb_env_step_continuous(obs, 1, reward, 2, &terminated, &truncated, walk, &action, 1));
  expect_ok(mofb_env_outcome_features(&feature, 1, walk));
  assert_true(fabs(feature - 0.05) < 1e-15);
  expect_error(mofb_env_outcome_features(&feature, 2, walk), MOFB_ERANGE, "features_len");
  expect_error(mofb_env_outcome_features(NULL, 1, walk), MOFB_EINVAL, "features_out");
  expect_ok(mofb_env_create(&dst, "dst-convex", NULL));
  expect_error(mofb_env_outcome_features(&feature, 1, dst), MOFB_EINVAL, "no outcome features");
  mofb_env_destroy(dst);
  mofb_env_destroy(walk);
}

static int walk_reset(void *u, uint64_t seed, double *obs, size_t n) {
  (void)u, (void)seed, (void)n;
  obs[0] = 0;
  return 0;
}
static int walk_step(void *u, const double *a, size_t na, double *obs, size_t no, double *r,
                     size_t nr, int32_t *term, int32_t *trunc) {
  (void)u, (void)a, (void)na, (void)no, (void)nr, (void)term, (void)trunc;
  obs[0] = 0;
  r[0] = 0;
  return 0;
}
static int nan_features(void *u, double *f, size_t n) {
  (void)u, (void)n;
  f[0] = NAN;
  return 0;
}

static void test_features_rules_of_a_custom_spec(void **state) {
  static const double low[1] = {-1}, high[1] = {1};
  mofb_env *env = NULL;
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  const char *names[1] = {NULL};
  double obs[1], reward[1], action = 0, feature;
  (void)state;
  spec.obs_dim = 1;
  spec.reward_dim = 1;
  spec.action_dim = 1;
  spec.action_low = low;
  spec.action_high = high;
  spec.feature_dim = 1;
  callbacks.reset = walk_reset;
  callbacks.step_continuous = walk_step;
  expect_error(mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "callbacks->outcome_features is NULL but spec->feature_dim is 1");
  callbacks.outcome_features = nan_features;
  spec.feature_names = names;
  expect_error(mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "spec->feature_names[0] is NULL");
  spec.feature_names = NULL;
  spec.feature_dim = 5000;
  expect_error(mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_ERANGE,
               "spec->feature_dim");
  spec.feature_dim = 0;
  expect_error(mofb_env_create_custom(&env, &spec, &callbacks, NULL), MOFB_EINVAL,
               "callbacks->outcome_features is set but spec->feature_dim is 0");
  spec.feature_dim = 1;
  expect_ok(mofb_env_create_custom(&env, &spec, &callbacks, NULL));
  expect_ok(mofb_env_reset(obs, 1, env, 0));
  expect_ok(mofb_env_step_continuous(obs, 1, reward, 1, NULL, NULL, env, &action, 1));
  expect_error(mofb_env_outcome_features(&feature, 1, env), MOFB_ECALLBACK, "features[0] = nan");
  mofb_env_destroy(env);
}

static void test_a_continuous_agent_trains_on_a_plugin_environment(void **state) {
  mofb_env *walk = NULL;
  mofb_agent *agent = NULL;
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  mofb_agent_info info = MOFB_AGENT_INFO_INIT;
  double next_obs[1] = {0.3}, action[1] = {0.5}, slow[1] = {0.0}, fast[1] = {0.05};
  double z_slow[4], z_fast[4];
  (void)state;
  opts.z_dim = 4;
  opts.f_hidden = opts.b_hidden = 16;
  opts.actor_hidden = 16;
  expect_ok(mofb_env_create(&walk, "test-walk-v0", NULL));
  expect_ok(mofb_agent_create(&agent, walk, &opts));
  expect_ok(mofb_agent_set_param(agent, "batch_size", 16));
  expect_ok(mofb_agent_set_param(agent, "random_steps", 50));
  expect_ok(mofb_agent_train(agent, walk, 200, 0, NULL, NULL));
  expect_ok(mofb_agent_get_info(&info, agent));
  assert_int_equal(info.feature_dim, 1);
  assert_true(info.updates > 0);
  /* B reads the feature: the same next observation and action with another velocity embed
   * differently. */
  expect_ok(mofb_agent_embed_outcomes(z_slow, 4, agent, next_obs, 1, action, 1, slow, 1, 1));
  expect_ok(mofb_agent_embed_outcomes(z_fast, 4, agent, next_obs, 1, action, 1, fast, 1, 1));
  assert_true(memcmp(z_slow, z_fast, sizeof z_slow) != 0);
  mofb_agent_destroy(agent);
  mofb_env_destroy(walk);
}

/* argv[1]: the directory of the test plugins, given as an argument (not only through the
 * environment) so that every runner of the test's command line, valgrind's included, loads
 * them. */
int main(int argc, char **argv) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_register_rules),
      cmocka_unit_test(test_plugins_register_and_failures_are_named),
      cmocka_unit_test(test_outcome_features),
      cmocka_unit_test(test_features_rules_of_a_custom_spec),
      cmocka_unit_test(test_a_continuous_agent_trains_on_a_plugin_environment),
  };
  if (argc > 1) setenv("MOFB_PLUGIN_PATH", argv[1], 1);
  return cmocka_run_group_tests(tests, NULL, expect_report_teardown);
}
