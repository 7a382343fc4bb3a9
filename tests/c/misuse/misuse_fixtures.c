/* Objects the misuse groups share: built-in environments, a briefly trained agent, and a
 * minimal user-defined environment. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include <mofb.h>

#include "agent_fixture.h"
#include "misuse/misuse.h"

mofb_env *misuse_env(const char *id) {
  mofb_env *env = NULL;
  expect_ok(mofb_env_create(&env, id, NULL));
  assert_non_null(env);
  return env;
}

mofb_agent *misuse_trained_agent(void) {
  const agent_fixture f = {.encoding = MOFB_ENCODING_ONE_HOT,
                           .z_dim = 8,
                           .hidden = 16,
                           .batch_size = 16,
                           .random_steps = 100,
                           .steps = 300};
  return agent_fixture_train(&f);
}

/* A corridor: observation (position, 0), action 0 moves on and pays (1, 0), any other action
 * pays (0, 1) and stays; the episode terminates after `length` steps. */
struct corridor {
  uint32_t length;
  uint32_t steps;
  int *destroyed; /* counts the destroy callback's calls, if not NULL */
};

static void corridor_destroy(void *user_data) {
  struct corridor *c = (struct corridor *)user_data;
  if (c->destroyed != NULL) ++*c->destroyed;
  free(c);
}

static int corridor_reset(void *user_data, uint64_t seed, double *obs_out, size_t obs_len) {
  struct corridor *c = (struct corridor *)user_data;
  (void)seed;
  (void)obs_len;
  c->steps = 0;
  obs_out[0] = 0.0;
  obs_out[1] = 0.0;
  return 0;
}

static int corridor_step(void *user_data, int32_t action, double *obs_out, size_t obs_len,
                         double *reward_out, size_t reward_len, int32_t *terminated_out,
                         int32_t *truncated_out) {
  struct corridor *c = (struct corridor *)user_data;
  (void)obs_len;
  (void)reward_len;
  (void)truncated_out;
  ++c->steps;
  obs_out[0] = (double)c->steps;
  obs_out[1] = 0.0;
  reward_out[action == 0 ? 0 : 1] = 1.0;
  *terminated_out = c->steps >= c->length;
  return 0;
}

mofb_env *misuse_custom_env(uint32_t length) { return misuse_custom_env_counted(length, NULL); }

mofb_env *misuse_custom_env_counted(uint32_t length, int *destroyed) {
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  struct corridor *c = (struct corridor *)malloc(sizeof *c);
  mofb_env *env = NULL;
  assert_non_null(c);
  c->length = length;
  c->steps = 0;
  c->destroyed = destroyed;
  spec.obs_dim = 2;
  spec.num_actions = 3;
  spec.reward_dim = 2;
  callbacks.reset = corridor_reset;
  callbacks.step = corridor_step;
  callbacks.destroy = corridor_destroy;
  expect_ok(mofb_env_create_custom(&env, &spec, &callbacks, c));
  return env;
}
