// The C API of environments: built-in creation, description, episodes, reference fronts.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "capi/env_handle.h"
#include "capi/env_registry.h"
#include "capi/marshal.h"
#include "core/env/batch.h"
#include "core/env/maze.h"
#include "core/env/reference_front.h"
#include "core/env/registry.h"

using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::require_arg;
using mofb::capi::require_array;
using mofb::capi::write_flag;

mofb_env::mofb_env(std::unique_ptr<mofb::core::Environment> environment)
    : impl(std::move(environment)) {
  for (const std::string& name : impl->spec().objective_names) {
    objective_name_ptrs.push_back(name.c_str());
  }
  for (const std::string& name : impl->spec().feature_names) {
    feature_name_ptrs.push_back(name.c_str());
  }
}

namespace mofb::capi {

void publish_env(mofb_env** out, std::unique_ptr<core::Environment> environment) {
  *out = new mofb_env(std::move(environment));
}

}  // namespace mofb::capi

namespace {

constexpr std::size_t kEnvOptionsSize10 = mofb::capi::abi10::kEnvOptions;
constexpr std::size_t kEnvSpecSize10 = mofb::capi::abi10::kEnvSpec;

const mofb::core::Environment& env_ref(const mofb_env* env, const char* name = "env") {
  require_arg(env, name);
  return *env->impl;
}

mofb::core::Environment& env_ref(mofb_env* env, const char* name = "env") {
  require_arg(env, name);
  return *env->impl;
}

// The spec every environment of a batch must share, read from envs[0] alone: callers check
// their array lengths against it before anything walks envs, so that a num_envs larger than
// the caller's arrays is refused before anything past envs[0] is read.
const mofb::core::EnvSpec& first_spec(mofb_env* const* envs, std::size_t num_envs) {
  require_arg(envs, "envs");
  if (num_envs == 0) fail(MOFB_ERANGE, "num_envs is 0");
  if (envs[0] == nullptr) fail(MOFB_EINVAL, "envs[0] is NULL");
  return envs[0]->impl->spec();
}

// The core environments behind a batch's handles, every one non-NULL (the core checks that
// they match and appear once: core/env/batch.h).
std::vector<mofb::core::Environment*> batch_impls(mofb_env* const* envs, std::size_t num_envs) {
  std::vector<mofb::core::Environment*> impls(num_envs);
  for (std::size_t i = 0; i < num_envs; ++i) {
    if (envs[i] == nullptr) fail(MOFB_EINVAL, "envs[" + std::to_string(i) + "] is NULL");
    impls[i] = envs[i]->impl.get();
  }
  return impls;
}

// The index-th of the first `count` built-in ids into *out.
mofb_status builtin_id(const char** out, std::size_t index, std::size_t count) {
  require_arg(out, "out");
  *out = nullptr;
  if (index >= count) {
    fail(MOFB_ERANGE,
         "index " + std::to_string(index) + " is out of range [0, " + std::to_string(count) + ")");
  }
  *out = mofb::core::builtin_environments()[index].id;
  return MOFB_OK;
}

// The output arguments of a batched step, checked against num_envs environments of `spec`.
void check_batch_outputs(const mofb::core::EnvSpec& spec, size_t num_envs, const double* obs_out,
                         size_t obs_len, const double* reward_out, size_t reward_len,
                         const int32_t* terminated_out, const int32_t* truncated_out,
                         size_t flags_len) {
  using mofb::capi::checked_product;
  require_array(obs_out, obs_len, checked_product(num_envs, spec.obs_dim, "obs_len"), "obs_out",
                "obs_len");
  require_array(reward_out, reward_len, checked_product(num_envs, spec.reward_dim, "reward_len"),
                "reward_out", "reward_len");
  if ((terminated_out != nullptr || truncated_out != nullptr) && flags_len != num_envs) {
    fail(MOFB_ERANGE,
         "flags_len is " + std::to_string(flags_len) + ", expected " + std::to_string(num_envs));
  }
}

void write_batch_flags(const std::vector<mofb::core::StepOutcome>& outcomes,
                       int32_t* terminated_out, int32_t* truncated_out) {
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (terminated_out != nullptr) write_flag(terminated_out + i, outcomes[i].terminated);
    if (truncated_out != nullptr) write_flag(truncated_out + i, outcomes[i].truncated);
  }
}

}  // namespace

extern "C" {

mofb_status mofb_env_options_init(mofb_env_options* opts, size_t struct_size) {
  return guarded(__func__, [&] {
    // Static storage zero-fills any padding, so callers get byte-identical structs.
    static const mofb_env_options defaults = MOFB_ENV_OPTIONS_INIT;
    mofb::capi::init_versioned(opts, struct_size, defaults, kEnvOptionsSize10, "opts");
    return MOFB_OK;
  });
}

mofb_status mofb_env_spec_init(mofb_env_spec* spec, size_t struct_size) {
  return guarded(__func__, [&] {
    // Static storage zero-fills the padding, so callers get byte-identical structs.
    static const mofb_env_spec defaults = MOFB_ENV_SPEC_INIT;
    mofb::capi::init_versioned(spec, struct_size, defaults, kEnvSpecSize10, "spec");
    return MOFB_OK;
  });
}

// 1.0 and 1.1 callers were promised num_actions >= 1 for every listed id: the original pair
// lists the discrete built-ins (the first part of the list), the _all pair every one.
size_t mofb_env_builtin_count(void) { return mofb::core::discrete_builtin_count(); }

size_t mofb_env_builtin_count_all(void) { return mofb::core::builtin_environments().size(); }

mofb_status mofb_env_builtin_id(const char** out, size_t index) {
  return guarded(__func__, [&] { return builtin_id(out, index, mofb_env_builtin_count()); });
}

mofb_status mofb_env_builtin_id_all(const char** out, size_t index) {
  return guarded(__func__, [&] { return builtin_id(out, index, mofb_env_builtin_count_all()); });
}

mofb_status mofb_env_create(mofb_env** out, const char* id, const mofb_env_options* opts) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = nullptr;
    require_arg(id, "id");
    mofb_env_options options = MOFB_ENV_OPTIONS_INIT;
    mofb::capi::read_versioned(options, opts, kEnvOptionsSize10, "opts");
    mofb::core::BuiltinOptions builtin;
    switch (options.obs_mode) {
      case MOFB_OBS_RAW:
        builtin.obs_mode = mofb::core::ObsMode::raw;
        break;
      case MOFB_OBS_SCALED:
        builtin.obs_mode = mofb::core::ObsMode::scaled;
        break;
      default:
        fail(MOFB_EINVAL,
             "opts->obs_mode " + std::to_string(options.obs_mode) + " is not a mofb_obs_mode");
    }
    builtin.max_steps = options.max_steps;
    const std::string name = id;
    const bool built_in =
        mofb::core::is_maze_id(name) || mofb::core::canonical_builtin_id(name) != nullptr;
    if (!built_in && mofb::capi::create_registered(out, name, opts)) return MOFB_OK;
    if (!built_in) {
      fail(MOFB_ENOTFOUND, "unknown environment id '" + name +
                               "' (see mofb_env_builtin_id_all and mofb_env_registered_id for "
                               "the list; procedural mazes are "
                               "'maze-<rows>x<cols>-k<objectives>-s<seed>')" +
                               mofb::capi::plugin_failures());
    }
    mofb::capi::publish_env(out, mofb::core::make_builtin(name, builtin));
    return MOFB_OK;
  });
}

mofb_status mofb_env_clone(mofb_env** out, const mofb_env* env) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = nullptr;
    mofb::capi::publish_env(out, env_ref(env).clone());
    return MOFB_OK;
  });
}

void mofb_env_destroy(mofb_env* env) { delete env; }

mofb_status mofb_env_get_spec(mofb_env_spec* out, const mofb_env* env) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    const mofb::core::EnvSpec& spec = env_ref(env).spec();
    mofb_env_spec full;
    std::memset(&full, 0, sizeof full);  // no uninitialised padding reaches the caller
    full.obs_dim = static_cast<uint32_t>(spec.obs_dim);
    full.num_actions = static_cast<uint32_t>(spec.num_actions);
    full.reward_dim = static_cast<uint32_t>(spec.reward_dim);
    full.max_steps = spec.max_steps;
    full.name = spec.name.c_str();
    full.objective_names = env->objective_name_ptrs.data();
    full.obs_low = spec.obs_low.data();
    full.obs_high = spec.obs_high.data();
    full.reward_low = spec.reward_low.data();
    full.reward_high = spec.reward_high.data();
    full.action_dim = static_cast<uint32_t>(spec.action_dim);
    full.action_low = spec.continuous_actions() ? spec.action_low.data() : nullptr;
    full.action_high = spec.continuous_actions() ? spec.action_high.data() : nullptr;
    full.feature_dim = static_cast<uint32_t>(spec.feature_dim);
    full.feature_names = spec.feature_dim != 0 ? env->feature_name_ptrs.data() : nullptr;
    mofb::capi::write_versioned(out, full, kEnvSpecSize10, "MOFB_ENV_SPEC_INIT");
    return MOFB_OK;
  });
}

mofb_status mofb_env_objective_name(const char** out, const mofb_env* env, size_t index) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = nullptr;
    const mofb::core::EnvSpec& spec = env_ref(env).spec();
    if (index >= spec.reward_dim) {
      fail(MOFB_ERANGE, "index " + std::to_string(index) + " is out of range [0, " +
                            std::to_string(spec.reward_dim) + ")");
    }
    *out = spec.objective_names[index].c_str();
    return MOFB_OK;
  });
}

mofb_status mofb_env_obs_bounds(double* low_out, double* high_out, size_t len,
                                const mofb_env* env) {
  return guarded(__func__, [&] {
    const mofb::core::EnvSpec& spec = env_ref(env).spec();
    require_array(low_out, len, spec.obs_dim, "low_out", "len");
    require_arg(high_out, "high_out");
    std::copy(spec.obs_low.begin(), spec.obs_low.end(), low_out);
    std::copy(spec.obs_high.begin(), spec.obs_high.end(), high_out);
    return MOFB_OK;
  });
}

mofb_status mofb_env_reward_bounds(double* low_out, double* high_out, size_t len,
                                   const mofb_env* env) {
  return guarded(__func__, [&] {
    const mofb::core::EnvSpec& spec = env_ref(env).spec();
    require_array(low_out, len, spec.reward_dim, "low_out", "len");
    require_arg(high_out, "high_out");
    std::copy(spec.reward_low.begin(), spec.reward_low.end(), low_out);
    std::copy(spec.reward_high.begin(), spec.reward_high.end(), high_out);
    return MOFB_OK;
  });
}

mofb_status mofb_env_action_bounds(double* low_out, double* high_out, size_t len,
                                   const mofb_env* env) {
  return guarded(__func__, [&] {
    const mofb::core::EnvSpec& spec = env_ref(env).spec();
    if (!spec.continuous_actions()) {
      fail(MOFB_EINVAL, "environment '" + spec.name + "' has discrete actions (" +
                            std::to_string(spec.num_actions) + "): it has no action bounds");
    }
    require_array(low_out, len, spec.action_dim, "low_out", "len");
    require_arg(high_out, "high_out");
    std::copy(spec.action_low.begin(), spec.action_low.end(), low_out);
    std::copy(spec.action_high.begin(), spec.action_high.end(), high_out);
    return MOFB_OK;
  });
}

mofb_status mofb_env_reset(double* obs_out, size_t obs_len, mofb_env* env, uint64_t seed) {
  return guarded(__func__, [&] {
    mofb::core::Environment& e = env_ref(env);
    require_array(obs_out, obs_len, e.spec().obs_dim, "obs_out", "obs_len");
    e.reset(seed, obs_out);
    return MOFB_OK;
  });
}

mofb_status mofb_env_step(double* obs_out, size_t obs_len, double* reward_out, size_t reward_len,
                          int32_t* terminated_out, int32_t* truncated_out, mofb_env* env,
                          int32_t action) {
  return guarded(__func__, [&] {
    mofb::core::Environment& e = env_ref(env);
    require_array(obs_out, obs_len, e.spec().obs_dim, "obs_out", "obs_len");
    require_array(reward_out, reward_len, e.spec().reward_dim, "reward_out", "reward_len");
    const mofb::core::StepOutcome outcome = e.step(action, obs_out, reward_out);
    write_flag(terminated_out, outcome.terminated);
    write_flag(truncated_out, outcome.truncated);
    return MOFB_OK;
  });
}

mofb_status mofb_env_step_continuous(double* obs_out, size_t obs_len, double* reward_out,
                                     size_t reward_len, int32_t* terminated_out,
                                     int32_t* truncated_out, mofb_env* env, const double* action,
                                     size_t action_len) {
  return guarded(__func__, [&] {
    mofb::core::Environment& e = env_ref(env);
    const mofb::core::EnvSpec& spec = e.spec();
    require_array(obs_out, obs_len, spec.obs_dim, "obs_out", "obs_len");
    require_array(reward_out, reward_len, spec.reward_dim, "reward_out", "reward_len");
    // A discrete environment's own message (step it with an index) before the length check.
    if (spec.continuous_actions())
      require_array(action, action_len, spec.action_dim, "action", "action_len");
    const mofb::core::StepOutcome outcome = e.step_continuous(action, obs_out, reward_out);
    write_flag(terminated_out, outcome.terminated);
    write_flag(truncated_out, outcome.truncated);
    return MOFB_OK;
  });
}

mofb_status mofb_env_reset_batch(double* obs_out, size_t obs_len, mofb_env* const* envs,
                                 size_t num_envs, uint64_t seed) {
  return guarded(__func__, [&] {
    const mofb::core::EnvSpec& spec = first_spec(envs, num_envs);
    require_array(obs_out, obs_len, mofb::capi::checked_product(num_envs, spec.obs_dim, "obs_len"),
                  "obs_out", "obs_len");
    mofb::core::reset_batch(batch_impls(envs, num_envs), seed, obs_out);
    return MOFB_OK;
  });
}

mofb_status mofb_env_step_batch(double* obs_out, size_t obs_len, double* reward_out,
                                size_t reward_len, int32_t* terminated_out, int32_t* truncated_out,
                                size_t flags_len, mofb_env* const* envs, size_t num_envs,
                                const int32_t* actions, size_t actions_len) {
  return guarded(__func__, [&] {
    const mofb::core::EnvSpec& spec = first_spec(envs, num_envs);
    check_batch_outputs(spec, num_envs, obs_out, obs_len, reward_out, reward_len, terminated_out,
                        truncated_out, flags_len);
    require_array(actions, actions_len, num_envs, "actions", "actions_len");
    std::vector<mofb::core::StepOutcome> outcomes;
    mofb::core::step_batch(batch_impls(envs, num_envs), actions, obs_out, reward_out, outcomes);
    write_batch_flags(outcomes, terminated_out, truncated_out);
    return MOFB_OK;
  });
}

mofb_status mofb_env_step_batch_continuous(double* obs_out, size_t obs_len, double* reward_out,
                                           size_t reward_len, int32_t* terminated_out,
                                           int32_t* truncated_out, size_t flags_len,
                                           mofb_env* const* envs, size_t num_envs,
                                           const double* actions, size_t actions_len) {
  return guarded(__func__, [&] {
    const mofb::core::EnvSpec& spec = first_spec(envs, num_envs);
    check_batch_outputs(spec, num_envs, obs_out, obs_len, reward_out, reward_len, terminated_out,
                        truncated_out, flags_len);
    if (spec.continuous_actions()) {
      require_array(actions, actions_len,
                    mofb::capi::checked_product(num_envs, spec.action_dim, "actions_len"),
                    "actions", "actions_len");
    }
    std::vector<mofb::core::StepOutcome> outcomes;
    mofb::core::step_batch_continuous(batch_impls(envs, num_envs), actions, obs_out, reward_out,
                                      outcomes);
    write_batch_flags(outcomes, terminated_out, truncated_out);
    return MOFB_OK;
  });
}

mofb_status mofb_env_episode_steps(uint64_t* out, const mofb_env* env) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = env_ref(env).episode_steps();
    return MOFB_OK;
  });
}

mofb_status mofb_env_outcome_features(double* features_out, size_t features_len,
                                      const mofb_env* env) {
  return guarded(__func__, [&] {
    const mofb::core::Environment& e = env_ref(env);
    const mofb::core::EnvSpec& spec = e.spec();
    if (spec.feature_dim == 0) {
      fail(MOFB_EINVAL, "environment '" + spec.name + "' declares no outcome features");
    }
    require_array(features_out, features_len, spec.feature_dim, "features_out", "features_len");
    if (e.episode_steps() == 0) {
      fail(MOFB_ESTATE, "environment '" + spec.name +
                            "' has taken no step since its reset: there are no features to read");
    }
    e.outcome_features(features_out);
    return MOFB_OK;
  });
}

mofb_status mofb_env_reference_front(double* points_out, size_t points_len, size_t* num_points_out,
                                     const mofb_env* env, double gamma, const uint32_t* objectives,
                                     size_t num_objectives, uint32_t flags) {
  return guarded(__func__, [&] {
    require_arg(num_points_out, "num_points_out");
    *num_points_out = 0;
    const mofb::core::Environment& e = env_ref(env);
    if (num_objectives != 0) require_arg(objectives, "objectives");
    // More than reward_dim indices must repeat one: refuse before reading them.
    if (num_objectives > e.spec().reward_dim) {
      fail(MOFB_ERANGE, "num_objectives is " + std::to_string(num_objectives) +
                            ", the environment has " + std::to_string(e.spec().reward_dim));
    }
    if ((flags & ~MOFB_FRONT_NONDOMINATED) != 0) {
      fail(MOFB_EINVAL,
           "flags has unknown bits " + std::to_string(flags & ~MOFB_FRONT_NONDOMINATED));
    }
    std::vector<std::size_t> selection(objectives, objectives + num_objectives);
    const mofb::core::PointSet front =
        mofb::core::reference_front(e, gamma, selection, (flags & MOFB_FRONT_NONDOMINATED) != 0);
    mofb::capi::write_points(points_out, points_len, num_points_out, front.values, front.dim,
                             "points_out", "points_len");
    return MOFB_OK;
  });
}

}  // extern "C"
