#include "core/analysis/waypoints.h"

#include <cmath>

namespace mofb::core {

ChainResult follow_route(const FbAgent& agent, const TabularModel& model, std::size_t start,
                         const std::vector<std::size_t>& route,
                         const std::vector<int>& hop_budget) {
  ChainResult result;
  result.hops = route.size();
  std::vector<double> z(agent.z_dim());
  std::size_t s = start;
  for (std::size_t k = 0; k < route.size(); ++k) {
    const std::size_t target = route[k];
    agent.embed(model.observations[target].data(), 1, z.data());
    int taken = 0;
    while (s != target && taken < hop_budget[k] && !model.terminal[s]) {
      int action = 0;
      agent.greedy_actions(model.observations[s].data(), z.data(), 1, &action);
      s = model.successor(s, static_cast<std::size_t>(action));
      ++taken;
    }
    result.steps += taken;
    if (s != target) ++result.missed;
    if (model.terminal[s]) break;
  }
  result.reached = !route.empty() && s == route.back();
  return result;
}

ChainResult follow_replanning(const FbAgent& agent, const TabularModel& model,
                              const std::vector<std::size_t>& nodes,
                              const std::vector<double>& steps, std::size_t start_node,
                              std::size_t goal_node, double max_hop, int max_steps,
                              const std::vector<char>* passable) {
  ChainResult result;
  std::vector<std::size_t> node_of(model.num_states(), nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) node_of[nodes[k]] = k;
  const std::size_t goal = nodes[goal_node];
  std::vector<double> z(agent.z_dim());
  std::size_t s = nodes[start_node];
  while (s != goal && result.steps < max_steps && !model.terminal[s]) {
    const std::size_t at = node_of[s];
    if (at == nodes.size()) break;
    const std::vector<std::size_t> route =
        waypoint_route(steps, nodes.size(), at, goal_node, max_hop, passable);
    if (route.empty()) break;
    // The first hop: pi_{B(w)} until it enters w or has taken twice its estimate plus 2.
    const std::size_t w = nodes[route.front()];
    const int budget =
        2 * static_cast<int>(std::ceil(steps[at * nodes.size() + route.front()])) + 2;
    ++result.hops;
    agent.embed(model.observations[w].data(), 1, z.data());
    for (int taken = 0; taken < budget && s != w && !model.terminal[s] && result.steps < max_steps;
         ++taken) {
      int action = 0;
      agent.greedy_actions(model.observations[s].data(), z.data(), 1, &action);
      s = model.successor(s, static_cast<std::size_t>(action));
      ++result.steps;
    }
    if (s != w) ++result.missed;
  }
  result.reached = s == goal;
  return result;
}

}  // namespace mofb::core
