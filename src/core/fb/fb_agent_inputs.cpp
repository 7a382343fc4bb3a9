// FbAgent's checked entry points (fb_agent.h): the rules about argument values that the C API
// relies on, kept with the agent so that a C++ caller of the core gets the same checks.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/fb/fb_agent.h"
#include "core/util/error.h"

namespace mofb::core {

namespace {

void require_finite(const double* values, std::size_t n, const char* name) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      throw Error(ErrorKind::invalid_argument,
                  std::string(name) + "[" + std::to_string(i) + "] is not finite");
    }
  }
}

}  // namespace

void FbAgent::check_observations(const double* obs, std::size_t count, const char* name) const {
  encoder_.check(obs, count, name);
}

void FbAgent::check_latents(const double* z, std::size_t count, const char* name) const {
  require_finite(z, count * arch_.z_dim, name);
}

void FbAgent::add_transitions(const double* obs, const std::int32_t* actions,
                              const double* next_obs, const std::int32_t* terminals,
                              std::size_t count) {
  if (count == 0) return;
  for (std::size_t i = 0; i < count; ++i) {
    if (actions[i] < 0 || static_cast<std::size_t>(actions[i]) >= arch_.num_actions) {
      throw Error(ErrorKind::out_of_range,
                  "actions[" + std::to_string(i) + "] = " + std::to_string(actions[i]) +
                      " is out of range [0, " + std::to_string(arch_.num_actions) + ")");
    }
    if (terminals[i] != 0 && terminals[i] != 1) {
      throw Error(ErrorKind::invalid_argument,
                  "terminals[" + std::to_string(i) + "] must be 0 or 1");
    }
  }
  // Every check before the first transition is stored: a refused call adds nothing.
  check_observations(obs, count, "obs");
  check_observations(next_obs, count, "next_obs");
  require(buffer_.reward_dim() == 0, ErrorKind::bad_state,
          "this agent stores reward vectors (it was created for an environment with " +
              std::to_string(buffer_.reward_dim()) +
              " objectives), so reward-free transitions cannot be added; create it for spaces "
              "(mofb_agent_create_for_spaces) for a reward-free dataset");
  const std::size_t d = arch_.obs_dim;
  // A dataset comes without episode boundaries: a transition continues the one stored just
  // before it when that one did not end and led exactly to its observation (hindsight goals
  // follow these links).
  for (std::size_t i = 0; i < count; ++i) {
    buffer_.add(obs + i * d, actions[i], next_obs + i * d,
                terminals[i] != 0 ? EpisodeEnd::terminal : EpisodeEnd::none, nullptr,
                buffer_.continued_by(obs + i * d));
  }
}

void FbAgent::reward_latent_for_weights(const double* weights, double* z_out) const {
  const std::size_t reward_dim = buffer_.reward_dim();
  require(reward_dim != 0, ErrorKind::bad_state,
          "the agent's transitions carry no reward vectors (reward-free dataset); "
          "use mofb_agent_reward_latent_fn");
  require_finite(weights, reward_dim, "weights");
  require(std::any_of(weights, weights + reward_dim, [](double w) { return w != 0.0; }),
          ErrorKind::invalid_argument,
          "weights are all zero: the reward is zero everywhere and has no latent");
  std::vector<double> rewards(buffer_.size());
  for (std::size_t i = 0; i < rewards.size(); ++i) {
    const double* r = buffer_.reward(i);
    double total = 0.0;
    for (std::size_t j = 0; j < reward_dim; ++j) total += weights[j] * r[j];
    rewards[i] = total;
  }
  reward_latent(rewards.data(), z_out);
}

}  // namespace mofb::core
