#include "core/env/batch.h"

#include <algorithm>
#include <string>
#include <utility>

#include "core/util/error.h"

namespace mofb::core {

void check_batch(const std::vector<Environment*>& envs) {
  require(!envs.empty(), ErrorKind::out_of_range, "the batch is empty");
  const EnvSpec& first = envs[0]->spec();
  for (std::size_t i = 1; i < envs.size(); ++i) {
    const EnvSpec& other = envs[i]->spec();
    if (other.obs_dim != first.obs_dim || other.reward_dim != first.reward_dim ||
        other.num_actions != first.num_actions || other.action_dim != first.action_dim) {
      throw Error(ErrorKind::invalid_argument,
                  "envs[" + std::to_string(i) + "] has different dimensions from envs[0]");
    }
  }
  std::vector<std::pair<const Environment*, std::size_t>> sorted(envs.size());
  for (std::size_t i = 0; i < envs.size(); ++i) sorted[i] = {envs[i], i};
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 1; k < sorted.size(); ++k) {
    if (sorted[k].first == sorted[k - 1].first) {
      const std::size_t i = std::max(sorted[k].second, sorted[k - 1].second);
      const std::size_t j = std::min(sorted[k].second, sorted[k - 1].second);
      throw Error(ErrorKind::invalid_argument,
                  "envs[" + std::to_string(i) + "] repeats envs[" + std::to_string(j) + "]");
    }
  }
}

void reset_batch(const std::vector<Environment*>& envs, std::uint64_t seed, double* obs) {
  check_batch(envs);
  std::vector<std::uint64_t> seeds(envs.size());
  for (std::size_t i = 0; i < envs.size(); ++i) seeds[i] = seed + i;
  Environment::reset_many(envs.data(), envs.size(), seeds.data(), obs);
}

namespace {

// The batch's action kind is `continuous`, and every environment has a running episode.
void check_steppable(const std::vector<Environment*>& envs, bool continuous) {
  const EnvSpec& spec = envs[0]->spec();
  if (spec.continuous_actions() != continuous) {
    throw Error(ErrorKind::invalid_argument,
                "envs[0] ('" + spec.name + "') has " +
                    (continuous ? "discrete actions: step the batch with action indices"
                                : "continuous actions: step the batch with action vectors"));
  }
  for (std::size_t i = 0; i < envs.size(); ++i) {
    if (!envs[i]->episode_running()) {
      throw Error(ErrorKind::bad_state,
                  "envs[" + std::to_string(i) + "] has no running episode; reset it first");
    }
  }
}

}  // namespace

void step_batch(const std::vector<Environment*>& envs, const std::int32_t* actions, double* obs,
                double* rewards, std::vector<StepOutcome>& outcomes) {
  check_batch(envs);
  check_steppable(envs, false);
  const EnvSpec& spec = envs[0]->spec();
  for (std::size_t i = 0; i < envs.size(); ++i) {
    if (actions[i] < 0 || static_cast<std::size_t>(actions[i]) >= spec.num_actions) {
      throw Error(ErrorKind::out_of_range,
                  "actions[" + std::to_string(i) + "] = " + std::to_string(actions[i]) +
                      " is out of range [0, " + std::to_string(spec.num_actions) + ")");
    }
  }
  outcomes.resize(envs.size());
  Environment::step_many(envs.data(), envs.size(), actions, obs, rewards, outcomes.data());
}

void step_batch_continuous(const std::vector<Environment*>& envs, const double* actions,
                           double* obs, double* rewards, std::vector<StepOutcome>& outcomes) {
  check_batch(envs);
  check_steppable(envs, true);
  const std::size_t action_dim = envs[0]->spec().action_dim;
  for (std::size_t i = 0; i < envs.size(); ++i) {
    envs[i]->check_continuous_action(actions + i * action_dim, "actions", i * action_dim);
  }
  outcomes.resize(envs.size());
  Environment::step_many_continuous(envs.data(), envs.size(), actions, obs, rewards,
                                    outcomes.data());
}

}  // namespace mofb::core
