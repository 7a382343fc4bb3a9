/*
 * A test plugin (mofb/sys/plugin.h): registers "test-walk-v0", a point on a line pushed by a
 * force in [-1, 1], through the public C API only. Reward (x, -a^2); one outcome feature, the
 * step's velocity, which the observation (the position) leaves out.
 */
#include <stdlib.h>

#include <mofb.h>

typedef struct {
  double x, v;
} Walk;

static int walk_reset(void *user_data, uint64_t seed, double *obs_out, size_t obs_len) {
  Walk *w = (Walk *)user_data;
  (void)obs_len;
  w->x = (double)(seed % 7) * 0.1;
  w->v = 0;
  obs_out[0] = w->x;
  return 0;
}

static int walk_step(void *user_data, const double *action, size_t action_len, double *obs_out,
                     size_t obs_len, double *reward_out, size_t reward_len, int32_t *terminated_out,
                     int32_t *truncated_out) {
  Walk *w = (Walk *)user_data;
  (void)action_len, (void)obs_len, (void)reward_len, (void)truncated_out;
  w->v = 0.1 * action[0];
  w->x += w->v;
  obs_out[0] = w->x;
  reward_out[0] = w->x;
  reward_out[1] = -action[0] * action[0];
  *terminated_out = w->x > 1.0;
  return 0;
}

static int walk_features(void *user_data, double *features_out, size_t features_len) {
  (void)features_len;
  features_out[0] = ((Walk *)user_data)->v;
  return 0;
}

static int walk_clone(void *user_data, void **clone_out) {
  Walk *copy = (Walk *)malloc(sizeof(Walk));
  if (copy == NULL) return 1;
  *copy = *(Walk *)user_data;
  *clone_out = copy;
  return 0;
}

static mofb_status walk_factory(mofb_env **out, const mofb_env_options *opts, void *data) {
  static const double low[1] = {-1}, high[1] = {1};
  static const char *const objectives[2] = {"position", "effort"};
  static const char *const features[1] = {"velocity"};
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  Walk *walk = (Walk *)calloc(1, sizeof(Walk));
  (void)opts, (void)data;
  if (walk == NULL) return mofb_error_set(MOFB_ENOMEM, "no memory for the walk");
  spec.name = "test-walk-v0";
  spec.obs_dim = 1;
  spec.reward_dim = 2;
  spec.max_steps = 50;
  spec.objective_names = objectives;
  spec.action_dim = 1;
  spec.action_low = low;
  spec.action_high = high;
  spec.feature_dim = 1;
  spec.feature_names = features;
  callbacks.reset = walk_reset;
  callbacks.step_continuous = walk_step;
  callbacks.outcome_features = walk_features;
  callbacks.clone = walk_clone;
  callbacks.destroy = free;
  return mofb_env_create_custom(out, &spec, &callbacks, walk);
}

__attribute__((visibility("default"))) mofb_status mofb_plugin_register(uint32_t abi_minor) {
  (void)abi_minor;
  return mofb_env_register("test-walk-v0", walk_factory, NULL);
}
