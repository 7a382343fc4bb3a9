/*
 * A briefly trained agent for the C tests: enough for API, concurrency and misuse checks (not
 * for quality). Describe it with designated initialisers; zero fields take the defaults noted.
 *
 *   const agent_fixture f = {.encoding = MOFB_ENCODING_SCALED, .z_dim = 16, .hidden = 32,
 *                            .steps = 2000};
 *   mofb_agent *agent = agent_fixture_train(&f);
 *
 * A fixture with a `cache_name` is trained once per build of the tests: the first process
 * trains it and saves it (atomically, mofb_agent_save) in MOFB_TEST_AGENT_DIR
 * (<build>/tests/c/agents/<test>, emptied whenever the test is linked again, so whenever the
 * library changed); later processes load it (mofb_agent_load: the loaded agent acts bit-identically
 * to the saved one). So the valgrind stage, which runs the C tests of the build that ctest just
 * ran, memchecks the API calls that use the agent without the long training first; the tests of
 * training itself train their own agents.
 *
 * Include after <cmocka.h> (as expect.h, which it includes).
 */
#ifndef MOFB_TESTS_C_AGENT_FIXTURE_H
#define MOFB_TESTS_C_AGENT_FIXTURE_H

#include <mofb.h>
#include <stdio.h>

#include "expect.h"

typedef struct agent_fixture {
  const char *env_id;   /* NULL: "dst-convex"                                  */
  int32_t encoding;     /* a mofb_obs_encoding (0: raw)                         */
  uint32_t z_dim;       /* 0: the library's default                             */
  uint32_t hidden;      /* width of F and B; 0: the library's default           */
  uint32_t num_threads; /* 0: 1                                                 */
  uint64_t seed;
  double batch_size;      /* 0: the library's default                             */
  double random_steps;    /* 0: the library's default                             */
  uint64_t steps;         /* environment steps of training                        */
  const char *cache_name; /* NULL: trained in every process (see above)         */
} agent_fixture;

static inline mofb_agent *agent_fixture_train_now(const agent_fixture *f) {
  mofb_env *env = NULL;
  mofb_agent *agent = NULL;
  mofb_agent_options opts = MOFB_AGENT_OPTIONS_INIT;
  opts.encoding = f->encoding;
  if (f->z_dim != 0) opts.z_dim = f->z_dim;
  if (f->hidden != 0) opts.f_hidden = opts.b_hidden = f->hidden;
  opts.num_threads = f->num_threads != 0 ? f->num_threads : 1;
  opts.seed = f->seed;
  expect_ok(mofb_env_create(&env, f->env_id != NULL ? f->env_id : "dst-convex", NULL));
  expect_ok(mofb_agent_create(&agent, env, &opts));
  if (f->batch_size != 0) expect_ok(mofb_agent_set_param(agent, "batch_size", f->batch_size));
  if (f->random_steps != 0) expect_ok(mofb_agent_set_param(agent, "random_steps", f->random_steps));
  expect_ok(mofb_agent_train(agent, env, f->steps, 0, NULL, NULL));
  mofb_env_destroy(env);
  return agent;
}

static inline mofb_agent *agent_fixture_train(const agent_fixture *f) {
#ifdef MOFB_TEST_AGENT_DIR
  char path[4096];
  mofb_agent *agent = NULL;
  if (f->cache_name == NULL) return agent_fixture_train_now(f);
  snprintf(path, sizeof path, "%s/%s.mofb", MOFB_TEST_AGENT_DIR, f->cache_name);
  if (mofb_agent_load(&agent, path) == MOFB_OK) return agent;
  /* Not saved yet (or the directory is gone): train it, and save it for the next process. A
   * failed save (another process saving the same agent) leaves whichever file won. */
  agent = agent_fixture_train_now(f);
  (void)mofb_agent_save(agent, path);
  return agent;
#else
  return agent_fixture_train_now(f);
#endif
}

#endif /* MOFB_TESTS_C_AGENT_FIXTURE_H */
