// Waypoint chaining on an exact model (the ground-truth bench, docs/fb-training.md, "Far
// goals"): following a route of goal policies, open loop or replanned after every hop. The
// reachability graph and the routes are extraction's (core/extract/waypoints.h).
#pragma once

#include <cstddef>
#include <vector>

#include "core/analysis/tabular_model.h"
#include "core/extract/waypoints.h"
#include "core/fb/fb_agent.h"

namespace mofb::core {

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
