// Where a Forward-Backward agent departs from the exact answer, on an environment small
// enough to solve exactly (analysis/tabular_model.h).
//
// For each goal state g the agent's goal latent z_g = B(g) induces the greedy policy
// pi_g(s) = argmax_a F(s, a, z_g)^T z_g. Three exact quantities judge it:
//   - M^{pi_g}(s, a, g), the successor measure of the policy the agent actually follows;
//   - Mstar(s, a, g) = max_pi M^pi(s, a, g), the optimal goal-reaching measure;
//   - the optimal policy for the agent's implied reward r(s') = B(s')^T Sigma^+ z_g, with
//     Sigma = E_rho[B B^T]: if even exact planning with it does not reach g by the shortest
//     path, B is at fault (its goal is blurred into the neighbours), not F.
// The learned goal-slice measure is F(s, a, z_g)^T B(g) rho(g), with rho the training
// distribution of next states. At the FB fixed point it equals M^{pi_g}(s, a, g).
#pragma once

#include <cstddef>
#include <vector>

#include "core/analysis/tabular_model.h"
#include "core/fb/fb_agent.h"

namespace mofb::core {

struct GoalDiagnosis {
  std::size_t goal = 0;            // state index in the model
  int distance = -1;               // fewest steps from the start (-1: unreachable)
  double rho = 0;                  // training probability of g as a next state
  int steps = -1;                  // steps pi_g takes from the start to g (-1: never reaches it)
  bool shortest = false;           // pi_g reaches g from the start in `distance` steps
  bool planning_shortest = false;  // exact planning with the implied reward does
  double bleed = 0;                // max over states n one step from g of cos(B(n), B(g))
  double policy_accuracy = 0;      // share of states that can reach g where pi_g is optimal for g
  // At the start state and the optimal first action: the learned measure of g, the exact
  // measure of the agent's own policy, and the optimal one.
  double start_learned = 0, start_exact = 0, start_optimal = 0;
};

// Aggregated over every (state, goal) pair at one shortest distance.
struct DistanceDiagnosis {
  int distance = 0;
  std::size_t pairs = 0;
  double policy_accuracy = 0;  // share where pi_g's action at s is optimal for g
  // Means at the optimal action: Mstar, the learned and the exact measure of pi_g.
  double optimal = 0, learned = 0, exact = 0;
  // The same learned entry F(s, a*, z_h)^T B(g) rho(g) with the latents z_h of the other goals
  // instead of z_g (mean over them): close to `learned` when F barely depends on z, so that
  // the goal's own latent adds nothing beyond an average over policies.
  double learned_other_latents = 0;
  // Root mean square over every action of learned - exact and learned - optimal.
  double rms_vs_exact = 0, rms_vs_optimal = 0;
  // Mean over pairs of the optimal action gap, Mstar(best) - Mstar(second best), in measure
  // units: what the learned measure must resolve.
  double optimal_gap = 0;
};

struct GroundTruthReport {
  double gamma = 0;
  std::vector<GoalDiagnosis> goals;
  std::vector<DistanceDiagnosis> by_distance;
  std::size_t shortest = 0;           // goals reached by their shortest path
  std::size_t planning_shortest = 0;  // goals exact planning on the implied reward reaches so
};

// The training distribution of next states over the model's states (sums to 1 over the
// states the buffer holds), from agent.transition_weights(). Empty buffer: uniform over
// every state but the start.
std::vector<double> replay_state_distribution(const FbAgent& agent, const TabularModel& model);

// Diagnoses the goal latents of `goals` (state indices) at the agent's gamma, with `rho` from
// replay_state_distribution (or any other distribution over the model's states).
GroundTruthReport diagnose_goal_latents(const FbAgent& agent, const TabularModel& model,
                                        const std::vector<std::size_t>& goals,
                                        const std::vector<double>& rho);

}  // namespace mofb::core
