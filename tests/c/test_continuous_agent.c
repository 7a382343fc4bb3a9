/*
 * Agents with continuous actions (since 1.2) through the C ABI: mofb_agent_create on a
 * continuous environment, the kind, training with progress, the actor's actions, Q-values, B of
 * outcomes and reward latents, the continuous hyperparameter table, checkpoints, info, and the
 * refusals between the kinds, each naming the function to call instead.
 */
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

#include "expect.h"

enum { Z_DIM = 8, HIDDEN = 32 };

static char g_path[64];

static mofb_env *make_car(void) {
  mofb_env *env = NULL;
  expect_ok(mofb_env_create(&env, "mo-mountaincarcontinuous", NULL));
  return env;
}

static mofb_agent *make_agent(mofb_env *env, uint64_t seed) {
  mofb_agent *agent = NULL;
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  opts.z_dim = Z_DIM;
  opts.f_hidden = opts.b_hidden = HIDDEN;
  opts.actor_hidden = HIDDEN;
  opts.seed = seed;
  expect_ok(mofb_agent_create(&agent, env, &opts));
  expect_ok(mofb_agent_set_param(agent, "batch_size", 32));
  expect_ok(mofb_agent_set_param(agent, "random_steps", 100));
  return agent;
}

static int count_reports(const mofb_train_progress *p, void *user_data) {
  ++*(int *)user_data;
  assert_true(p->struct_size >= sizeof(mofb_train_progress));
  assert_true(isfinite(p->loss_actor));
  return 0;
}

static void test_create_train_and_query(void **state) {
  mofb_env *env = make_car();
  mofb_agent *agent = make_agent(env, 1);
  mofb_agent_info info = MOFB_AGENT_INFO_INIT;
  int32_t kind = -1;
  int reports = 0;
  double obs[4] = {-0.5, 0.0, 0.3, 0.04}, z[2 * Z_DIM], actions[2], q[2], embedded[2 * Z_DIM];
  double weights[2] = {0.5, 0.5}, latent[Z_DIM], features_none = 0;
  size_t i;
  (void)state;
  expect_ok(mofb_agent_get_kind(&kind, agent));
  assert_int_equal(kind, MOFB_AGENT_CONTINUOUS);
  expect_ok(mofb_agent_train(agent, env, 300, 100, count_reports, &reports));
  assert_int_equal(reports, 3);
  expect_ok(mofb_agent_get_info(&info, agent));
  assert_int_equal(info.kind, MOFB_AGENT_CONTINUOUS);
  assert_int_equal(info.num_actions, 0);
  assert_int_equal(info.action_dim, 1);
  assert_int_equal(info.feature_dim, 0);
  assert_int_equal(info.actor_hidden, HIDDEN);
  assert_int_equal(info.z_dim, Z_DIM);
  assert_int_equal(info.env_steps, 300);
  assert_int_equal(info.transitions, 300);
  assert_true(info.updates > 0);
  for (i = 0; i < 2 * Z_DIM; ++i) z[i] = (i % Z_DIM == i / Z_DIM) ? sqrt((double)Z_DIM) : 0.0;
  expect_ok(mofb_agent_act_continuous(actions, 2, agent, obs, 4, z, 2 * Z_DIM, 2));
  assert_true(actions[0] >= -1.0 && actions[0] <= 1.0);
  assert_true(actions[1] >= -1.0 && actions[1] <= 1.0);
  expect_ok(mofb_agent_q_values_continuous(q, 2, agent, obs, 4, actions, 2, z, 2 * Z_DIM));
  assert_true(isfinite(q[0]) && isfinite(q[1]));
  expect_ok(mofb_agent_embed_outcomes(embedded, 2 * Z_DIM, agent, obs, 4, actions, 2, NULL, 0, 2));
  {
    double norm = 0;
    for (i = 0; i < Z_DIM; ++i) norm += embedded[i] * embedded[i];
    assert_true(fabs(norm - Z_DIM) < 1e-6);
  }
  expect_ok(mofb_agent_reward_latent(latent, Z_DIM, agent, weights, 2));
  /* Bad input: wrong lengths, NaN, an action outside the box, a NULL output. */
  expect_error(mofb_agent_act_continuous(actions, 1, agent, obs, 4, z, 2 * Z_DIM, 2), MOFB_ERANGE,
               "actions_len");
  expect_error(mofb_agent_act_continuous(actions, 2, agent, obs, 3, z, 2 * Z_DIM, 2), MOFB_ERANGE,
               "obs_len");
  obs[1] = NAN;
  expect_error(mofb_agent_act_continuous(actions, 2, agent, obs, 4, z, 2 * Z_DIM, 2), MOFB_EINVAL,
               "obs[1]");
  obs[1] = 0.0;
  actions[1] = 1.5;
  expect_error(mofb_agent_q_values_continuous(q, 2, agent, obs, 4, actions, 2, z, 2 * Z_DIM),
               MOFB_ERANGE, "actions[1]");
  expect_error(
      mofb_agent_embed_outcomes(embedded, 2 * Z_DIM, agent, obs, 4, actions, 2, NULL, 0, 2),
      MOFB_ERANGE, "actions[1]");
  expect_error(mofb_agent_embed_outcomes(embedded, 2 * Z_DIM, agent, obs, 4, actions, 2,
                                         &features_none, 1, 2),
               MOFB_ERANGE, "features_len");
  expect_error(mofb_agent_q_values_continuous(NULL, 2, agent, obs, 4, actions, 2, z, 2 * Z_DIM),
               MOFB_EINVAL, "q_out");
  mofb_agent_destroy(agent);
  mofb_env_destroy(env);
}

static void test_kinds_refuse_each_others_calls(void **state) {
  mofb_env *car = make_car();
  mofb_env *dst = NULL;
  mofb_agent *continuous = make_agent(car, 2);
  mofb_agent *discrete = NULL;
  double obs[2] = {-0.5, 0.0}, z[Z_DIM] = {1, 1, 1, 1, 1, 1, 1, 1}, a = 0, q[4];
  int32_t action = 0, terminal = 0;
  (void)state;
  expect_ok(mofb_env_create(&dst, "dst-convex", NULL));
  expect_error(mofb_agent_act(&action, 1, continuous, obs, 2, z, Z_DIM), MOFB_EINVAL,
               "mofb_agent_act_continuous");
  expect_error(mofb_agent_q_values(q, 1, continuous, obs, 2, z, Z_DIM, 1), MOFB_EINVAL,
               "mofb_agent_q_values_continuous");
  expect_error(mofb_agent_embed(z, Z_DIM, continuous, obs, 2, 1), MOFB_EINVAL,
               "mofb_agent_embed_outcomes");
  expect_error(mofb_agent_add_transitions(continuous, obs, 2, &action, obs, 2, &terminal, 1),
               MOFB_EINVAL, "continuous actions");
  expect_error(mofb_agent_train(continuous, dst, 10, 0, NULL, NULL), MOFB_ENOTSUP,
               "discrete actions");
  expect_ok(mofb_agent_create(&discrete, dst, NULL));
  expect_error(mofb_agent_act_continuous(&a, 1, discrete, obs, 2, z, Z_DIM, 1), MOFB_EINVAL,
               "mofb_agent_act");
  expect_error(mofb_agent_embed_outcomes(z, Z_DIM, discrete, obs, 2, &a, 1, NULL, 0, 1),
               MOFB_EINVAL, "mofb_agent_embed");
  expect_error(mofb_agent_train(discrete, car, 10, 0, NULL, NULL), MOFB_ENOTSUP,
               "continuous actions");
  mofb_agent_destroy(discrete);
  mofb_agent_destroy(continuous);
  mofb_env_destroy(dst);
  mofb_env_destroy(car);
}

static void test_hyperparameters_of_the_continuous_kind(void **state) {
  mofb_env *car = make_car();
  mofb_agent *agent = make_agent(car, 3);
  mofb_param_info info = MOFB_PARAM_INFO_INIT;
  size_t count = 0, discrete_count = 0, i;
  int found = 0;
  double value = 0;
  (void)state;
  expect_ok(mofb_agent_kind_param_count(&count, MOFB_AGENT_CONTINUOUS));
  expect_ok(mofb_agent_kind_param_count(&discrete_count, MOFB_AGENT_DISCRETE));
  assert_int_equal(discrete_count, mofb_agent_param_count());
  assert_true(count >= 10);
  for (i = 0; i < count; ++i) {
    expect_ok(mofb_agent_kind_param_info(&info, MOFB_AGENT_CONTINUOUS, i));
    if (strcmp(info.name, "policy_noise") == 0) found = 1;
    expect_ok(mofb_agent_get_param(&value, agent, info.name));
    assert_true(value == info.default_value || strcmp(info.name, "batch_size") == 0 ||
                strcmp(info.name, "random_steps") == 0);
  }
  assert_true(found);
  expect_error(mofb_agent_kind_param_info(&info, MOFB_AGENT_CONTINUOUS, count), MOFB_ERANGE,
               "index");
  expect_error(mofb_agent_kind_param_count(&count, 7), MOFB_EINVAL, "kind");
  expect_error(mofb_agent_get_param(&value, agent, "epsilon"), MOFB_ENOTFOUND, "epsilon");
  expect_error(mofb_agent_set_param(agent, "noise_clip", -1), MOFB_ERANGE, "noise_clip");
  expect_ok(mofb_agent_set_param(agent, "noise_clip", 0.5));
  expect_ok(mofb_agent_get_param(&value, agent, "noise_clip"));
  assert_true(value == 0.5);
  mofb_agent_destroy(agent);
  mofb_env_destroy(car);
}

static void test_checkpoints_round_trip(void **state) {
  mofb_env *car = make_car();
  mofb_agent *agent = make_agent(car, 4), *loaded = NULL;
  mofb_agent_info before = MOFB_AGENT_INFO_INIT, after = MOFB_AGENT_INFO_INIT;
  double obs[2] = {-0.4, 0.01}, z[Z_DIM] = {2, 0, 0, 0, 1, 0, 0, 1}, a = 0, b = 0;
  double weights[2] = {1, 0}, za[Z_DIM], zb[Z_DIM];
  int32_t kind = -1;
  (void)state;
  expect_ok(mofb_agent_train(agent, car, 200, 0, NULL, NULL));
  expect_ok(mofb_agent_save(agent, g_path));
  expect_ok(mofb_agent_load(&loaded, g_path));
  expect_ok(mofb_agent_get_kind(&kind, loaded));
  assert_int_equal(kind, MOFB_AGENT_CONTINUOUS);
  expect_ok(mofb_agent_get_info(&before, agent));
  expect_ok(mofb_agent_get_info(&after, loaded));
  assert_int_equal(before.updates, after.updates);
  assert_int_equal(before.transitions, after.transitions);
  expect_ok(mofb_agent_act_continuous(&a, 1, agent, obs, 2, z, Z_DIM, 1));
  expect_ok(mofb_agent_act_continuous(&b, 1, loaded, obs, 2, z, Z_DIM, 1));
  assert_true(a == b);
  expect_ok(mofb_agent_reward_latent(za, Z_DIM, agent, weights, 2));
  expect_ok(mofb_agent_reward_latent(zb, Z_DIM, loaded, weights, 2));
  assert_memory_equal(za, zb, sizeof za);
  mofb_agent_destroy(loaded);
  mofb_agent_destroy(agent);
  mofb_env_destroy(car);
}

/* Extraction with a continuous agent: the same job, its candidates B of pool transitions'
 * outcomes plus Gaussian latents, the actor's mean as the greedy action, the selection per
 * weight, and a re-selection for new weights from the cache with no environment step. */
static void test_extraction(void **state) {
  mofb_env *car = make_car();
  mofb_agent *agent = make_agent(car, 5);
  mofb_job *job = NULL;
  mofb_job_options opts = MOFB_JOB_OPTIONS_INIT;
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  double estimated[5 * 2], evaluated[5 * 2], weights[3 * 2] = {1, 0, 0.5, 0.5, 0, 1};
  size_t points = 0;
  uint64_t steps_before;
  (void)state;
  expect_ok(mofb_agent_train(agent, car, 300, 0, NULL, NULL));
  opts.pool_size = 16;
  opts.pool_episodes = 2;
  opts.gaussian_count = 8;
  opts.horizon = 60;
  opts.seed = 3;
  expect_ok(mofb_job_create(&job, agent, car, &opts));
  expect_ok(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 5, 0));
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.num_candidates, 16 + 8);
  assert_true(info.last_run_env_steps > 0);
  expect_ok(mofb_job_get_selection(NULL, 0, estimated, 10, evaluated, 10, job));
  assert_true(estimated[0] <= 0.0 && estimated[1] <= 0.0); /* time and fuel are costs */
  expect_ok(mofb_job_get_front(NULL, 0, &points, job, MOFB_FRONT_SELECTED));
  assert_true(points >= 1);
  /* Late binding: new weights are re-selected from the cache (their fresh evaluation
   * episodes are the only steps: eval_episodes 0 would take none). */
  steps_before = info.total_env_steps;
  expect_ok(mofb_job_set_weights(job, weights, 6, 3));
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_get_info(&info, job));
  assert_int_equal(info.num_weights, 3);
  assert_int_equal(info.num_candidates, 16 + 8);
  assert_true(info.last_run_env_steps <= 3 * 60);
  assert_true(info.total_env_steps == steps_before + info.last_run_env_steps);
  mofb_job_destroy(job);
  /* What needs discrete actions is refused by name. */
  opts.waypoint_max_hop = 4;
  expect_error(mofb_job_create(&job, agent, car, &opts), MOFB_ENOTSUP, "waypoint_max_hop");
  opts.waypoint_max_hop = 0;
  opts.pool_restart_ratio = 0.5;
  expect_error(mofb_job_create(&job, agent, car, &opts), MOFB_ENOTSUP, "pool_restart_ratio");
  mofb_agent_destroy(agent);
  mofb_env_destroy(car);
}

static int group_setup(void **state) {
  char dir[] = "/tmp/mofb-continuous-XXXXXX";
  (void)state;
  if (mkdtemp(dir) == NULL) return -1;
  snprintf(g_path, sizeof g_path, "%s/agent.mofb", dir);
  return 0;
}

static int group_teardown(void **state) {
  char dir[64];
  char *slash;
  remove(g_path);
  strcpy(dir, g_path);
  slash = strrchr(dir, '/');
  if (slash != NULL) *slash = '\0';
  rmdir(dir);
  return expect_report_teardown(state);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_create_train_and_query),
      cmocka_unit_test(test_kinds_refuse_each_others_calls),
      cmocka_unit_test(test_hyperparameters_of_the_continuous_kind),
      cmocka_unit_test(test_checkpoints_round_trip),
      cmocka_unit_test(test_extraction),
  };
  return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
