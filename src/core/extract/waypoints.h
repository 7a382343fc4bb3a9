// Waypoint candidates (docs/extraction.md, "Waypoints"): far goals reached through nearer
// ones, with the learned measure as a reachability graph over the pool's observations.
//
// The backward map B carries goals that the forward map's greedy policy pi_{B(g)} does not
// reach when they are far (planning on B reaches them: docs/fb-training.md, "Far goals"). A
// goal is then approached in hops the goal policies make reliably. The learned measure
// Q(u, v) = max_a F(u, a, B(v))^T B(v) of an absorbing goal k steps away should be
// c gamma^(k-1) / (1 - gamma), but the agent's scale c is off (about 0.5 on the mazes). Each
// target's scale is taken from its nearest source instead, which is one step away in a
// connected set of states:
//
//   k(u, v) = 1 + ln(Q(u, v) / max_{u' != v} Q(u', v)) / ln(gamma),
//
// edges keep hops of at most max_hop estimated steps, and the route is the shortest in total
// estimated steps (Dijkstra). Zero-shot and late-binding: it needs the agent and observations
// seen reward-free (the pool), no reward and no preference.
//
// A composite candidate follows pi_{B(w_1)} until it enters w_1 (or has spent its hop's step
// budget), then pi_{B(w_2)}, ..., and ends on pi_{B(goal)}. It is a fixed policy of the
// observation and the hop it is on, so its rollouts are cached and re-weighted like any
// candidate's, and its returns stay exact under new preferences.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/fb/fb_agent.h"

namespace mofb::core {

constexpr double kUnreachable = std::numeric_limits<double>::infinity();

// The hops of a composite candidate before its last: the candidate's own latent is the last
// hop's, followed to the episode's end. Empty for a plain candidate pi_z.
struct CandidateRoute {
  std::vector<double> latents;         // hops x d: the latent each hop follows
  std::vector<double> waypoints;       // hops x obs_dim: entering it ends the hop
  std::vector<std::uint64_t> budgets;  // per hop: steps after which it ends regardless
  std::size_t hops() const { return budgets.size(); }
  bool empty() const { return budgets.empty(); }
};

struct WaypointSpec {
  // > 0: composite candidates whose hops are at most this many estimated steps, toward every
  // pool observation that no single hop reaches; 0 = none.
  double max_hop = 0.0;
  // A waypoint is entered when the observation is within this Euclidean distance of it; 0 =
  // equal, bit for bit (discrete observations).
  double radius = 0.0;
  // Rounds of checking: each rolls out the routes not yet checked once, reward-free, with the
  // goal as a last waypoint, drops the first hop each one missed (a shortcut the learned
  // measure believes in that the goal policy does not take) and plans again. The rollouts are
  // environment steps of the pool phase. 0 = the routes as planned.
  std::size_t checks = 6;
};

// Whether `obs` enters `waypoint` (obs_dim values each) under `radius`.
bool enters_waypoint(const double* obs, const double* waypoint, std::size_t obs_dim, double radius);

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

// The step budget of a hop estimated at `estimate` steps: twice it plus 2 (a goal policy that
// wanders a little still arrives; one that is lost gives way to the next hop).
std::uint64_t hop_budget(double estimate);

// The reachability graph of extraction: node 0 is the start (the reset observation), nodes
// 1 .. count the goals (count x obs_dim observations, B of each a plain candidate already;
// `latents` count x d). Goals flagged `terminal` end an episode and are never waypoints.
class WaypointGraph {
 public:
  WaypointGraph(const FbAgent& agent, std::vector<double> goals, std::vector<double> latents,
                std::size_t count, std::vector<char> terminal, const double* start, double gamma,
                const WaypointSpec& spec);

  std::size_t num_goals() const { return count_; }
  // The goal whose observation is the start's, or num_goals() if none.
  std::size_t start_goal() const { return start_goal_; }

  // A route to goal g: its nodes (graph indices, the goal last) and the composite candidate's
  // hops before the goal. Empty when no route has two hops or more (none at all, or the goal
  // one hop away: the plain candidate B(goal) is that policy).
  struct Plan {
    std::vector<std::size_t> nodes;
    CandidateRoute route;
    bool empty() const { return nodes.empty(); }
  };
  Plan plan(std::size_t goal) const;
  // The plan's route with the goal itself as a last waypoint (its own budget), to check where
  // a rollout leaves the route: RolloutReturns::missed_hop k is the hop into nodes[k].
  CandidateRoute checking_route(const Plan& plan) const;
  // Drops the hop into plan.nodes[k] (a rollout missed it): later plans avoid it.
  void remove_hop(const Plan& plan, std::size_t k);

 private:
  const std::size_t d_, obs_dim_, count_;
  std::vector<double> goals_, latents_;
  std::vector<char> passable_;
  std::size_t start_goal_;
  std::vector<double> steps_;  // (count + 1)^2 estimated hop lengths (learned_steps)
  double max_hop_;
};

}  // namespace mofb::core
