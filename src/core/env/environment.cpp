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
            "spec." + what + "_low" + at + " = " + format_number(low[i]) + " is above spec." +
                what + "_high" + at + " = " + format_number(high[i]));
  }
}

// The action space: discrete (num_actions >= 1) or continuous (action_dim >= 1 with a finite
// box: an actor maps its tanh output onto it), never both.
void check_action_space(const EnvSpec& spec) {
  if (!spec.continuous_actions()) {
    require(spec.num_actions >= 1, ErrorKind::invalid_argument,
            "spec.num_actions must be >= 1 (or spec.action_dim >= 1 for continuous actions)");
    require(spec.action_low.empty() && spec.action_high.empty(), ErrorKind::invalid_argument,
            "spec.action_low / action_high are set but spec.action_dim is 0");
    return;
  }
  require(spec.num_actions == 0, ErrorKind::invalid_argument, [&] {
    return "spec declares both num_actions (" + std::to_string(spec.num_actions) +
           ") and action_dim (" + std::to_string(spec.action_dim) +
           "): an environment's actions are discrete or continuous";
  });
  require(spec.action_low.size() == spec.action_dim && spec.action_high.size() == spec.action_dim,
          ErrorKind::invalid_argument, [&] {
            return "spec.action_low and action_high must hold action_dim = " +
                   std::to_string(spec.action_dim) + " values each";
          });
  for (std::size_t i = 0; i < spec.action_dim; ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    require(std::isfinite(spec.action_low[i]) && std::isfinite(spec.action_high[i]),
            ErrorKind::invalid_argument,
            "spec.action_low" + at + " and spec.action_high" + at +
                " must be finite (continuous actions need a box)");
  }
  check_box(spec.action_low, spec.action_high, "action");
}

}  // namespace

void complete_spec(EnvSpec& spec) {
  require(spec.obs_dim >= 1, ErrorKind::invalid_argument, "spec.obs_dim must be >= 1");
  check_action_space(spec);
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
  for (std::size_t i = spec.feature_names.size(); i < spec.feature_dim; ++i) {
    spec.feature_names.push_back("feature_" + std::to_string(i));
  }
  require(spec.feature_names.size() == spec.feature_dim, ErrorKind::out_of_range,
          "spec.feature_names must have feature_dim entries");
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
  finish_reset(obs);
}

void Environment::finish_reset(const double* obs) {
  check_finite(obs, spec_.obs_dim, "observation");
  state_ = State::running;
}

StepOutcome Environment::step(std::int64_t action, double* obs, double* reward) {
  check_can_step(action);
  // A step that fails ends the episode: the environment's state is unknown.
  state_ = State::ended;
  StepOutcome outcome = do_step(static_cast<int>(action), obs, reward);
  finish_step(obs, reward, outcome);
  return outcome;
}

StepOutcome Environment::step_continuous(const double* action, double* obs, double* reward) {
  check_can_step_continuous(action);
  state_ = State::ended;
  StepOutcome outcome = do_step_continuous(action, obs, reward);
  finish_step(obs, reward, outcome);
  return outcome;
}

bool Environment::one_batch(Environment* const* envs, std::size_t n) {
  if (n < 2) return false;
  for (std::size_t i = 1; i < n; ++i) {
    if (!envs[0]->batches_with(*envs[i])) return false;
  }
  return true;
}

void Environment::reset_many(Environment* const* envs, std::size_t n, const std::uint64_t* seeds,
                             double* obs) {
  if (n == 0) return;
  const std::size_t obs_dim = envs[0]->spec_.obs_dim;
  if (!one_batch(envs, n)) {
    // One by one, in order: a failure leaves the earlier ones reset, the later ones untouched.
    for (std::size_t i = 0; i < n; ++i) envs[i]->reset(seeds[i], obs + i * obs_dim);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    envs[i]->state_ = State::ended;
    envs[i]->steps_ = 0;
  }
  envs[0]->do_reset_many(envs, n, seeds, obs);
  for (std::size_t i = 0; i < n; ++i) envs[i]->finish_reset(obs + i * obs_dim);
}

void Environment::step_many(Environment* const* envs, std::size_t n, const std::int32_t* actions,
                            double* obs, double* rewards, StepOutcome* outcomes) {
  if (n == 0) return;
  const std::size_t obs_dim = envs[0]->spec_.obs_dim, reward_dim = envs[0]->spec_.reward_dim;
  if (!one_batch(envs, n)) {
    // One by one, in order: a failure leaves the earlier ones stepped, the later ones as they
    // were.
    for (std::size_t i = 0; i < n; ++i) {
      outcomes[i] = envs[i]->step(actions[i], obs + i * obs_dim, rewards + i * reward_dim);
    }
    return;
  }
  // One call steps them all, so a failure ends every one of their episodes.
  for (std::size_t i = 0; i < n; ++i) envs[i]->check_can_step(actions[i]);
  for (std::size_t i = 0; i < n; ++i) envs[i]->state_ = State::ended;
  envs[0]->do_step_many(envs, n, actions, obs, rewards, outcomes);
  for (std::size_t i = 0; i < n; ++i) {
    envs[i]->finish_step(obs + i * obs_dim, rewards + i * reward_dim, outcomes[i]);
  }
}

void Environment::step_many_continuous(Environment* const* envs, std::size_t n,
                                       const double* actions, double* obs, double* rewards,
                                       StepOutcome* outcomes) {
  if (n == 0) return;
  const EnvSpec& spec = envs[0]->spec_;
  const std::size_t obs_dim = spec.obs_dim, reward_dim = spec.reward_dim;
  const std::size_t action_dim = spec.action_dim;
  if (!one_batch(envs, n)) {
    for (std::size_t i = 0; i < n; ++i) {
      outcomes[i] = envs[i]->step_continuous(actions + i * action_dim, obs + i * obs_dim,
                                             rewards + i * reward_dim);
    }
    return;
  }
  for (std::size_t i = 0; i < n; ++i) envs[i]->check_can_step_continuous(actions + i * action_dim);
  for (std::size_t i = 0; i < n; ++i) envs[i]->state_ = State::ended;
  envs[0]->do_step_many_continuous(envs, n, actions, obs, rewards, outcomes);
  for (std::size_t i = 0; i < n; ++i) {
    envs[i]->finish_step(obs + i * obs_dim, rewards + i * reward_dim, outcomes[i]);
  }
}

bool Environment::batches_with(const Environment&) const { return false; }

StepOutcome Environment::do_step(int, double*, double*) {
  throw Error(ErrorKind::internal, "environment '" + spec_.name + "' has no discrete dynamics");
}

void Environment::outcome_features(double*) const {
  require(spec_.feature_dim == 0, ErrorKind::internal, [&] {
    return "environment '" + spec_.name + "' declares features but does not report them";
  });
}

StepOutcome Environment::do_step_continuous(const double*, double*, double*) {
  throw Error(ErrorKind::internal, "environment '" + spec_.name + "' has no continuous dynamics");
}

void Environment::do_step_many_continuous(Environment* const* envs, std::size_t n,
                                          const double* actions, double* obs, double* rewards,
                                          StepOutcome* outcomes) {
  for (std::size_t i = 0; i < n; ++i) {
    outcomes[i] = envs[i]->do_step_continuous(
        actions + i * spec_.action_dim, obs + i * spec_.obs_dim, rewards + i * spec_.reward_dim);
  }
}

void Environment::do_reset_many(Environment* const* envs, std::size_t n, const std::uint64_t* seeds,
                                double* obs) {
  for (std::size_t i = 0; i < n; ++i) envs[i]->do_reset(seeds[i], obs + i * spec_.obs_dim);
}

void Environment::do_step_many(Environment* const* envs, std::size_t n, const std::int32_t* actions,
                               double* obs, double* rewards, StepOutcome* outcomes) {
  for (std::size_t i = 0; i < n; ++i) {
    outcomes[i] =
        envs[i]->do_step(actions[i], obs + i * spec_.obs_dim, rewards + i * spec_.reward_dim);
  }
}

void Environment::check_running() const {
  // The hot path of every rollout: messages are built only when a check fails.
  require(state_ != State::fresh, ErrorKind::bad_state,
          [&] { return "environment '" + spec_.name + "': step before the first reset"; });
  require(state_ == State::running, ErrorKind::bad_state, [&] {
    return "environment '" + spec_.name + "': the episode has ended; call reset first";
  });
}

void Environment::check_can_step(std::int64_t action) const {
  require(!spec_.continuous_actions(), ErrorKind::invalid_argument, [&] {
    return "environment '" + spec_.name + "' has continuous actions (action_dim " +
           std::to_string(spec_.action_dim) + "): step it with a vector of that many values";
  });
  check_running();
  require(action >= 0 && static_cast<std::uint64_t>(action) < spec_.num_actions,
          ErrorKind::out_of_range, [&] {
            return "action " + std::to_string(action) + " is out of range [0, " +
                   std::to_string(spec_.num_actions) + ") for environment '" + spec_.name + "'";
          });
}

void Environment::check_can_step_continuous(const double* action) const {
  require(spec_.continuous_actions(), ErrorKind::invalid_argument, [&] {
    return "environment '" + spec_.name + "' has discrete actions (" +
           std::to_string(spec_.num_actions) + "): step it with an action index";
  });
  check_running();
  check_continuous_action(action, "action");
}

void Environment::check_continuous_action(const double* action, const char* action_name,
                                          std::size_t first) const {
  for (std::size_t j = 0; j < spec_.action_dim; ++j) {
    if (action[j] >= spec_.action_low[j] && action[j] <= spec_.action_high[j]) continue;
    if (!std::isfinite(action[j])) {
      throw Error(ErrorKind::invalid_argument,
                  std::string(action_name) + "[" + std::to_string(first + j) + "] is " +
                      format_number(action[j]) + ", not a finite number");
    }
    throw Error(ErrorKind::out_of_range,
                std::string(action_name) + "[" + std::to_string(first + j) +
                    "] = " + format_number(action[j]) + " is outside [" +
                    format_number(spec_.action_low[j]) + ", " +
                    format_number(spec_.action_high[j]) + "] for environment '" + spec_.name + "'");
  }
}

void Environment::finish_step(const double* obs, const double* reward, StepOutcome& outcome) {
  check_finite(obs, spec_.obs_dim, "observation");
  check_finite(reward, spec_.reward_dim, "reward");
  ++steps_;
  if (spec_.max_steps != 0 && steps_ >= spec_.max_steps) outcome.truncated = true;
  if (!outcome.terminated && !outcome.truncated) state_ = State::running;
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
