#include "core/fb/goal_reaching.h"

namespace mofb::core {

GoalOutcome reach_goal(const FbAgent& agent, Environment& env, const std::vector<double>& goal,
                       std::uint64_t max_steps) {
  const EnvSpec& spec = env.spec();
  std::vector<double> z(agent.z_dim());
  agent.embed(goal.data(), 1, z.data());
  GoalOutcome outcome;
  outcome.episode_return.assign(spec.reward_dim, 0.0);
  std::vector<double> obs(spec.obs_dim), reward(spec.reward_dim);
  env.reset(0, obs.data());
  while (outcome.steps < max_steps) {
    int action = 0;
    agent.greedy_actions(obs.data(), z.data(), 1, &action);
    const StepOutcome step = env.step(action, obs.data(), reward.data());
    ++outcome.steps;
    for (std::size_t j = 0; j < reward.size(); ++j) outcome.episode_return[j] += reward[j];
    if (obs == goal) {
      outcome.reached = true;
      break;
    }
    if (step.terminated || step.truncated) break;
  }
  outcome.final_obs = obs;
  return outcome;
}

}  // namespace mofb::core
