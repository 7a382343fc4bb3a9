/*
 * A user-defined multi-objective MDP written in C and plugged into libmofb.
 *
 * The "two-shore corridor": a boat sits on a corridor of LENGTH cells, starting in the middle.
 * Action 0 moves it left, action 1 right. The left shore pays fish (objective 0), the right
 * shore pays wood (objective 1), and every step costs one
 * unit of fuel (objective 2). Reaching either shore ends the episode.
 *
 * The program creates the environment through the callback table, checks what libmofb reports
 * about it, then runs three fixed policies and prints their vector returns. Build it against
 * an installed libmofb with:  cc custom_env.c $(pkg-config --cflags --libs mofb)
 */
#include <stdio.h>
#include <stdlib.h>

#include <mofb.h>

#define LENGTH 9

typedef struct corridor {
  int position;
  int resets;
} corridor;

static int corridor_reset(void *user_data, uint64_t seed, double *obs_out, size_t obs_len) {
  corridor *c = (corridor *)user_data;
  (void)seed; /* deterministic */
  if (obs_len != 1) return 1;
  c->position = LENGTH / 2;
  c->resets += 1;
  obs_out[0] = (double)c->position;
  return 0;
}

static int corridor_step(void *user_data, int32_t action, double *obs_out, size_t obs_len,
                         double *reward_out, size_t reward_len, int32_t *terminated_out,
                         int32_t *truncated_out) {
  corridor *c = (corridor *)user_data;
  (void)truncated_out; /* libmofb enforces the step limit */
  if (obs_len != 1 || reward_len != 3) return 2;
  c->position += action == 0 ? -1 : 1;
  reward_out[0] = c->position == 0 ? 3.0 : 0.0;
  reward_out[1] = c->position == LENGTH - 1 ? 5.0 : 0.0;
  reward_out[2] = -1.0;
  *terminated_out = c->position == 0 || c->position == LENGTH - 1;
  obs_out[0] = (double)c->position;
  return 0;
}

static void corridor_destroy(void *user_data) {
  corridor *c = (corridor *)user_data;
  printf("destroy: the environment was reset %d times\n", c->resets);
  free(c);
}

/* Runs one episode with a deterministic policy and prints its vector return. */
static int run_episode(mofb_env *env, const char *label, int (*policy)(double obs, int t)) {
  double obs[1];
  double reward[3];
  double total[3] = {0.0, 0.0, 0.0};
  int32_t terminated = 0, truncated = 0;
  int t = 0;
  if (mofb_env_reset(obs, 1, env, 42) != MOFB_OK) return -1;
  while (!terminated && !truncated) {
    int k;
    if (mofb_env_step(obs, 1, reward, 3, &terminated, &truncated, env, policy(obs[0], t)) !=
        MOFB_OK) {
      return -1;
    }
    for (k = 0; k < 3; ++k) total[k] += reward[k];
    ++t;
  }
  printf("%-12s steps=%2d  return = (fish %.1f, wood %.1f, fuel %.1f)%s\n", label, t, total[0],
         total[1], total[2], truncated ? "  [truncated]" : "");
  return 0;
}

static int go_left(double obs, int t) {
  (void)obs;
  (void)t;
  return 0;
}
static int go_right(double obs, int t) {
  (void)obs;
  (void)t;
  return 1;
}
static int dither(double obs, int t) {
  (void)obs;
  return t % 2;
}

int main(void) {
  static const char *const names[3] = {"fish", "wood", "fuel"};
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  mofb_env_spec reported = MOFB_ENV_SPEC_INIT;
  mofb_env *env = NULL;
  corridor *state = (corridor *)calloc(1, sizeof *state);
  if (state == NULL) return 1;

  spec.obs_dim = 1;
  spec.num_actions = 2;
  spec.reward_dim = 3;
  spec.max_steps = 20;
  spec.name = "two-shore-corridor";
  spec.objective_names = names;
  callbacks.reset = corridor_reset;
  callbacks.step = corridor_step;
  callbacks.destroy = corridor_destroy;

  /* The environment owns `state` from here on, even if creation fails. */
  if (mofb_env_create_custom(&env, &spec, &callbacks, state) != MOFB_OK) {
    fprintf(stderr, "create failed: %s\n", mofb_last_error());
    return 1;
  }
  if (mofb_env_get_spec(&reported, env) != MOFB_OK) {
    fprintf(stderr, "get_spec failed: %s\n", mofb_last_error());
    mofb_env_destroy(env);
    return 1;
  }
  printf(
      "libmofb %s: environment '%s', obs_dim %u, %u actions, %u objectives (%s, %s, %s), "
      "max %u steps\n",
      mofb_version_string(), reported.name, reported.obs_dim, reported.num_actions,
      reported.reward_dim, reported.objective_names[0], reported.objective_names[1],
      reported.objective_names[2], reported.max_steps);

  if (run_episode(env, "always-left", go_left) != 0 ||
      run_episode(env, "always-right", go_right) != 0 || run_episode(env, "dither", dither) != 0) {
    fprintf(stderr, "episode failed: %s\n", mofb_last_error());
    mofb_env_destroy(env);
    return 1;
  }
  mofb_env_destroy(env);
  return 0;
}
