// User-defined environments: a core Environment whose dynamics are C callbacks.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "capi/env_handle.h"
#include "capi/marshal.h"

namespace {

using mofb::core::Error;
using mofb::core::ErrorKind;

constexpr std::size_t kCallbacksSize10 = mofb::capi::abi10::kEnvCallbacks;
constexpr std::size_t kEnvSpecSize10 = mofb::capi::abi10::kEnvSpec;

// Owns one user_data pointer and calls the user's destroy exactly once.
class UserData {
 public:
  UserData(void* data, void (*destroy)(void*)) : data_(data), destroy_(destroy) {}
  ~UserData() {
    if (destroy_ != nullptr) destroy_(data_);
  }
  UserData(const UserData&) = delete;
  UserData& operator=(const UserData&) = delete;
  void* get() const { return data_; }

 private:
  void* data_;
  void (*destroy_)(void*);
};

class CallbackEnvironment final : public mofb::core::Environment {
 public:
  CallbackEnvironment(mofb::core::EnvSpec spec, const mofb_env_callbacks& callbacks,
                      std::unique_ptr<UserData> user_data)
      : Environment(std::move(spec)), callbacks_(callbacks), user_data_(std::move(user_data)) {}

  std::unique_ptr<Environment> clone() const override {
    if (callbacks_.clone == nullptr) {
      throw Error(ErrorKind::not_supported,
                  "environment '" + spec().name + "' cannot be cloned: it has no clone callback");
    }
    void* copy = nullptr;
    const std::uint64_t errors_before = mofb::capi::error_count();
    const int code = callbacks_.clone(user_data_->get(), &copy);
    // Own the copy before anything else can fail, so that destroy runs exactly once.
    auto copy_owner = std::make_unique<UserData>(copy, code == 0 ? callbacks_.destroy : nullptr);
    check(code, "clone", errors_before);
    return std::make_unique<CallbackEnvironment>(spec(), callbacks_, std::move(copy_owner));
  }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override {
    const std::uint64_t errors_before = mofb::capi::error_count();
    check(callbacks_.reset(user_data_->get(), seed, obs, spec().obs_dim), "reset", errors_before);
    check_bounds(obs, spec().obs_low, spec().obs_high, "reset", "observation");
  }

  mofb::core::StepOutcome do_step(int action, double* obs, double* reward) override {
    return call_step("step", obs, reward, [&](int32_t* terminated, int32_t* truncated) {
      return callbacks_.step(user_data_->get(), action, obs, spec().obs_dim, reward,
                             spec().reward_dim, terminated, truncated);
    });
  }

  mofb::core::StepOutcome do_step_continuous(const double* action, double* obs,
                                             double* reward) override {
    return call_step("step_continuous", obs, reward, [&](int32_t* terminated, int32_t* truncated) {
      return callbacks_.step_continuous(user_data_->get(), action, spec().action_dim, obs,
                                        spec().obs_dim, reward, spec().reward_dim, terminated,
                                        truncated);
    });
  }

 public:
  void outcome_features(double* features) const override {
    const std::size_t n = spec().feature_dim;
    if (n == 0) return;
    const std::uint64_t errors_before = mofb::capi::error_count();
    check(callbacks_.outcome_features(user_data_->get(), features, n), "outcome_features",
          errors_before);
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(features[i])) continue;
      throw Error(ErrorKind::callback, "callback 'outcome_features' of environment '" +
                                           spec().name + "' returned features[" +
                                           std::to_string(i) +
                                           "] = " + mofb::core::format_number(features[i]));
    }
  }

 private:
  // A non-zero code fails the call, with the callback's own message if it recorded one
  // (mofb_error_set) since errors_before was read.
  void check(int code, const char* callback, std::uint64_t errors_before) const {
    if (code == 0) return;
    throw Error(ErrorKind::callback, "callback '" + std::string(callback) + "' of environment '" +
                                         spec().name + "' failed with code " +
                                         std::to_string(code) +
                                         mofb::capi::callback_message(errors_before));
  }

  // What a callback returned must lie in the declared box (an unbounded coordinate is
  // -inf..+inf, which only NaN leaves; the core reports non-finite values itself).
  void check_bounds(const double* values, const std::vector<double>& low,
                    const std::vector<double>& high, const char* callback, const char* what) const {
    for (std::size_t i = 0; i < low.size(); ++i) {
      if (values[i] >= low[i] && values[i] <= high[i]) continue;
      if (std::isnan(values[i])) continue;
      throw Error(ErrorKind::callback,
                  "callback '" + std::string(callback) + "' of environment '" + spec().name +
                      "' returned " + what + "[" + std::to_string(i) +
                      "] = " + mofb::core::format_number(values[i]) +
                      ", outside its declared bounds [" + mofb::core::format_number(low[i]) + ", " +
                      mofb::core::format_number(high[i]) + "]");
    }
  }

  // Copies batch when they share the batched callbacks (clones of one environment do).
  bool batches_with(const Environment& other) const override {
    const auto* peer = dynamic_cast<const CallbackEnvironment*>(&other);
    return peer != nullptr &&
           (callbacks_.step_batch != nullptr || callbacks_.reset_batch != nullptr ||
            callbacks_.step_batch_continuous != nullptr) &&
           peer->callbacks_.step_batch == callbacks_.step_batch &&
           peer->callbacks_.reset_batch == callbacks_.reset_batch &&
           peer->callbacks_.step_batch_continuous == callbacks_.step_batch_continuous;
  }

  void do_reset_many(Environment* const* envs, std::size_t n, const std::uint64_t* seeds,
                     double* obs) override {
    if (callbacks_.reset_batch == nullptr) return Environment::do_reset_many(envs, n, seeds, obs);
    const std::size_t obs_dim = spec().obs_dim;
    gather_user_data(envs, n);
    const std::uint64_t errors_before = mofb::capi::error_count();
    check(callbacks_.reset_batch(batch_user_data_.data(), n, seeds, obs, n * obs_dim),
          "reset_batch", errors_before);
    for (std::size_t i = 0; i < n; ++i) {
      check_bounds(obs + i * obs_dim, spec().obs_low, spec().obs_high, "reset_batch",
                   "observation");
    }
  }

  void do_step_many(Environment* const* envs, std::size_t n, const std::int32_t* actions,
                    double* obs, double* rewards, mofb::core::StepOutcome* outcomes) override {
    if (callbacks_.step_batch == nullptr) {
      return Environment::do_step_many(envs, n, actions, obs, rewards, outcomes);
    }
    call_step_batch("step_batch", envs, n, obs, rewards, outcomes,
                    [&](int32_t* terminated, int32_t* truncated) {
                      return callbacks_.step_batch(batch_user_data_.data(), n, actions, obs,
                                                   n * spec().obs_dim, rewards,
                                                   n * spec().reward_dim, terminated, truncated);
                    });
  }

  void do_step_many_continuous(Environment* const* envs, std::size_t n, const double* actions,
                               double* obs, double* rewards,
                               mofb::core::StepOutcome* outcomes) override {
    if (callbacks_.step_batch_continuous == nullptr) {
      return Environment::do_step_many_continuous(envs, n, actions, obs, rewards, outcomes);
    }
    call_step_batch("step_batch_continuous", envs, n, obs, rewards, outcomes,
                    [&](int32_t* terminated, int32_t* truncated) {
                      return callbacks_.step_batch_continuous(
                          batch_user_data_.data(), n, actions, n * spec().action_dim, obs,
                          n * spec().obs_dim, rewards, n * spec().reward_dim, terminated,
                          truncated);
                    });
  }

  // One step callback: the reward pre-set to zero (a step that pays only some objectives may
  // write only those), then its code, bounds and flags checked.
  template <typename Call>
  mofb::core::StepOutcome call_step(const char* callback, double* obs, double* reward,
                                    const Call& call) const {
    int32_t terminated = 0, truncated = 0;
    std::fill(reward, reward + spec().reward_dim, 0.0);
    const std::uint64_t errors_before = mofb::capi::error_count();
    check(call(&terminated, &truncated), callback, errors_before);
    check_bounds(obs, spec().obs_low, spec().obs_high, callback, "observation");
    check_bounds(reward, spec().reward_low, spec().reward_high, callback, "reward");
    mofb::core::StepOutcome outcome;
    outcome.terminated = terminated != 0;
    outcome.truncated = truncated != 0;
    return outcome;
  }

  // One batched step callback for the copies envs[0..n): every row checked as a single step's.
  template <typename Call>
  void call_step_batch(const char* callback, Environment* const* envs, std::size_t n,
                       const double* obs, double* rewards, mofb::core::StepOutcome* outcomes,
                       const Call& call) {
    const std::size_t obs_dim = spec().obs_dim, reward_dim = spec().reward_dim;
    gather_user_data(envs, n);
    std::fill(rewards, rewards + n * reward_dim, 0.0);
    batch_flags_.assign(2 * n, 0);
    const std::uint64_t errors_before = mofb::capi::error_count();
    check(call(batch_flags_.data(), batch_flags_.data() + n), callback, errors_before);
    for (std::size_t i = 0; i < n; ++i) {
      check_bounds(obs + i * obs_dim, spec().obs_low, spec().obs_high, callback, "observation");
      check_bounds(rewards + i * reward_dim, spec().reward_low, spec().reward_high, callback,
                   "reward");
      outcomes[i].terminated = batch_flags_[i] != 0;
      outcomes[i].truncated = batch_flags_[n + i] != 0;
    }
  }

  void gather_user_data(Environment* const* envs, std::size_t n) {
    batch_user_data_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      batch_user_data_[i] = static_cast<CallbackEnvironment*>(envs[i])->user_data_->get();
    }
  }

  mofb_env_callbacks callbacks_;
  std::unique_ptr<UserData> user_data_;
  // Scratch of the batched calls made through this environment (one thread at a time).
  std::vector<void*> batch_user_data_;
  std::vector<std::int32_t> batch_flags_;
};

// Copies a declared pair of bound arrays (both or neither) of `dim` values into low / high,
// which stay empty (unbounded) when neither is given.
void read_bounds(const double* low_in, const double* high_in, std::size_t dim, const char* low_name,
                 const char* high_name, std::vector<double>& low, std::vector<double>& high) {
  using mofb::capi::fail;
  if (low_in == nullptr && high_in == nullptr) return;
  if (low_in == nullptr || high_in == nullptr) {
    fail(MOFB_EINVAL, std::string("spec->") + (low_in == nullptr ? low_name : high_name) +
                          " is NULL but spec->" + (low_in == nullptr ? high_name : low_name) +
                          " is set: declare both bounds or neither");
  }
  low.assign(low_in, low_in + dim);  // their values are the core's to check (complete_spec)
  high.assign(high_in, high_in + dim);
}

// The step callbacks of the spec's kind of action: step (and optionally step_batch) for
// discrete actions, step_continuous (and optionally step_batch_continuous) for continuous ones.
void check_step_callbacks(const mofb_env_spec& spec, const mofb_env_callbacks& table) {
  using mofb::capi::fail;
  if (spec.action_dim == 0) {
    if (table.step_continuous != nullptr || table.step_batch_continuous != nullptr) {
      fail(MOFB_EINVAL,
           std::string("callbacks->") +
               (table.step_continuous != nullptr ? "step_continuous" : "step_batch_continuous") +
               " is set but spec->action_dim is 0 (discrete actions)");
    }
    if (table.step == nullptr) fail(MOFB_EINVAL, "callbacks->step is NULL");
    return;
  }
  if (table.step_continuous == nullptr) {
    fail(MOFB_EINVAL, "callbacks->step_continuous is NULL but spec->action_dim is " +
                          std::to_string(spec.action_dim) + " (continuous actions)");
  }
  if (table.step != nullptr || table.step_batch != nullptr) {
    fail(MOFB_EINVAL, std::string("callbacks->") + (table.step != nullptr ? "step" : "step_batch") +
                          " is set but spec->action_dim is " + std::to_string(spec.action_dim) +
                          " (continuous actions take step_continuous)");
  }
}

// The spec's sizes: each at least 1 where it must be, none absurdly large.
void check_spec_sizes(const mofb_env_spec& spec) {
  using mofb::capi::fail;
  if (spec.obs_dim == 0) fail(MOFB_EINVAL, "spec->obs_dim must be >= 1");
  if (spec.num_actions == 0 && spec.action_dim == 0) {
    fail(MOFB_EINVAL,
         "spec->num_actions must be >= 1 (or spec->action_dim >= 1 for continuous actions)");
  }
  if (spec.reward_dim == 0) fail(MOFB_EINVAL, "spec->reward_dim must be >= 1");
  // Far beyond any real environment, and low enough that buffers of these sizes can always be
  // allocated: an absurd spec fails here instead of exhausting memory later.
  constexpr std::uint32_t kMaxObsDim = 1u << 20, kMaxActions = 1u << 20, kMaxObjectives = 1024;
  constexpr std::uint32_t kMaxActionDim = 4096;
  const auto require_at_most = [](std::uint32_t value, std::uint32_t limit, const char* name) {
    if (value > limit) {
      fail(MOFB_ERANGE, std::string(name) + " is " + std::to_string(value) + ", above the limit " +
                            std::to_string(limit));
    }
  };
  require_at_most(spec.obs_dim, kMaxObsDim, "spec->obs_dim");
  require_at_most(spec.num_actions, kMaxActions, "spec->num_actions");
  require_at_most(spec.reward_dim, kMaxObjectives, "spec->reward_dim");
  require_at_most(spec.action_dim, kMaxActionDim, "spec->action_dim");
  require_at_most(spec.feature_dim, kMaxActionDim, "spec->feature_dim");
}

// Copies `count` names (spec->`field`, which may be NULL for none) into `out`.
void read_names(const char* const* names, std::uint32_t count, const char* field,
                std::vector<std::string>& out) {
  if (names == nullptr) return;
  for (uint32_t i = 0; i < count; ++i) {
    if (names[i] == nullptr) {
      mofb::capi::fail(MOFB_EINVAL,
                       std::string("spec->") + field + "[" + std::to_string(i) + "] is NULL");
    }
    out.emplace_back(names[i]);
  }
}

// The action bounds: both for continuous actions, none for discrete ones.
void read_action_bounds(const mofb_env_spec& spec, mofb::core::EnvSpec& out) {
  using mofb::capi::fail;
  if (spec.action_dim == 0 && (spec.action_low != nullptr || spec.action_high != nullptr)) {
    fail(MOFB_EINVAL, std::string("spec->") +
                          (spec.action_low != nullptr ? "action_low" : "action_high") +
                          " is set but spec->action_dim is 0 (discrete actions have no bounds)");
  }
  if (spec.action_dim != 0 && (spec.action_low == nullptr || spec.action_high == nullptr)) {
    fail(MOFB_EINVAL, std::string("spec->") +
                          (spec.action_low == nullptr ? "action_low" : "action_high") +
                          " is NULL: continuous actions need both bounds");
  }
  read_bounds(spec.action_low, spec.action_high, spec.action_dim, "action_low", "action_high",
              out.action_low, out.action_high);
}

mofb::core::EnvSpec core_spec(const mofb_env_spec& spec) {
  check_spec_sizes(spec);
  mofb::core::EnvSpec out;
  out.name = spec.name != nullptr ? spec.name : "custom";
  out.obs_dim = spec.obs_dim;
  out.num_actions = spec.num_actions;
  out.reward_dim = spec.reward_dim;
  out.max_steps = spec.max_steps;
  read_names(spec.objective_names, spec.reward_dim, "objective_names", out.objective_names);
  read_bounds(spec.obs_low, spec.obs_high, spec.obs_dim, "obs_low", "obs_high", out.obs_low,
              out.obs_high);
  read_bounds(spec.reward_low, spec.reward_high, spec.reward_dim, "reward_low", "reward_high",
              out.reward_low, out.reward_high);
  out.action_dim = spec.action_dim;
  read_action_bounds(spec, out);
  out.feature_dim = spec.feature_dim;
  read_names(spec.feature_names, spec.feature_dim, "feature_names", out.feature_names);
  return out;
}

}  // namespace

extern "C" {

mofb_status mofb_env_callbacks_init(mofb_env_callbacks* callbacks, size_t struct_size) {
  return mofb::capi::guarded(__func__, [&] {
    // Static storage zero-fills the padding, so callers get byte-identical structs.
    static const mofb_env_callbacks defaults = MOFB_ENV_CALLBACKS_INIT;
    mofb::capi::init_versioned(callbacks, struct_size, defaults, kCallbacksSize10, "callbacks");
    return MOFB_OK;
  });
}

mofb_status mofb_env_create_custom(mofb_env** out, const mofb_env_spec* spec,
                                   const mofb_env_callbacks* callbacks, void* user_data) {
  // Take ownership of user_data first: whatever fails below, destroy runs exactly once.
  void (*destroy)(void*) = nullptr;
  if (callbacks != nullptr && mofb::capi::readable_struct_size<mofb_env_callbacks>(
                                  callbacks->struct_size, kCallbacksSize10)) {
    destroy = callbacks->destroy;
  }
  std::unique_ptr<UserData> owner;
  const mofb_status status = mofb::capi::guarded(__func__, [&] {
    owner = std::make_unique<UserData>(user_data, destroy);
    return MOFB_OK;
  });
  if (status != MOFB_OK) {
    if (destroy != nullptr) destroy(user_data);
    if (out != nullptr) *out = nullptr;
    return status;
  }
  return mofb::capi::guarded(__func__, [&] {
    using mofb::capi::fail;
    mofb::capi::require_arg(out, "out");
    *out = nullptr;
    mofb::capi::require_arg(spec, "spec");
    mofb::capi::require_arg(callbacks, "callbacks");
    mofb_env_spec spec_copy = MOFB_ENV_SPEC_INIT;
    mofb::capi::read_versioned(spec_copy, spec, kEnvSpecSize10, "spec");
    mofb_env_callbacks table = MOFB_ENV_CALLBACKS_INIT;
    mofb::capi::read_versioned(table, callbacks, kCallbacksSize10, "callbacks");
    if (table.reset == nullptr) fail(MOFB_EINVAL, "callbacks->reset is NULL");
    check_step_callbacks(spec_copy, table);
    if ((spec_copy.feature_dim != 0) != (table.outcome_features != nullptr)) {
      fail(MOFB_EINVAL, spec_copy.feature_dim != 0
                            ? "callbacks->outcome_features is NULL but spec->feature_dim is " +
                                  std::to_string(spec_copy.feature_dim)
                            : std::string("callbacks->outcome_features is set but "
                                          "spec->feature_dim is 0"));
    }
    auto environment =
        std::make_unique<CallbackEnvironment>(core_spec(spec_copy), table, std::move(owner));
    mofb::capi::publish_env(out, std::move(environment));
    return MOFB_OK;
  });
}

}  // extern "C"
