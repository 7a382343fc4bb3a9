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

WaypointGraph::WaypointGraph(const FbAgent& agent, std::vector<double> goals,
                             std::vector<double> latents, std::size_t count,
                             std::vector<char> terminal, const double* start, double gamma,
                             const WaypointSpec& spec)
    : d_(agent.z_dim()),
      obs_dim_(count == 0 ? 0 : goals.size() / count),
      count_(count),
      goals_(std::move(goals)),
      latents_(std::move(latents)),
      passable_(count + 1, 1),
      start_goal_(count),
      max_hop_(spec.max_hop) {
  for (std::size_t g = 0; g < count_ && start_goal_ == count_; ++g)
    if (std::memcmp(goals_.data() + g * obs_dim_, start, obs_dim_ * sizeof(double)) == 0)
      start_goal_ = g;
  std::vector<double> nodes(start, start + obs_dim_);
  nodes.insert(nodes.end(), goals_.begin(), goals_.end());
  for (std::size_t g = 0; g < count_; ++g) passable_[g + 1] = !terminal[g];
  steps_ = learned_steps(agent, nodes, count_ + 1, gamma);
}

WaypointGraph::Plan WaypointGraph::plan(std::size_t goal) const {
  Plan plan;
  if (goal == start_goal_) return plan;
  const std::size_t n = count_ + 1;
  std::vector<std::size_t> nodes = waypoint_route(steps_, n, 0, goal + 1, max_hop_, &passable_);
  if (nodes.size() < 2) return plan;  // unreachable, or one hop: the plain candidate B(goal)
  std::size_t from = 0;
  for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
    const std::size_t w = nodes[k] - 1;  // a goal index: the start is never a waypoint
    plan.route.latents.insert(plan.route.latents.end(), latents_.begin() + w * d_,
                              latents_.begin() + (w + 1) * d_);
    plan.route.waypoints.insert(plan.route.waypoints.end(), goals_.begin() + w * obs_dim_,
                                goals_.begin() + (w + 1) * obs_dim_);
    plan.route.budgets.push_back(hop_budget(steps_[from * n + nodes[k]]));
    from = nodes[k];
  }
  plan.nodes = std::move(nodes);
  return plan;
}

CandidateRoute WaypointGraph::checking_route(const Plan& plan) const {
  CandidateRoute route = plan.route;
  const std::size_t n = count_ + 1, last = plan.nodes.back(), goal = last - 1;
  const std::size_t before = plan.nodes[plan.nodes.size() - 2];
  route.latents.insert(route.latents.end(), latents_.begin() + goal * d_,
                       latents_.begin() + (goal + 1) * d_);
  route.waypoints.insert(route.waypoints.end(), goals_.begin() + goal * obs_dim_,
                         goals_.begin() + (goal + 1) * obs_dim_);
  route.budgets.push_back(hop_budget(steps_[before * n + last]));
  return route;
}

void WaypointGraph::remove_hop(const Plan& plan, std::size_t k) {
  const std::size_t from = k == 0 ? 0 : plan.nodes[k - 1];
  steps_[from * (count_ + 1) + plan.nodes[k]] = kUnreachable;
}

}  // namespace mofb::core
