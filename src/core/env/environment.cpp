#include "core/env/environment.h"

#include <atomic>
#include <cmath>
#include <limits>

#include "core/util/error.h"

namespace mofb::core {

namespace {

// low[i] <= high[i] and neither NaN (infinities are unbounded coordinates).
void check_box(const std::vector<double>& low, const std::vector<double>& high,
               const std::string& what) {
  for (std::size_t i = 0; i < low.size(); ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    require(!std::isnan(low[i]), ErrorKind::invalid_argument,
            "spec." + what + "_low" + at + " is NaN");
    require(!std::isnan(high[i]), ErrorKind::invalid_argument,
            "spec." + what + "_high" + at + " is NaN");
    require(low[i] <= high[i], ErrorKind::invalid_argument,
            "spec." + what + "_low" + at + " = " + std::to_string(low[i]) + " is above spec." +
                what + "_high" + at + " = " + std::to_string(high[i]));
  }
}

}  // namespace

void complete_spec(EnvSpec& spec) {
  require(spec.obs_dim >= 1, ErrorKind::invalid_argument, "spec.obs_dim must be >= 1");
  require(spec.num_actions >= 1, ErrorKind::invalid_argument, "spec.num_actions must be >= 1");
  require(spec.reward_dim >= 1, ErrorKind::invalid_argument, "spec.reward_dim must be >= 1");
  if (spec.name.empty()) spec.name = "custom";
  if (spec.objective_names.empty()) {
    for (std::size_t i = 0; i < spec.reward_dim; ++i) {
      spec.objective_names.push_back("objective_" + std::to_string(i));
    }
  }
  require(spec.objective_names.size() == spec.reward_dim, ErrorKind::out_of_range,
          "spec.objective_names must have reward_dim entries");
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (spec.obs_low.empty()) spec.obs_low.assign(spec.obs_dim, -inf);
  if (spec.obs_high.empty()) spec.obs_high.assign(spec.obs_dim, inf);
  if (spec.reward_low.empty()) spec.reward_low.assign(spec.reward_dim, -inf);
  if (spec.reward_high.empty()) spec.reward_high.assign(spec.reward_dim, inf);
  require(spec.obs_low.size() == spec.obs_dim && spec.obs_high.size() == spec.obs_dim &&
              spec.reward_low.size() == spec.reward_dim &&
              spec.reward_high.size() == spec.reward_dim,
          ErrorKind::internal, "environment bounds do not match its dimensions");
  check_box(spec.obs_low, spec.obs_high, "obs");
  check_box(spec.reward_low, spec.reward_high, "reward");
}

namespace {
std::atomic<std::uint64_t> next_serial{1};
}  // namespace

Environment::Environment(EnvSpec spec) : spec_(std::move(spec)), serial_(next_serial++) {
  complete_spec(spec_);
}

void Environment::reset(std::uint64_t seed, double* obs) {
  // A reset that fails leaves no episode running: the environment's state is unknown.
  state_ = State::ended;
  steps_ = 0;
  do_reset(seed, obs);
  check_finite(obs, spec_.obs_dim, "observation");
  state_ = State::running;
}

StepOutcome Environment::step(std::int64_t action, double* obs, double* reward) {
  // The hot path of every rollout: messages are built only when a check fails.
  require(state_ != State::fresh, ErrorKind::bad_state,
          [&] { return "environment '" + spec_.name + "': step before the first reset"; });
  require(state_ == State::running, ErrorKind::bad_state, [&] {
    return "environment '" + spec_.name + "': the episode has ended; call reset first";
  });
  require(action >= 0 && static_cast<std::uint64_t>(action) < spec_.num_actions,
          ErrorKind::out_of_range, [&] {
            return "action " + std::to_string(action) + " is out of range [0, " +
                   std::to_string(spec_.num_actions) + ") for environment '" + spec_.name + "'";
          });
  // A step that fails ends the episode: the environment's state is unknown.
  state_ = State::ended;
  StepOutcome outcome = do_step(static_cast<int>(action), obs, reward);
  check_finite(obs, spec_.obs_dim, "observation");
  check_finite(reward, spec_.reward_dim, "reward");
  ++steps_;
  if (spec_.max_steps != 0 && steps_ >= spec_.max_steps) outcome.truncated = true;
  if (!outcome.terminated && !outcome.truncated) state_ = State::running;
  return outcome;
}

PointSet Environment::reference_front(double) const {
  throw Error(ErrorKind::not_supported,
              "environment '" + spec_.name + "' has no known reference front");
}

void Environment::check_finite(const double* values, std::size_t n, const char* what) const {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      throw Error(ErrorKind::callback, "environment '" + spec_.name + "' produced a non-finite " +
                                           what + " value at index " + std::to_string(i));
    }
  }
}

}  // namespace mofb::core
