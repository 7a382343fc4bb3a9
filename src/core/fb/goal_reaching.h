// Goal reaching with the goal latent z = B(g): the check that an FB agent's policy family
// contains the policies a Pareto front needs (on DST, the shortest path to each treasure).
#pragma once

#include <cstdint>
#include <vector>

#include "core/env/environment.h"
#include "core/fb/fb_agent.h"

namespace mofb::core {

struct GoalOutcome {
  bool reached = false;     // the episode visited the goal observation
  std::uint64_t steps = 0;  // steps until the goal was reached, or until the episode ended
  std::vector<double> final_obs;
  std::vector<double> episode_return;  // undiscounted vector return up to that point
};

// Runs the greedy policy of z = B(goal) from a reset of `env` (seed 0) until it reaches the
// goal observation, the episode ends, or max_steps pass.
GoalOutcome reach_goal(const FbAgent& agent, Environment& env, const std::vector<double>& goal,
                       std::uint64_t max_steps);

}  // namespace mofb::core
