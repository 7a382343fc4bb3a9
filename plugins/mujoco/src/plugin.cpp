// The MuJoCo plugin's entry point: registers each task id with libmofb through the public C
// API (mofb/sys/plugin.h), as user-defined continuous environments whose callbacks step a Task.
// No C++ exception leaves a callback: each becomes a status with a message (mofb_error_set).
#include <mofb.h>

#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "mujoco_task.h"

namespace {

using mofb::mujoco::Task;
using mofb::mujoco::TaskInfo;

// One environment's user data: its task and the features of its last step.
struct TaskState {
  std::unique_ptr<Task> task;
  std::vector<double> features;
};

TaskState* state_of(void* user_data) { return static_cast<TaskState*>(user_data); }

// Runs `body`, turning an exception into MOFB_ECALLBACK-style failure code 1 with its message.
template <class Body>
int guarded(Body&& body) {
  try {
    body();
    return 0;
  } catch (const std::exception& e) {
    mofb_error_set(MOFB_EINTERNAL, e.what());
  } catch (...) {
    mofb_error_set(MOFB_EINTERNAL, "unknown exception in the MuJoCo plugin");
  }
  return 1;
}

int reset(void* user_data, uint64_t seed, double* obs_out, size_t) {
  return guarded([&] { state_of(user_data)->task->reset(seed, obs_out); });
}

int step(void* user_data, const double* action, size_t, double* obs_out, size_t, double* reward_out,
         size_t, int32_t* terminated_out, int32_t*) {
  return guarded([&] {
    TaskState* s = state_of(user_data);
    *terminated_out = s->task->step(action, obs_out, reward_out, s->features.data()).terminated;
  });
}

int outcome_features(void* user_data, double* features_out, size_t len) {
  const TaskState* s = state_of(user_data);
  for (size_t i = 0; i < len; ++i) features_out[i] = s->features[i];
  return 0;
}

int clone(void* user_data, void** clone_out) {
  return guarded([&] {
    const TaskState* s = state_of(user_data);
    auto copy = std::make_unique<TaskState>();
    copy->task = s->task->clone();
    copy->features.assign(s->features.size(), 0.0);
    *clone_out = copy.release();
  });
}

void destroy(void* user_data) { delete state_of(user_data); }

// The options a MuJoCo task can honour: the step limit. Its observations are unbounded, so the
// scaled mode has no box to scale by.
mofb_status read_options(const mofb_env_options* opts, uint32_t& max_steps) {
  if (opts == nullptr) return MOFB_OK;
  if (opts->struct_size < 12) {
    return mofb_error_set(MOFB_EVERSION, "opts->struct_size is below the 1.0 size (12)");
  }
  if (opts->obs_mode != MOFB_OBS_RAW) {
    return mofb_error_set(MOFB_EINVAL,
                          "opts->obs_mode: MuJoCo tasks have unbounded observations, only "
                          "MOFB_OBS_RAW applies");
  }
  if (opts->max_steps != 0) max_steps = opts->max_steps;
  return MOFB_OK;
}

mofb_status make_environment(mofb_env** out, const mofb_env_options* opts, void* factory_data) {
  const std::string& id = *static_cast<const std::string*>(factory_data);
  auto state = std::make_unique<TaskState>();
  try {
    state->task = mofb::mujoco::make_task(id);
  } catch (const std::exception& e) {
    return mofb_error_set(MOFB_EINTERNAL, e.what());
  }
  const TaskInfo& info = state->task->info();
  uint32_t max_steps = info.max_steps;
  if (const mofb_status s = read_options(opts, max_steps); s != MOFB_OK) return s;
  state->features.assign(info.feature_names.size(), 0.0);
  std::vector<const char*> objectives, features;
  for (const std::string& name : info.objective_names) objectives.push_back(name.c_str());
  for (const std::string& name : info.feature_names) features.push_back(name.c_str());
  mofb_env_spec spec = MOFB_ENV_SPEC_INIT;
  spec.name = info.id.c_str();
  spec.obs_dim = static_cast<uint32_t>(info.obs_dim);
  spec.num_actions = 0;
  spec.reward_dim = static_cast<uint32_t>(info.reward_dim);
  spec.max_steps = max_steps;
  spec.objective_names = objectives.data();
  spec.action_dim = static_cast<uint32_t>(info.action_dim);
  spec.action_low = info.action_low.data();
  spec.action_high = info.action_high.data();
  spec.feature_dim = static_cast<uint32_t>(features.size());
  spec.feature_names = features.data();
  mofb_env_callbacks callbacks = MOFB_ENV_CALLBACKS_INIT;
  callbacks.reset = reset;
  callbacks.step_continuous = step;
  callbacks.outcome_features = outcome_features;
  callbacks.clone = clone;
  callbacks.destroy = destroy;
  // The environment owns the state from here, whether creation succeeds or not.
  return mofb_env_create_custom(out, &spec, &callbacks, state.release());
}

}  // namespace

extern "C" __attribute__((visibility("default"))) mofb_status mofb_plugin_register(
    uint32_t abi_minor) {
  if (abi_minor < 2) {
    return mofb_error_set(MOFB_EVERSION, "the MuJoCo plugin needs libmofb 1.2 or later");
  }
  // The ids live as long as the process: the plugin is never unloaded.
  static const std::vector<std::string> ids = mofb::mujoco::task_ids();
  for (const std::string& id : ids) {
    const mofb_status status =
        mofb_env_register(id.c_str(), make_environment, const_cast<std::string*>(&id));
    if (status != MOFB_OK) return status;
  }
  return MOFB_OK;
}
