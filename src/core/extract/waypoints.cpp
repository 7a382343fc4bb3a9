#include "core/extract/waypoints.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <queue>
#include <utility>

namespace mofb::core {

bool enters_waypoint(const double* obs, const double* waypoint, std::size_t obs_dim,
                     double radius) {
  if (radius <= 0) return std::memcmp(obs, waypoint, obs_dim * sizeof(double)) == 0;
  double squared = 0;
  for (std::size_t i = 0; i < obs_dim; ++i)
    squared += (obs[i] - waypoint[i]) * (obs[i] - waypoint[i]);
  return squared <= radius * radius;
}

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

std::uint64_t hop_budget(double estimate) {
  return 2 * static_cast<std::uint64_t>(std::ceil(std::max(estimate, 0.0))) + 2;
}

RouteCandidates waypoint_candidates(const FbAgent& agent, const std::vector<double>& goals,
                                    const std::vector<double>& latents, std::size_t count,
                                    const std::vector<char>& terminal, const double* start,
                                    double gamma, const WaypointSpec& spec) {
  RouteCandidates out;
  if (!(spec.max_hop > 0) || count == 0) return out;
  const std::size_t obs_dim = goals.size() / count, d = agent.z_dim();
  // The graph's nodes: the start, then every goal (the start's own observation once).
  std::size_t start_goal = count;
  for (std::size_t g = 0; g < count && start_goal == count; ++g)
    if (std::memcmp(goals.data() + g * obs_dim, start, obs_dim * sizeof(double)) == 0)
      start_goal = g;
  std::vector<double> nodes(start, start + obs_dim);
  nodes.insert(nodes.end(), goals.begin(), goals.end());
  const std::size_t n = count + 1;
  std::vector<char> passable(n, 1);
  for (std::size_t g = 0; g < count; ++g) passable[g + 1] = !terminal[g];
  const std::vector<double> steps = learned_steps(agent, nodes, n, gamma);
  for (std::size_t g = 0; g < count; ++g) {
    if (g == start_goal) continue;
    const std::vector<std::size_t> route =
        waypoint_route(steps, n, 0, g + 1, spec.max_hop, &passable);
    if (route.size() < 2) continue;  // unreachable, or one hop: the plain candidate B(goal)
    CandidateRoute r;
    std::size_t from = 0;
    for (std::size_t k = 0; k + 1 < route.size(); ++k) {
      const std::size_t w = route[k] - 1;  // a goal index: the start is never a waypoint
      r.latents.insert(r.latents.end(), latents.begin() + static_cast<std::ptrdiff_t>(w * d),
                       latents.begin() + static_cast<std::ptrdiff_t>((w + 1) * d));
      r.waypoints.insert(r.waypoints.end(),
                         goals.begin() + static_cast<std::ptrdiff_t>(w * obs_dim),
                         goals.begin() + static_cast<std::ptrdiff_t>((w + 1) * obs_dim));
      r.budgets.push_back(hop_budget(steps[from * n + route[k]]));
      from = route[k];
    }
    out.goals.push_back(g);
    out.routes.push_back(std::move(r));
  }
  return out;
}

}  // namespace mofb::core
