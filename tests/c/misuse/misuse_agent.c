/* Misuse of agent.h. */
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

#include "misuse/misuse.h"

#define HUGE_LEN ((size_t)-1)
#define SENTINEL_AGENT ((mofb_agent *)(uintptr_t)0x1)

/* Z_DIM of misuse_trained_agent(); DST observations have 2 values, 4 actions. */
#define Z_DIM 8

static mofb_agent *g_agent; /* trained on dst-convex */

static int group_setup(void **state) {
  (void)state;
  g_agent = misuse_trained_agent();
  return 0;
}

static int group_teardown(void **state) {
  (void)state;
  mofb_agent_destroy(g_agent);
  return 0;
}

static void options_and_create(void **state) {
  mofb_env *env = misuse_env("dst-convex");
  mofb_env *custom = misuse_custom_env(3);
  mofb_agent_options opts;
  mofb_agent *agent = SENTINEL_AGENT;
  const size_t bad_sizes[] = {0, 4, sizeof opts - 1, sizeof opts + 8, HUGE_LEN};
  size_t i;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_agent_options_init(NULL, sizeof opts), MOFB_EINVAL, "opts is NULL");
  for (i = 0; i < MISUSE_ARRAY_LEN(bad_sizes); ++i)
    MISUSE(MISUSE_VERSION, mofb_agent_options_init(&opts, bad_sizes[i]), MOFB_EVERSION,
           "struct_size");
  expect_ok(mofb_agent_options_init(&opts, sizeof opts));

  MISUSE(MISUSE_NULL, mofb_agent_create(NULL, env, NULL), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_create(&agent, NULL, NULL), MOFB_EINVAL, "env is NULL");
  assert_null(agent); /* failures set *out to NULL */
  opts.struct_size = 2;
  MISUSE(MISUSE_VERSION, mofb_agent_create(&agent, env, &opts), MOFB_EVERSION, "struct_size");
  opts.struct_size = sizeof opts;
  opts.encoding = 3;
  MISUSE(MISUSE_VALUE, mofb_agent_create(&agent, env, &opts), MOFB_EINVAL, "encoding");
  opts.encoding = -1;
  MISUSE(MISUSE_VALUE, mofb_agent_create(&agent, env, &opts), MOFB_EINVAL, "encoding");
  opts.encoding = MOFB_ENCODING_ONE_HOT;
  /* One-hot and scaled encodings need finite bounds: a user-defined env has none. */
  MISUSE(MISUSE_ORDER, mofb_agent_create(&agent, custom, &opts), MOFB_EINVAL, "bounds");
  opts.z_dim = 0;
  MISUSE(MISUSE_NUMBER, mofb_agent_create(&agent, env, &opts), MOFB_ERANGE,
         "z_dim must be in [1, 4096]");
  opts.z_dim = 0xFFFFFFFFu;
  MISUSE(MISUSE_NUMBER, mofb_agent_create(&agent, env, &opts), MOFB_ERANGE,
         "z_dim must be in [1, 4096]");
  opts.z_dim = 8;
  opts.f_hidden = 0;
  MISUSE(MISUSE_NUMBER, mofb_agent_create(&agent, env, &opts), MOFB_ERANGE, "f_hidden");
  opts.f_hidden = 0xFFFFFFFFu;
  MISUSE(MISUSE_NUMBER, mofb_agent_create(&agent, env, &opts), MOFB_ERANGE, "f_hidden");
  opts.f_hidden = 16;
  opts.b_hidden = 0;
  MISUSE(MISUSE_NUMBER, mofb_agent_create(&agent, env, &opts), MOFB_ERANGE, "b_hidden");
  opts.b_hidden = 16;
  opts.num_threads = 1000000u;
  MISUSE(MISUSE_NUMBER, mofb_agent_create(&agent, env, &opts), MOFB_ERANGE, "num_threads");
  assert_null(agent);
  mofb_env_destroy(env);
  mofb_env_destroy(custom);
}

static void create_for_spaces(void **state) {
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  mofb_agent *agent = SENTINEL_AGENT;
  const double low[] = {0.0, 0.0}, high[] = {1.0, 1.0};
  const double low_nan[] = {0.0, NAN}, high_inf[] = {1.0, INFINITY};
  (void)state;
  opts.z_dim = 8;
  MISUSE(MISUSE_NULL, mofb_agent_create_for_spaces(NULL, 2, 3, low, high, 2, &opts), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_create_for_spaces(&agent, 2, 3, NULL, high, 2, &opts), MOFB_EINVAL,
         "obs_low is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_create_for_spaces(&agent, 2, 3, low, NULL, 2, &opts), MOFB_EINVAL,
         "obs_high is NULL");
  assert_null(agent);
  MISUSE(MISUSE_LENGTH, mofb_agent_create_for_spaces(&agent, 0, 3, low, high, 2, &opts),
         MOFB_EINVAL, "obs_dim must be >= 1");
  MISUSE(MISUSE_LENGTH, mofb_agent_create_for_spaces(&agent, 2, 0, low, high, 2, &opts),
         MOFB_EINVAL, "num_actions must be >= 1");
  MISUSE(MISUSE_LENGTH, mofb_agent_create_for_spaces(&agent, 2, 3, low, high, 1, &opts),
         MOFB_ERANGE, "bounds_len is 1");
  MISUSE(MISUSE_LENGTH, mofb_agent_create_for_spaces(&agent, 2, 3, low, high, HUGE_LEN, &opts),
         MOFB_ERANGE, "bounds_len");
  opts.encoding = MOFB_ENCODING_RAW;
  MISUSE(MISUSE_LENGTH, mofb_agent_create_for_spaces(&agent, 0xFFFFFFFFu, 3, NULL, NULL, 0, &opts),
         MOFB_ERANGE, "obs_dim");
  MISUSE(MISUSE_LENGTH, mofb_agent_create_for_spaces(&agent, 2, 0xFFFFFFFFu, NULL, NULL, 0, &opts),
         MOFB_ERANGE, "num_actions");
  opts.encoding = MOFB_ENCODING_ONE_HOT;
  MISUSE(MISUSE_NUMBER, mofb_agent_create_for_spaces(&agent, 2, 3, low_nan, high, 2, &opts),
         MOFB_EINVAL, "obs_low[1] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_agent_create_for_spaces(&agent, 2, 3, low, high_inf, 2, &opts),
         MOFB_EINVAL, "obs_high[1] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_agent_create_for_spaces(&agent, 2, 3, high, low, 2, &opts),
         MOFB_EINVAL, "high > low");
  {
    /* A one-hot layout of 10^300 cells (a conversion that would be undefined if unchecked). */
    const double huge_high[] = {1.0, 1e300};
    MISUSE(MISUSE_NUMBER, mofb_agent_create_for_spaces(&agent, 2, 3, low, huge_high, 2, &opts),
           MOFB_ERANGE, "more than 2^20 cells");
  }
  /* The one-hot default needs bounds. */
  MISUSE(MISUSE_ORDER, mofb_agent_create_for_spaces(&agent, 2, 3, NULL, NULL, 0, &opts),
         MOFB_EINVAL, "bounds");
  assert_null(agent);
  MISUSE_SAFE(MISUSE_NULL, mofb_agent_destroy(NULL), (mofb_agent_destroy(NULL), 1));
}

static void threads_and_params(void **state) {
  mofb_param_info info = MOFB_PARAM_INFO_INIT;
  const size_t count = mofb_agent_param_count();
  double value = -1.0;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_agent_set_threads(NULL, 1), MOFB_EINVAL, "agent is NULL");
  MISUSE(MISUSE_NUMBER, mofb_agent_set_threads(g_agent, 1025), MOFB_ERANGE, "above the limit 1024");
  MISUSE(MISUSE_NUMBER, mofb_agent_set_threads(g_agent, 0xFFFFFFFFu), MOFB_ERANGE,
         "above the limit");

  MISUSE_SAFE(
      MISUSE_ORDER, mofb_agent_param_count(),
      (mofb_agent_param_info(&info, HUGE_LEN), mofb_agent_param_count() == count && count > 0));
  MISUSE(MISUSE_NULL, mofb_agent_param_info(NULL, 0), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_VALUE, mofb_agent_param_info(&info, count), MOFB_ERANGE, "out of range");
  MISUSE(MISUSE_VALUE, mofb_agent_param_info(&info, HUGE_LEN), MOFB_ERANGE, "out of range");
  info.struct_size = 0;
  MISUSE(MISUSE_VERSION, mofb_agent_param_info(&info, 0), MOFB_EVERSION, "struct_size");
  info.struct_size = 4;
  MISUSE(MISUSE_VERSION, mofb_agent_param_info(&info, 0), MOFB_EVERSION, "struct_size");

  MISUSE(MISUSE_NULL, mofb_agent_get_param(NULL, g_agent, "batch_size"), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_get_param(&value, NULL, "batch_size"), MOFB_EINVAL,
         "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_get_param(&value, g_agent, NULL), MOFB_EINVAL, "name is NULL");
  MISUSE(MISUSE_VALUE, mofb_agent_get_param(&value, g_agent, "no_such_param"), MOFB_ENOTFOUND,
         "no_such_param");
  MISUSE(MISUSE_VALUE, mofb_agent_get_param(&value, g_agent, "BATCH_SIZE"), MOFB_ENOTFOUND,
         "BATCH_SIZE");
  assert_true(value == -1.0);

  MISUSE(MISUSE_NULL, mofb_agent_set_param(NULL, "batch_size", 16), MOFB_EINVAL, "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_set_param(g_agent, NULL, 16), MOFB_EINVAL, "name is NULL");
  MISUSE(MISUSE_VALUE, mofb_agent_set_param(g_agent, "", 16), MOFB_ENOTFOUND, "unknown");
  MISUSE(MISUSE_NUMBER, mofb_agent_set_param(g_agent, "batch_size", NAN), MOFB_EINVAL,
         "batch_size");
  MISUSE(MISUSE_NUMBER, mofb_agent_set_param(g_agent, "batch_size", INFINITY), MOFB_EINVAL,
         "batch_size");
  MISUSE(MISUSE_NUMBER, mofb_agent_set_param(g_agent, "batch_size", 16.5), MOFB_EINVAL,
         "batch_size");
  MISUSE(MISUSE_NUMBER, mofb_agent_set_param(g_agent, "batch_size", -1.0), MOFB_ERANGE,
         "batch_size");
  MISUSE(MISUSE_NUMBER, mofb_agent_set_param(g_agent, "batch_size", 1e300), MOFB_ERANGE,
         "batch_size");
  MISUSE(MISUSE_NUMBER, mofb_agent_set_param(g_agent, "learning_rate_f", -1e-4), MOFB_ERANGE,
         "learning_rate_f");
  MISUSE(MISUSE_ORDER, mofb_agent_set_param(g_agent, "replay_capacity", 5000), MOFB_ESTATE,
         "replay_capacity");
  /* Nothing failed halfway: the value is what it was. */
  expect_ok(mofb_agent_get_param(&value, g_agent, "batch_size"));
  assert_true(value == 16.0);
}

static int stop_at_once(const mofb_train_progress *progress, void *user_data) {
  (void)progress;
  (void)user_data;
  return 1;
}

static void online_training(void **state) {
  mofb_env *env = misuse_env("dst-convex");
  mofb_env *other_actions = misuse_env("ftn-5");
  mofb_env *custom = misuse_custom_env(3);
  mofb_env *mirrored = misuse_env("dst-mirrored");
  mofb_agent_info before = MOFB_AGENT_INFO_INIT, after = MOFB_AGENT_INFO_INIT;
  (void)state;
  expect_ok(mofb_agent_get_info(&before, g_agent));
  MISUSE(MISUSE_NULL, mofb_agent_train(NULL, env, 10, 0, NULL, NULL), MOFB_EINVAL, "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_train(g_agent, NULL, 10, 0, NULL, NULL), MOFB_EINVAL,
         "env is NULL");
  MISUSE(MISUSE_VALUE, mofb_agent_train(g_agent, other_actions, 10, 0, NULL, NULL), MOFB_EINVAL,
         "env");
  MISUSE(MISUSE_VALUE, mofb_agent_train(g_agent, custom, 10, 0, NULL, NULL), MOFB_EINVAL, "env");
  /* The mirrored map's observations leave the convex map's one-hot layout. */
  MISUSE(MISUSE_VALUE, mofb_agent_train(g_agent, mirrored, 200, 0, NULL, NULL), MOFB_EINVAL,
         "layout");
  expect_ok(mofb_agent_get_info(&after, g_agent));
  assert_int_equal(after.env_steps, before.env_steps); /* nothing was stored */
  MISUSE(MISUSE_CALLBACK, mofb_agent_train(g_agent, env, 50, 10, stop_at_once, NULL),
         MOFB_ECANCELED, "progress callback");
  mofb_env_destroy(env);
  mofb_env_destroy(other_actions);
  mofb_env_destroy(custom);
  mofb_env_destroy(mirrored);
}

static void offline_training(void **state) {
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  mofb_agent *offline = NULL;
  const double obs[] = {0.0, 0.0, 1.0, 0.0}, next[] = {1.0, 0.0, 2.0, 0.0};
  const double obs_nan[] = {0.0, NAN, 1.0, 0.0}, next_inf[] = {1.0, 0.0, INFINITY, 0.0};
  const int32_t actions[] = {0, 1}, bad_actions[] = {0, 3}, negative_actions[] = {-1, 0};
  const int32_t terminals[] = {0, 1}, bad_terminals[] = {0, 2};
  (void)state;
  opts.encoding = MOFB_ENCODING_RAW;
  opts.z_dim = 8;
  opts.f_hidden = 16;
  opts.b_hidden = 16;
  expect_ok(mofb_agent_create_for_spaces(&offline, 2, 3, NULL, NULL, 0, &opts));

  /* Training before any transition was added. */
  MISUSE(MISUSE_ORDER, mofb_agent_train_offline(offline, 10, 0, NULL, NULL), MOFB_ESTATE,
         "no transitions");
  MISUSE(MISUSE_NULL, mofb_agent_train_offline(NULL, 10, 0, NULL, NULL), MOFB_EINVAL,
         "agent is NULL");

  MISUSE(MISUSE_NULL, mofb_agent_add_transitions(NULL, obs, 4, actions, next, 4, terminals, 2),
         MOFB_EINVAL, "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_add_transitions(offline, NULL, 4, actions, next, 4, terminals, 2),
         MOFB_EINVAL, "obs is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_add_transitions(offline, obs, 4, NULL, next, 4, terminals, 2),
         MOFB_EINVAL, "actions is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_add_transitions(offline, obs, 4, actions, NULL, 4, terminals, 2),
         MOFB_EINVAL, "next_obs is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_add_transitions(offline, obs, 4, actions, next, 4, NULL, 2),
         MOFB_EINVAL, "terminals is NULL");
  MISUSE(MISUSE_LENGTH, mofb_agent_add_transitions(offline, obs, 3, actions, next, 4, terminals, 2),
         MOFB_ERANGE, "obs_len is 3");
  MISUSE(MISUSE_LENGTH, mofb_agent_add_transitions(offline, obs, 4, actions, next, 5, terminals, 2),
         MOFB_ERANGE, "next_obs_len is 5");
  MISUSE(MISUSE_LENGTH,
         mofb_agent_add_transitions(offline, obs, 4, actions, next, 4, terminals, HUGE_LEN),
         MOFB_ERANGE, "obs_len");
  MISUSE(MISUSE_VALUE,
         mofb_agent_add_transitions(offline, obs, 4, bad_actions, next, 4, terminals, 2),
         MOFB_ERANGE, "actions[1] = 3");
  MISUSE(MISUSE_VALUE,
         mofb_agent_add_transitions(offline, obs, 4, negative_actions, next, 4, terminals, 2),
         MOFB_ERANGE, "actions[0] = -1");
  MISUSE(MISUSE_VALUE,
         mofb_agent_add_transitions(offline, obs, 4, actions, next, 4, bad_terminals, 2),
         MOFB_EINVAL, "terminals[1] must be 0 or 1");
  MISUSE(MISUSE_NUMBER,
         mofb_agent_add_transitions(offline, obs_nan, 4, actions, next, 4, terminals, 2),
         MOFB_EINVAL, "obs[1] is not finite");
  MISUSE(MISUSE_NUMBER,
         mofb_agent_add_transitions(offline, obs, 4, actions, next_inf, 4, terminals, 2),
         MOFB_EINVAL, "next_obs[2] is not finite");
  /* An agent created for an environment stores rewards: reward-free data cannot join it. */
  MISUSE(MISUSE_ORDER, mofb_agent_add_transitions(g_agent, obs, 4, actions, next, 4, terminals, 2),
         MOFB_ESTATE, "reward vectors");
  /* The failures stored nothing: training still finds the dataset empty. */
  MISUSE(MISUSE_ORDER, mofb_agent_train_offline(offline, 10, 0, NULL, NULL), MOFB_ESTATE,
         "no transitions");
  expect_ok(mofb_agent_add_transitions(offline, obs, 4, actions, next, 4, terminals, 2));
  MISUSE(MISUSE_CALLBACK, mofb_agent_train_offline(offline, 50, 1, stop_at_once, NULL),
         MOFB_ECANCELED, "progress callback");
  /* A reward-free dataset has no reward vectors to infer a latent from. */
  {
    double z[Z_DIM];
    const double w[] = {1.0};
    MISUSE(MISUSE_ORDER, mofb_agent_reward_latent(z, Z_DIM, offline, w, 1), MOFB_ESTATE,
           "reward-free");
  }
  mofb_agent_destroy(offline);
}

static void queries(void **state) {
  const double obs[] = {0.0, 0.0, 1.0, 0.0};
  const double obs_nan[] = {0.0, 0.0, NAN, 0.0};
  double z[2 * Z_DIM], z_nan[2 * Z_DIM], z_inf[2 * Z_DIM], q[8], z_out[2 * Z_DIM];
  int32_t actions[2];
  size_t i;
  (void)state;
  for (i = 0; i < 2 * Z_DIM; ++i) z[i] = z_nan[i] = z_inf[i] = 1.0;
  z_nan[3] = NAN;
  z_inf[Z_DIM] = -INFINITY;

  MISUSE(MISUSE_NULL, mofb_agent_act(NULL, 2, g_agent, obs, 4, z, 2 * Z_DIM), MOFB_EINVAL,
         "actions_out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_act(actions, 2, NULL, obs, 4, z, 2 * Z_DIM), MOFB_EINVAL,
         "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_act(actions, 2, g_agent, NULL, 4, z, 2 * Z_DIM), MOFB_EINVAL,
         "obs is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_act(actions, 2, g_agent, obs, 4, NULL, 2 * Z_DIM), MOFB_EINVAL,
         "z is NULL");
  MISUSE(MISUSE_LENGTH, mofb_agent_act(actions, 0, g_agent, obs, 0, z, 0), MOFB_ERANGE,
         "count is 0");
  MISUSE(MISUSE_LENGTH, mofb_agent_act(actions, 2, g_agent, obs, 3, z, 2 * Z_DIM), MOFB_ERANGE,
         "obs_len is 3");
  MISUSE(MISUSE_LENGTH, mofb_agent_act(actions, 2, g_agent, obs, 4, z, Z_DIM), MOFB_ERANGE,
         "z_len is 8");
  MISUSE(MISUSE_LENGTH, mofb_agent_act(actions, HUGE_LEN, g_agent, obs, 4, z, 2 * Z_DIM),
         MOFB_ERANGE, "obs_len");
  MISUSE(MISUSE_NUMBER, mofb_agent_act(actions, 2, g_agent, obs_nan, 4, z, 2 * Z_DIM), MOFB_EINVAL,
         "obs[2] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_agent_act(actions, 2, g_agent, obs, 4, z_nan, 2 * Z_DIM), MOFB_EINVAL,
         "z[3] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_agent_act(actions, 2, g_agent, obs, 4, z_inf, 2 * Z_DIM), MOFB_EINVAL,
         "z[8] is not finite");

  MISUSE(MISUSE_NULL, mofb_agent_q_values(NULL, 8, g_agent, obs, 4, z, 2 * Z_DIM, 2), MOFB_EINVAL,
         "q_out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_q_values(q, 8, NULL, obs, 4, z, 2 * Z_DIM, 2), MOFB_EINVAL,
         "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_q_values(q, 8, g_agent, NULL, 4, z, 2 * Z_DIM, 2), MOFB_EINVAL,
         "obs is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_q_values(q, 8, g_agent, obs, 4, NULL, 2 * Z_DIM, 2), MOFB_EINVAL,
         "z is NULL");
  MISUSE(MISUSE_LENGTH, mofb_agent_q_values(q, 8, g_agent, obs, 4, z, 2 * Z_DIM, 0), MOFB_ERANGE,
         "count is 0");
  MISUSE(MISUSE_LENGTH, mofb_agent_q_values(q, 7, g_agent, obs, 4, z, 2 * Z_DIM, 2), MOFB_ERANGE,
         "q_len is 7");
  MISUSE(MISUSE_LENGTH, mofb_agent_q_values(q, 8, g_agent, obs, 5, z, 2 * Z_DIM, 2), MOFB_ERANGE,
         "obs_len is 5");
  MISUSE(MISUSE_LENGTH, mofb_agent_q_values(q, 8, g_agent, obs, 4, z, 2 * Z_DIM + 1, 2),
         MOFB_ERANGE, "z_len is 17");
  MISUSE(MISUSE_LENGTH, mofb_agent_q_values(q, 8, g_agent, obs, 4, z, 2 * Z_DIM, HUGE_LEN),
         MOFB_ERANGE, "q_len");
  MISUSE(MISUSE_NUMBER, mofb_agent_q_values(q, 8, g_agent, obs_nan, 4, z, 2 * Z_DIM, 2),
         MOFB_EINVAL, "obs[2] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_agent_q_values(q, 8, g_agent, obs, 4, z_inf, 2 * Z_DIM, 2),
         MOFB_EINVAL, "z[8] is not finite");

  MISUSE(MISUSE_NULL, mofb_agent_embed(NULL, 2 * Z_DIM, g_agent, obs, 4, 2), MOFB_EINVAL,
         "z_out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_embed(z_out, 2 * Z_DIM, NULL, obs, 4, 2), MOFB_EINVAL,
         "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_embed(z_out, 2 * Z_DIM, g_agent, NULL, 4, 2), MOFB_EINVAL,
         "obs is NULL");
  MISUSE(MISUSE_LENGTH, mofb_agent_embed(z_out, 2 * Z_DIM, g_agent, obs, 4, 0), MOFB_ERANGE,
         "count is 0");
  MISUSE(MISUSE_LENGTH, mofb_agent_embed(z_out, Z_DIM, g_agent, obs, 4, 2), MOFB_ERANGE,
         "z_len is 8");
  MISUSE(MISUSE_LENGTH, mofb_agent_embed(z_out, 2 * Z_DIM, g_agent, obs, 2, 2), MOFB_ERANGE,
         "obs_len is 2");
  MISUSE(MISUSE_LENGTH, mofb_agent_embed(z_out, 2 * Z_DIM, g_agent, obs, 4, HUGE_LEN), MOFB_ERANGE,
         "z_len");
  MISUSE(MISUSE_NUMBER, mofb_agent_embed(z_out, 2 * Z_DIM, g_agent, obs_nan, 4, 2), MOFB_EINVAL,
         "obs[2] is not finite");
}

static int reward_fails(double *reward_out, const double *next_obs, size_t obs_len,
                        void *user_data) {
  (void)reward_out;
  (void)next_obs;
  (void)obs_len;
  (void)user_data;
  return 5;
}

static int reward_nan(double *reward_out, const double *next_obs, size_t obs_len, void *user_data) {
  (void)next_obs;
  (void)obs_len;
  (void)user_data;
  *reward_out = NAN;
  return 0;
}

static void reward_latents(void **state) {
  double z[Z_DIM];
  const double w[] = {0.5, 0.5}, w_nan[] = {0.5, NAN}, w_inf[] = {INFINITY, 0.0};
  const double w_zero[] = {0.0, 0.0};
  (void)state;
  MISUSE(MISUSE_NULL, mofb_agent_reward_latent(NULL, Z_DIM, g_agent, w, 2), MOFB_EINVAL,
         "z_out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_reward_latent(z, Z_DIM, NULL, w, 2), MOFB_EINVAL, "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_reward_latent(z, Z_DIM, g_agent, NULL, 2), MOFB_EINVAL,
         "weights is NULL");
  MISUSE(MISUSE_LENGTH, mofb_agent_reward_latent(z, Z_DIM - 1, g_agent, w, 2), MOFB_ERANGE,
         "z_len is 7");
  MISUSE(MISUSE_LENGTH, mofb_agent_reward_latent(z, Z_DIM, g_agent, w, 3), MOFB_ERANGE,
         "num_weights is 3");
  MISUSE(MISUSE_LENGTH, mofb_agent_reward_latent(z, Z_DIM, g_agent, w, 0), MOFB_ERANGE,
         "num_weights is 0");
  MISUSE(MISUSE_NUMBER, mofb_agent_reward_latent(z, Z_DIM, g_agent, w_nan, 2), MOFB_EINVAL,
         "weights[1] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_agent_reward_latent(z, Z_DIM, g_agent, w_inf, 2), MOFB_EINVAL,
         "weights[0] is not finite");
  MISUSE(MISUSE_NUMBER, mofb_agent_reward_latent(z, Z_DIM, g_agent, w_zero, 2), MOFB_EINVAL,
         "all zero");

  MISUSE(MISUSE_NULL, mofb_agent_reward_latent_fn(NULL, Z_DIM, g_agent, reward_nan, NULL),
         MOFB_EINVAL, "z_out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_reward_latent_fn(z, Z_DIM, NULL, reward_nan, NULL), MOFB_EINVAL,
         "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_reward_latent_fn(z, Z_DIM, g_agent, NULL, NULL), MOFB_EINVAL,
         "reward is NULL");
  MISUSE(MISUSE_LENGTH, mofb_agent_reward_latent_fn(z, 0, g_agent, reward_nan, NULL), MOFB_ERANGE,
         "z_len is 0");
  MISUSE(MISUSE_CALLBACK, mofb_agent_reward_latent_fn(z, Z_DIM, g_agent, reward_fails, NULL),
         MOFB_ECALLBACK, "code 5");
  MISUSE(MISUSE_CALLBACK, mofb_agent_reward_latent_fn(z, Z_DIM, g_agent, reward_nan, NULL),
         MOFB_ECALLBACK, "non-finite");
}

static void checkpoints(void **state) {
  char garbage[] = "/tmp/mofb-misuse-XXXXXX";
  const char text[] = "this is not a checkpoint\n";
  mofb_agent *loaded = SENTINEL_AGENT;
  mofb_agent_info info = MOFB_AGENT_INFO_INIT;
  int fd;
  (void)state;
  MISUSE(MISUSE_NULL, mofb_agent_save(NULL, "/tmp/x.mofb"), MOFB_EINVAL, "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_save(g_agent, NULL), MOFB_EINVAL, "path is NULL");
  MISUSE(MISUSE_VALUE, mofb_agent_save(g_agent, ""), MOFB_EINVAL, "path is empty");
  MISUSE(MISUSE_IO, mofb_agent_save(g_agent, MISUSE_MISSING_PATH), MOFB_EIO, MISUSE_MISSING_PATH);
  MISUSE(MISUSE_IO, mofb_agent_save(g_agent, "/tmp"), MOFB_EIO, "/tmp");

  MISUSE(MISUSE_NULL, mofb_agent_load(NULL, "/tmp/x.mofb"), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_load(&loaded, NULL), MOFB_EINVAL, "path is NULL");
  assert_null(loaded);
  loaded = SENTINEL_AGENT;
  MISUSE(MISUSE_IO, mofb_agent_load(&loaded, MISUSE_MISSING_PATH), MOFB_EIO, MISUSE_MISSING_PATH);
  assert_null(loaded);
  MISUSE(MISUSE_IO, mofb_agent_load(&loaded, "/tmp"), MOFB_EIO, "/tmp");
  fd = mkstemp(garbage);
  assert_true(fd >= 0);
  MISUSE(MISUSE_IO, mofb_agent_load(&loaded, garbage), MOFB_EIO, garbage); /* empty file */
  assert_int_equal(write(fd, text, sizeof text - 1), (ssize_t)(sizeof text - 1));
  close(fd);
  MISUSE(MISUSE_IO, mofb_agent_load(&loaded, garbage), MOFB_EIO, garbage);
  assert_null(loaded);
  unlink(garbage);

  MISUSE(MISUSE_NULL, mofb_agent_get_info(NULL, g_agent), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_get_info(&info, NULL), MOFB_EINVAL, "agent is NULL");
  info.struct_size = 0;
  MISUSE(MISUSE_VERSION, mofb_agent_get_info(&info, g_agent), MOFB_EVERSION, "struct_size");
  info.struct_size = 5;
  MISUSE(MISUSE_VERSION, mofb_agent_get_info(&info, g_agent), MOFB_EVERSION, "struct_size");
}

/* Agents with continuous actions (since 1.2): their own queries, the kind and its table. */
static void continuous_agents(void **state) {
  mofb_env *car = misuse_env("mo-mountaincarcontinuous");
  mofb_agent *agent = NULL;
  mofb_param_info info = MOFB_PARAM_INFO_INIT;
  double obs[2] = {-0.5, 0.0}, z[Z_DIM] = {1, 1, 1, 1, 1, 1, 1, 1}, action = 0.2, q = 0;
  double out[Z_DIM], feature = 0;
  size_t count = 0;
  int32_t kind = 0;
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  (void)state;
  opts.z_dim = Z_DIM;
  opts.f_hidden = opts.b_hidden = 16;
  opts.actor_hidden = 16;
  expect_ok(mofb_agent_create(&agent, car, &opts));

  MISUSE(MISUSE_NULL, mofb_agent_get_kind(NULL, agent), MOFB_EINVAL, "out is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_get_kind(&kind, NULL), MOFB_EINVAL, "agent is NULL");
  MISUSE(MISUSE_NULL, mofb_agent_kind_param_count(NULL, MOFB_AGENT_CONTINUOUS), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_VALUE, mofb_agent_kind_param_count(&count, 2), MOFB_EINVAL, "kind 2");
  MISUSE(MISUSE_VALUE, mofb_agent_kind_param_count(&count, -1), MOFB_EINVAL, "kind -1");
  MISUSE(MISUSE_NULL, mofb_agent_kind_param_info(NULL, MOFB_AGENT_CONTINUOUS, 0), MOFB_EINVAL,
         "out is NULL");
  MISUSE(MISUSE_VALUE, mofb_agent_kind_param_info(&info, 5, 0), MOFB_EINVAL, "kind 5");
  MISUSE(MISUSE_VALUE, mofb_agent_kind_param_info(&info, MOFB_AGENT_CONTINUOUS, 1000), MOFB_ERANGE,
         "index 1000");
  info.struct_size = 4;
  MISUSE(MISUSE_VERSION, mofb_agent_kind_param_info(&info, MOFB_AGENT_CONTINUOUS, 0), MOFB_EVERSION,
         "struct_size");

  MISUSE(MISUSE_NULL, mofb_agent_act_continuous(&action, 1, NULL, obs, 2, z, Z_DIM, 1), MOFB_EINVAL,
         "agent is NULL");
  MISUSE(MISUSE_VALUE, mofb_agent_act_continuous(&action, 1, g_agent, obs, 2, z, Z_DIM, 1),
         MOFB_EINVAL, "use mofb_agent_act");
  MISUSE(MISUSE_LENGTH, mofb_agent_act_continuous(&action, 1, agent, obs, 2, z, Z_DIM, 0),
         MOFB_ERANGE, "count is 0");
  MISUSE(MISUSE_LENGTH, mofb_agent_act_continuous(&action, 1, agent, obs, 2, z, Z_DIM, HUGE_LEN),
         MOFB_ERANGE, "actions_len is 1");
  MISUSE(MISUSE_NULL, mofb_agent_act_continuous(NULL, 1, agent, obs, 2, z, Z_DIM, 1), MOFB_EINVAL,
         "actions_out is NULL");
  MISUSE(MISUSE_LENGTH, mofb_agent_act_continuous(&action, 1, agent, obs, 1, z, Z_DIM, 1),
         MOFB_ERANGE, "obs_len");
  MISUSE(MISUSE_LENGTH, mofb_agent_act_continuous(&action, 1, agent, obs, 2, z, 3, 1), MOFB_ERANGE,
         "z_len");
  z[3] = NAN;
  MISUSE(MISUSE_NUMBER, mofb_agent_act_continuous(&action, 1, agent, obs, 2, z, Z_DIM, 1),
         MOFB_EINVAL, "z[3]");
  z[3] = 1;
  obs[0] = INFINITY;
  MISUSE(MISUSE_NUMBER, mofb_agent_act_continuous(&action, 1, agent, obs, 2, z, Z_DIM, 1),
         MOFB_EINVAL, "obs[0]");
  obs[0] = -0.5;

  MISUSE(MISUSE_NULL, mofb_agent_q_values_continuous(NULL, 1, agent, obs, 2, &action, 1, z, Z_DIM),
         MOFB_EINVAL, "q_out is NULL");
  MISUSE(MISUSE_VALUE, mofb_agent_q_values_continuous(&q, 1, g_agent, obs, 2, &action, 1, z, Z_DIM),
         MOFB_EINVAL, "use mofb_agent_q_values");
  MISUSE(MISUSE_LENGTH, mofb_agent_q_values_continuous(&q, 0, agent, obs, 2, &action, 1, z, Z_DIM),
         MOFB_ERANGE, "count is 0");
  MISUSE(MISUSE_LENGTH, mofb_agent_q_values_continuous(&q, 1, agent, obs, 2, &action, 2, z, Z_DIM),
         MOFB_ERANGE, "actions_len");
  action = 1.5;
  MISUSE(MISUSE_NUMBER, mofb_agent_q_values_continuous(&q, 1, agent, obs, 2, &action, 1, z, Z_DIM),
         MOFB_ERANGE, "actions[0] = 1.5");
  action = NAN;
  MISUSE(MISUSE_NUMBER, mofb_agent_q_values_continuous(&q, 1, agent, obs, 2, &action, 1, z, Z_DIM),
         MOFB_EINVAL, "actions[0] is not finite");
  action = 0.2;

  MISUSE(MISUSE_NULL, mofb_agent_embed_outcomes(NULL, Z_DIM, agent, obs, 2, &action, 1, NULL, 0, 1),
         MOFB_EINVAL, "z_out is NULL");
  MISUSE(MISUSE_VALUE,
         mofb_agent_embed_outcomes(out, Z_DIM, g_agent, obs, 2, &action, 1, NULL, 0, 1),
         MOFB_EINVAL, "use mofb_agent_embed");
  MISUSE(MISUSE_LENGTH,
         mofb_agent_embed_outcomes(out, Z_DIM, agent, obs, 2, &action, 1, &feature, 1, 1),
         MOFB_ERANGE, "features_len");
  MISUSE(MISUSE_LENGTH,
         mofb_agent_embed_outcomes(out, Z_DIM, agent, obs, 2, &action, 1, NULL, 0, 0), MOFB_ERANGE,
         "count is 0");
  MISUSE(MISUSE_NULL, mofb_agent_embed_outcomes(out, Z_DIM, agent, NULL, 2, &action, 1, NULL, 0, 1),
         MOFB_EINVAL, "next_obs is NULL");
  action = -2;
  MISUSE(MISUSE_NUMBER,
         mofb_agent_embed_outcomes(out, Z_DIM, agent, obs, 2, &action, 1, NULL, 0, 1), MOFB_ERANGE,
         "actions[0] = -2");
  /* The discrete agent's calls refuse the continuous agent, naming the one to use. */
  MISUSE(MISUSE_VALUE, mofb_agent_embed(out, Z_DIM, agent, obs, 2, 1), MOFB_EINVAL,
         "mofb_agent_embed_outcomes");
  mofb_agent_destroy(agent);
  mofb_env_destroy(car);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(options_and_create), cmocka_unit_test(create_for_spaces),
    cmocka_unit_test(threads_and_params), cmocka_unit_test(online_training),
    cmocka_unit_test(offline_training),   cmocka_unit_test(queries),
    cmocka_unit_test(reward_latents),     cmocka_unit_test(checkpoints),
    cmocka_unit_test(continuous_agents),
};

const struct misuse_group misuse_agent_group = {"misuse: agents", tests, MISUSE_ARRAY_LEN(tests),
                                                group_setup, group_teardown};
