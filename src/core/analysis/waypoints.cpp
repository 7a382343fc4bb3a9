#include "core/analysis/waypoints.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>

namespace mofb::core {

std::vector<double> learned_steps(const FbAgent& agent, const std::vector<double>& nodes,
                                  std::size_t count, double gamma, const std::vector<char>* hazards,
                                  double hazard_ratio) {
  const std::size_t d = agent.z_dim(), A = agent.architecture().num_actions;
  std::vector<double> latents(count * d);
  agent.embed(nodes.data(), count, latents.data());
  std::vector<std::size_t> hazard_nodes;
  for (std::size_t t = 0; hazards && t < count; ++t)
    if ((*hazards)[t]) hazard_nodes.push_back(t);
  std::vector<double> steps(count * count, kUnreachable);
  // One batch per target v: F(u, ., B(v)) for every u; Q(u, a) = F(u, a, B(v))^T B(v).
  std::vector<double> z(count * d), f(count * d * A), best(count);
  std::vector<int> greedy(count);
  for (std::size_t v = 0; v < count; ++v) {
    const double* bv = latents.data() + v * d;
    for (std::size_t u = 0; u < count; ++u) std::copy_n(bv, d, z.data() + u * d);
    agent.forward_measure(nodes.data(), z.data(), count, f.data());
    double top = 0;
    for (std::size_t u = 0; u < count; ++u) {
      const double* fu = f.data() + u * d * A;
      best[u] = -kUnreachable;
      for (std::size_t a = 0; a < A; ++a) {
        double q = 0;
        for (std::size_t c = 0; c < d; ++c) q += fu[c * A + a] * bv[c];
        if (q > best[u]) {
          best[u] = q;
          greedy[u] = static_cast<int>(a);
        }
      }
      if (u != v) top = std::max(top, best[u]);
    }
    steps[v * count + v] = 0;
    if (!(top > 0)) continue;
    for (std::size_t u = 0; u < count; ++u) {
      if (u == v || !(best[u] > 0)) continue;
      const double* fu = f.data() + u * d * A;
      bool safe = true;
      for (std::size_t t : hazard_nodes) {
        if (t == v || t == u) continue;
        const double* bt = latents.data() + t * d;
        double toward = 0;
        for (std::size_t c = 0; c < d; ++c)
          toward += fu[c * A + static_cast<std::size_t>(greedy[u])] * bt[c];
        if (toward > hazard_ratio * best[u]) {
          safe = false;
          break;
        }
      }
      if (safe) steps[u * count + v] = 1.0 + std::log(best[u] / top) / std::log(gamma);
    }
  }
  return steps;
}

std::vector<std::size_t> waypoint_route(const std::vector<double>& steps, std::size_t count,
                                        std::size_t from, std::size_t to, double max_hop,
                                        const std::vector<char>* passable) {
  if (from == to) return {};
  std::vector<double> cost(count, kUnreachable);
  std::vector<std::size_t> previous(count, count);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  cost[from] = 0;
  open.push({0.0, from});
  while (!open.empty()) {
    const auto [c, u] = open.top();
    open.pop();
    if (c > cost[u]) continue;
    if (u == to) break;
    if (u != from && passable && !(*passable)[u]) continue;  // no hop onward from here
    for (std::size_t v = 0; v < count; ++v) {
      const double hop = steps[u * count + v];
      if (v == u || !(hop <= max_hop)) continue;
      if (c + hop < cost[v]) {
        cost[v] = c + hop;
        previous[v] = u;
        open.push({cost[v], v});
      }
    }
  }
  if (cost[to] == kUnreachable) return {};
  std::vector<std::size_t> route;
  for (std::size_t v = to; v != from; v = previous[v]) route.push_back(v);
  std::reverse(route.begin(), route.end());
  return route;
}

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
