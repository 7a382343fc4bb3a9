// The exact tabular model of a small deterministic environment, and what can be computed from
// it exactly: the successor measure of any deterministic policy, the optimal goal-reaching
// measure of every state, and shortest-path distances.
//
// This is the ground truth that a Forward-Backward agent's learned model F(s,a,z)^T B(s+)
// rho(s+) is compared against (analysis/fb_ground_truth.h). The measure counts *next* states,
// as the FB loss does: M(s, a, s+) = sum_{t >= 0} gamma^t P(s_{t+1} = s+ | s_0 = s, a_0 = a, pi),
// and a true terminal ends the sum (a time limit does not: the model ignores step limits).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Dense>

#include "core/env/environment.h"

namespace mofb::core {

struct TabularModel {
  std::size_t obs_dim = 0, num_actions = 0, reward_dim = 0;
  std::vector<std::vector<double>> observations;  // per state
  std::size_t start = 0;                          // the state of reset(seed 0)
  std::vector<std::size_t> next;                  // [s * A + a]
  std::vector<unsigned char> ends;                // [s * A + a]: the step terminated the episode
  std::vector<double> reward;                     // [(s * A + a) * reward_dim + j]
  // A state is terminal when a step into it ended the episode; its actions are not expanded
  // (next = itself, ends = 1, reward 0).
  std::vector<unsigned char> terminal;
  // The measure semantics: false, a terminal step ends the sum (the environment's episode);
  // true, terminal states absorb (every action stays, nothing ends), as an FB agent with
  // absorbing_terminals models them. Tabulation gives false; shortest paths, follow() and the
  // terminal flags are the same either way.
  bool absorbing = false;

  std::size_t num_states() const { return observations.size(); }
  std::size_t successor(std::size_t s, std::size_t a) const { return next[s * num_actions + a]; }
  bool step_ends(std::size_t s, std::size_t a) const {
    return !absorbing && ends[s * num_actions + a] != 0;
  }
  // Whether the measure continues from state s (it has steps of its own).
  bool acts(std::size_t s) const { return absorbing || !terminal[s]; }
  // The state whose observation is exactly `obs`, if any.
  std::optional<std::size_t> find(const double* obs) const;

  // Filled by tabulate(): observation bytes -> state.
  std::unordered_map<std::string, std::size_t> index;
};

// Enumerates every state reachable from reset(seed 0) by breadth-first search, replaying each
// state's action path on a fresh clone of `env` (so any deterministic environment works, as
// long as its observation identifies its state). Throws Error(not_supported) unless
// env.deterministic(), and Error(out_of_range) past max_states states or when a path meets
// the environment's step limit.
TabularModel tabulate(const Environment& env, std::size_t max_states = 4096);

// Row-major (S * A) x S: row s * A + a holds M^pi(s, a, .) of the deterministic policy
// `policy` (one action per state; entries of terminal states are ignored). Dense: meant for
// models of up to a few thousand states.
Eigen::MatrixXd successor_measure(const TabularModel& model, const std::vector<int>& policy,
                                  double gamma);

// Optimal action values of K rewards at once: `rewards` is (S * A) x K, the reward of each
// step (s, a) per column; the result is Q* in the same layout (value iteration, to within
// 1e-12 of the fixed point relative to its largest value).
Eigen::MatrixXd optimal_q(const TabularModel& model, const Eigen::MatrixXd& rewards, double gamma);

// (S * A) x S: Mstar(s, a, g) = max over policies of M^pi(s, a, g), the optimal goal-reaching
// measure of every goal g (optimal_q with the indicator reward of entering g).
Eigen::MatrixXd optimal_goal_measure(const TabularModel& model, double gamma);

// The greedy action of each state under Q ((S * A) x K, column `column`); ties go to the lowest
// action, as the agent's argmax does. Terminal states get action 0.
std::vector<int> greedy_policy(const TabularModel& model, const Eigen::MatrixXd& q,
                               Eigen::Index column);

// The states the deterministic policy visits from `from` until it ends the episode, repeats a
// state or takes max_steps steps (`from` excluded).
std::vector<std::size_t> follow(const TabularModel& model, const std::vector<int>& policy,
                                std::size_t from, std::size_t max_steps);

// S x S: the fewest steps from state s to state g (s != g; 0 on the diagonal), or -1 if g
// cannot be reached. Terminal states have no outgoing steps.
std::vector<std::vector<int>> shortest_distances(const TabularModel& model);

}  // namespace mofb::core
