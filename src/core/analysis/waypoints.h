// Waypoint chaining: reaching far goals through nearer ones, with the learned measure as a
// reachability graph (docs/fb-training.md, "Far goals", waypoints).
//
// The backward map B carries goals that the forward map's greedy policy pi_{B(g)} does not
// reach when they are far (planning on B reaches them). A goal is then approached in hops the
// goal policies make reliably. The learned measure Q(u, v) = max_a F(u, a, B(v))^T B(v) of an
// absorbing goal k steps away should be c gamma^(k-1) / (1 - gamma), but the agent's scale c
// is off (about 0.5 on the mazes: docs/fb-training.md, "Far goals"). Each target's scale is
// taken from its nearest source instead, which is one step away in a connected set of states:
//
//   k(u, v) = 1 + ln(Q(u, v) / max_{u' != v} Q(u', v)) / ln(gamma),
//
// edges keep hops of at most max_hop estimated steps, and the route is the shortest in total
// estimated steps (Dijkstra). Zero-shot: it needs the agent and a set of states seen reward-free
// (the pool at extraction, the replayed states here), nothing else.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "core/analysis/tabular_model.h"
#include "core/fb/fb_agent.h"

namespace mofb::core {

constexpr double kUnreachable = std::numeric_limits<double>::infinity();

// n x n estimated steps between the observations `nodes` (row-major, count x obs_dim): entry
// u * n + v, kUnreachable where the learned measure is not positive; 0 on the diagonal.
//
// With `hazards` (count flags: states that end an episode, such as the other tasks' goals), a
// hop u -> v is also unreachable when the policy of v from u is headed for a hazard t != v:
// its learned measure of t, F(u, a*, B(v))^T B(t) (a* its greedy action, the heads averaged),
// exceeds hazard_ratio times its measure of v. FB gives the whole successor measure of every
// goal policy, so the waypoints' risks are read off it, without a rollout.
std::vector<double> learned_steps(const FbAgent& agent, const std::vector<double>& nodes,
                                  std::size_t count, double gamma,
                                  const std::vector<char>* hazards = nullptr,
                                  double hazard_ratio = 0.5);

// The route from node `from` to node `to` over hops of at most max_hop estimated steps,
// shortest in total estimated steps: the nodes after `from`, ending with `to`; empty when no
// route exists (or from == to). With `passable` (count flags) only nodes flagged may be
// waypoints between them (the goals of other tasks, terminal states, end an episode).
std::vector<std::size_t> waypoint_route(const std::vector<double>& steps, std::size_t count,
                                        std::size_t from, std::size_t to, double max_hop,
                                        const std::vector<char>* passable = nullptr);

struct ChainResult {
  bool reached = false;    // the last waypoint (the goal) was entered
  int steps = 0;           // environment steps taken
  std::size_t hops = 0;    // waypoints on the route
  std::size_t missed = 0;  // waypoints not entered within their budget (the chain went on)
};

// Follows `route` (model states) from `start` on the exact model: pi_{B(w)} greedily until it
// enters w or has taken hop_budget(w) steps, then the next waypoint; stops at a terminal
// state. hop_budget[k] is the step budget of route[k].
ChainResult follow_route(const FbAgent& agent, const TabularModel& model, std::size_t start,
                         const std::vector<std::size_t>& route, const std::vector<int>& hop_budget);

// Closed loop on the exact model: the route from the current state to `goal` (nodes[] are
// model states, steps their learned_steps), its first hop followed as in follow_route, then a
// new route from wherever that hop ended, reached or not. Stops at the goal, a terminal
// state, a state that is not a node or has no route, or after max_steps steps. `passable` as
// in waypoint_route; hops counts the hops taken, missed those that did not enter their
// waypoint.
ChainResult follow_replanning(const FbAgent& agent, const TabularModel& model,
                              const std::vector<std::size_t>& nodes,
                              const std::vector<double>& steps, std::size_t start_node,
                              std::size_t goal_node, double max_hop, int max_steps,
                              const std::vector<char>* passable = nullptr);

}  // namespace mofb::core
