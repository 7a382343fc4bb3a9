/*
 * Batched callbacks of user-defined environments (mofb_env_callbacks.step_batch and
 * reset_batch, since 1.1): used for copies stepped together (extraction chunks, training's
 * collection_envs lanes), equivalent to the one-by-one callbacks, checked row by row, and
 * ignored for a 1.0 caller's callback table.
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

/* A chain of LENGTH cells: action 1 advances (reward (0, -1)); action 0 cashes in the cell
 * (reward (cell, 0)) and ends the episode, as does reaching the end. Calls are counted per
 * environment family in a Counter that every copy shares. */
enum { LENGTH = 8 };

typedef struct {
  int steps, resets, step_batches, reset_batches, largest_batch;
  long batched_rows;
  int fail_batch; /* step_batch returns 3 when set */
  int escape;     /* step_batch writes an observation past the chain */
} Counter;

typedef struct {
  int cell;
  Counter *counter;
} Chain;

static void chain_advance(Chain *c, int32_t action, double *obs, double *reward, int32_t *term) {
  if (action == 1 && c->cell + 1 < LENGTH) {
    c->cell++;
    reward[1] = -1.0;
  } else {
    reward[0] = c->cell;
    *term = 1;
  }
  if (c->cell == LENGTH - 1) *term = 1;
  obs[0] = c->cell;
}

static int chain_reset(void *user_data, uint64_t seed, double *obs, size_t obs_len) {
  Chain *c = (Chain *)user_data;
  (void)seed;
  (void)obs_len;
  c->counter->resets++;
  c->cell = 0;
  obs[0] = 0.0;
  return 0;
}

static int chain_step(void *user_data, int32_t action, double *obs, size_t obs_len, double *reward,
                      size_t reward_len, int32_t *term, int32_t *trunc) {
  Chain *c = (Chain *)user_data;
  (void)obs_len;
  (void)reward_len;
  (void)trunc;
  c->counter->steps++;
  chain_advance(c, action, obs, reward, term);
  return 0;
}

static int chain_step_batch(void *const *user_data, size_t count, const int32_t *actions,
                            double *obs, size_t obs_len, double *reward, size_t reward_len,
                            int32_t *term, int32_t *trunc) {
  Counter *counter = ((Chain *)user_data[0])->counter;
  size_t i;
  assert_int_equal(obs_len, count);
  assert_int_equal(reward_len, 2 * count);
  counter->step_batches++;
  counter->batched_rows += (long)count;
  if ((int)count > counter->largest_batch) counter->largest_batch = (int)count;
  if (counter->fail_batch) {
    mofb_error_set(MOFB_ECALLBACK, "the chain snapped");
    return 3;
  }
  for (i = 0; i < count; ++i) {
    assert_true(reward[2 * i] == 0.0 && reward[2 * i + 1] == 0.0 && term[i] == 0 && trunc[i] == 0);
    chain_advance((Chain *)user_data[i], actions[i], obs + i, reward + 2 * i, term + i);
  }
  if (counter->escape) obs[count - 1] = LENGTH;
  return 0;
}

static int chain_reset_batch(void *const *user_data, size_t count, const uint64_t *seeds,
                             double *obs, size_t obs_len) {
  size_t i;
  (void)seeds;
  assert_int_equal(obs_len, count);
  ((Chain *)user_data[0])->counter->reset_batches++;
  for (i = 0; i < count; ++i) {
    ((Chain *)user_data[i])->cell = 0;
    obs[i] = 0.0;
  }
  return 0;
}

static int chain_clone(void *user_data, void **clone_out) {
  Chain *copy = (Chain *)malloc(sizeof *copy);
  if (copy == NULL) return 1;
  *copy = *(const Chain *)user_data;
  copy->cell = 0;
  *clone_out = copy;
  return 0;
}

static const double kLow[1] = {0}, kHigh[1] = {LENGTH - 1};

/* make_chain's flags. */
enum { CHAIN_BATCHED = 1, CHAIN_UNCLONABLE = 2 };

static mofb_env *make_chain(Counter *counter, int flags, uint32_t struct_size) {
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  mofb_env *env = NULL;
  Chain *c = (Chain *)calloc(1, sizeof *c);
  assert_non_null(c);
  c->counter = counter;
  spec.obs_dim = 1;
  spec.num_actions = 2;
  spec.reward_dim = 2;
  spec.max_steps = 20;
  spec.name = "chain";
  spec.obs_low = kLow;
  spec.obs_high = kHigh;
  callbacks.reset = chain_reset;
  callbacks.step = chain_step;
  if (!(flags & CHAIN_UNCLONABLE)) callbacks.clone = chain_clone;
  callbacks.destroy = free;
  if (flags & CHAIN_BATCHED) {
    callbacks.step_batch = chain_step_batch;
    callbacks.reset_batch = chain_reset_batch;
  }
  if (struct_size != 0) callbacks.struct_size = struct_size;
  expect_ok(mofb_env_create_custom(&env, &spec, &callbacks, c));
  return env;
}

static void test_step_batch_steps_copies_in_one_call(void **state) {
  Counter counter = {0};
  mofb_env *envs[3];
  const int32_t actions[3] = {1, 0, 1};
  double obs[3], reward[6];
  int32_t term[3], trunc[3];
  size_t i;
  (void)state;
  envs[0] = make_chain(&counter, CHAIN_BATCHED, 0);
  expect_ok(mofb_env_clone(&envs[1], envs[0]));
  expect_ok(mofb_env_clone(&envs[2], envs[0]));
  expect_ok(mofb_env_reset_batch(obs, 3, envs, 3, 7));
  assert_int_equal(counter.reset_batches, 1);
  assert_int_equal(counter.resets, 0);
  expect_ok(mofb_env_step_batch(obs, 3, reward, 6, term, trunc, 3, envs, 3, actions, 3));
  assert_int_equal(counter.step_batches, 1);
  assert_int_equal(counter.steps, 0);
  assert_true(obs[0] == 1.0 && obs[1] == 0.0 && obs[2] == 1.0);
  assert_true(reward[1] == -1.0 && reward[2] == 0.0 && reward[3] == 0.0 && reward[5] == -1.0);
  assert_true(term[0] == 0 && term[1] == 1 && term[2] == 0);
  /* One environment alone is stepped by `step`. */
  expect_ok(mofb_env_reset(obs, 1, envs[1], 0));
  expect_ok(mofb_env_step(obs, 1, reward, 2, term, trunc, envs[1], 1));
  assert_int_equal(counter.steps, 1);
  for (i = 0; i < 3; ++i) mofb_env_destroy(envs[i]);
}

static void test_a_failing_or_escaping_batch_fails_every_row(void **state) {
  Counter counter = {0};
  mofb_env *envs[2];
  const int32_t actions[2] = {1, 1};
  double obs[2], reward[4];
  uint64_t steps = 0;
  (void)state;
  envs[0] = make_chain(&counter, CHAIN_BATCHED, 0);
  expect_ok(mofb_env_clone(&envs[1], envs[0]));
  expect_ok(mofb_env_reset_batch(obs, 2, envs, 2, 0));
  counter.fail_batch = 1;
  expect_error(mofb_env_step_batch(obs, 2, reward, 4, NULL, NULL, 0, envs, 2, actions, 2),
               MOFB_ECALLBACK, "callback 'step_batch' of environment 'chain' failed with code 3");
  expect_error(mofb_env_step_batch(obs, 2, reward, 4, NULL, NULL, 0, envs, 2, actions, 2),
               MOFB_ESTATE, "envs[0]"); /* the failed batch ended both episodes */
  counter.fail_batch = 0;
  counter.escape = 1;
  expect_ok(mofb_env_reset_batch(obs, 2, envs, 2, 0));
  expect_error(mofb_env_step_batch(obs, 2, reward, 4, NULL, NULL, 0, envs, 2, actions, 2),
               MOFB_ECALLBACK, "observation[0] = 8, outside its declared bounds [0, 7]");
  expect_ok(mofb_env_episode_steps(&steps, envs[0]));
  assert_int_equal(steps, 0);
  mofb_env_destroy(envs[0]);
  mofb_env_destroy(envs[1]);
}

static void test_a_1_0_callback_table_has_no_batched_callbacks(void **state) {
  Counter counter = {0};
  mofb_env *envs[2];
  double obs[2];
  (void)state;
  envs[0] = make_chain(&counter, CHAIN_BATCHED, (uint32_t)offsetof(mofb_env_callbacks, step_batch));
  expect_ok(mofb_env_clone(&envs[1], envs[0]));
  expect_ok(mofb_env_reset_batch(obs, 2, envs, 2, 0));
  assert_int_equal(counter.reset_batches, 0);
  assert_int_equal(counter.resets, 2);
  mofb_env_destroy(envs[0]);
  mofb_env_destroy(envs[1]);
}

/* The archive front and the selections of an extraction on `env` (2 threads). */
static void extract(mofb_agent *agent, mofb_env *env, double *front, size_t *points,
                    double *evaluated) {
  mofb_job_options options = MOFB_JOB_OPTIONS_INIT;
  mofb_job *job = NULL;
  options.pool_episodes = 16;
  options.gaussian_count = 256;
  options.num_threads = 2;
  expect_ok(mofb_job_create(&job, agent, env, &options));
  expect_ok(mofb_job_generate_weights(job, MOFB_WEIGHTS_EVENLY_SPACED, 11, 0));
  expect_ok(mofb_job_run(job, NULL, NULL));
  expect_ok(mofb_job_get_front(front, 2 * LENGTH, points, job, MOFB_FRONT_ARCHIVE));
  expect_ok(mofb_job_get_selection(NULL, 0, NULL, 0, evaluated, 22, job));
  mofb_job_destroy(job);
}

static void test_extraction_uses_the_batch_and_matches_one_by_one(void **state) {
  Counter batched_counter = {0}, plain_counter = {0};
  mofb_env *batched = make_chain(&batched_counter, CHAIN_BATCHED, 0);
  mofb_env *plain = make_chain(&plain_counter, 0, 0);
  mofb_agent_options agent_options = MOFB_AGENT_OPTIONS_INIT;
  mofb_agent *agent = NULL;
  double front_a[2 * LENGTH], front_b[2 * LENGTH], eval_a[22], eval_b[22];
  size_t points_a = 0, points_b = 0;
  (void)state;
  agent_options.z_dim = 8;
  agent_options.f_hidden = agent_options.b_hidden = 32;
  expect_ok(mofb_agent_create(&agent, plain, &agent_options)); /* one-hot from the bounds */
  /* Small batches: this test also runs under valgrind, where every update is slow; any
   * trained agent shows that the batched and one-by-one extractions agree. */
  expect_ok(mofb_agent_set_param(agent, "random_steps", 200));
  expect_ok(mofb_agent_set_param(agent, "batch_size", 16));
  expect_ok(mofb_agent_train(agent, plain, 800, 0, NULL, NULL));
  extract(agent, batched, front_a, &points_a, eval_a);
  extract(agent, plain, front_b, &points_b, eval_b);
  assert_int_equal(points_a, points_b);
  assert_memory_equal(front_a, front_b, 2 * points_a * sizeof(double));
  assert_memory_equal(eval_a, eval_b, sizeof eval_a);
  assert_true(batched_counter.step_batches > 0 && batched_counter.largest_batch >= 32);
  /* `step` only for a lone copy (the last one still running in its chunk). */
  assert_true(batched_counter.batched_rows > 10 * (long)batched_counter.steps);
  assert_int_equal(plain_counter.step_batches, 0);
  mofb_agent_destroy(agent);
  mofb_env_destroy(batched);
  mofb_env_destroy(plain);
}

/* Embeddings of every cell and the Q-values of every cell for two latents: what training made. */
static void agent_outputs(const mofb_agent *agent, double *out) {
  double obs[LENGTH], z[2 * LENGTH * 8];
  size_t i;
  for (i = 0; i < LENGTH; ++i) obs[i] = (double)i;
  expect_ok(mofb_agent_embed(out, LENGTH * 8, agent, obs, LENGTH, LENGTH));
  for (i = 0; i < LENGTH * 8; ++i) z[i] = out[i];
  expect_ok(
      mofb_agent_q_values(out + LENGTH * 8, 2 * LENGTH, agent, obs, LENGTH, z, LENGTH * 8, LENGTH));
}

static mofb_agent *train_in_lanes(mofb_env *env, double lanes, uint64_t steps) {
  mofb_agent_options agent_options = MOFB_AGENT_OPTIONS_INIT;
  mofb_agent *agent = NULL;
  agent_options.z_dim = 8;
  agent_options.f_hidden = agent_options.b_hidden = 32;
  expect_ok(mofb_agent_create(&agent, env, &agent_options));
  /* Small batches: this test also runs under valgrind, where every update is slow. */
  expect_ok(mofb_agent_set_param(agent, "random_steps", 200));
  expect_ok(mofb_agent_set_param(agent, "batch_size", 16));
  expect_ok(mofb_agent_set_param(agent, "collection_envs", lanes));
  expect_ok(mofb_agent_train(agent, env, steps, 0, NULL, NULL));
  return agent;
}

static void test_training_lanes_step_through_the_batch_like_one_by_one(void **state) {
  Counter batched_counter = {0}, plain_counter = {0}, lone_counter = {0};
  mofb_env *batched = make_chain(&batched_counter, CHAIN_BATCHED, 0);
  mofb_env *plain = make_chain(&plain_counter, 0, 0);
  mofb_env *lone = make_chain(&lone_counter, 0, 0);
  mofb_agent *a = NULL, *b = NULL;
  double out_a[LENGTH * 8 + 2 * LENGTH], out_b[LENGTH * 8 + 2 * LENGTH];
  (void)state;
  a = train_in_lanes(batched, 8, 400);
  b = train_in_lanes(plain, 8, 400);
  agent_outputs(a, out_a);
  agent_outputs(b, out_b);
  assert_memory_equal(out_a, out_b, sizeof out_a);
  /* 50 rounds of 8 lanes, each one step_batch call of 8 rows; no lone step. */
  assert_int_equal(batched_counter.step_batches, 50);
  assert_int_equal(batched_counter.largest_batch, 8);
  assert_int_equal(batched_counter.batched_rows, 400);
  assert_int_equal(batched_counter.steps, 0);
  assert_int_equal(plain_counter.steps, 400);
  mofb_agent_destroy(a);
  mofb_agent_destroy(b);
  /* An environment without a clone callback is refused for lanes, naming the parameter. */
  {
    mofb_env *unclonable = make_chain(&lone_counter, CHAIN_UNCLONABLE, 0);
    a = train_in_lanes(lone, 1, 0);
    expect_ok(mofb_agent_set_param(a, "collection_envs", 4));
    expect_error(mofb_agent_train(a, unclonable, 10, 0, NULL, NULL), MOFB_ENOTSUP,
                 "collection_envs = 4");
    assert_int_equal(lone_counter.steps, 0);
    mofb_agent_destroy(a);
    mofb_env_destroy(unclonable);
  }
  mofb_env_destroy(batched);
  mofb_env_destroy(plain);
  mofb_env_destroy(lone);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_step_batch_steps_copies_in_one_call),
      cmocka_unit_test(test_a_failing_or_escaping_batch_fails_every_row),
      cmocka_unit_test(test_a_1_0_callback_table_has_no_batched_callbacks),
      cmocka_unit_test(test_extraction_uses_the_batch_and_matches_one_by_one),
      cmocka_unit_test(test_training_lanes_step_through_the_batch_like_one_by_one),
  };
  return cmocka_run_group_tests(tests, NULL, expect_report_teardown);
}
