// Waypoint chaining's pieces: the route over estimated hop lengths (shortest in total, hops
// bounded, none when unreachable), the step estimate's inversion of an absorbing goal's
// measure relative to the target's nearest source, and following a route on an exact model.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/analysis/tabular_model.h"
#include "core/analysis/waypoints.h"
#include "corridor_env.h"
#include "env_architecture.h"

namespace mofb::core {
namespace {

constexpr double kInf = kUnreachable;

// 0 -> 1 -> 2 -> 3 in hops of 3, a direct 0 -> 3 estimated at `direct`, 3 -> 0 unknown.
std::vector<double> chain_steps(double direct) {
  return {0,    3,    kInf, direct,  //
          kInf, 0,    3,    kInf,    //
          kInf, kInf, 0,    3,       //
          kInf, kInf, kInf, 0};
}

TEST(Waypoints, RouteIsShortestInTotalOverBoundedHops) {
  // The direct hop is too long for max_hop 5: through both waypoints.
  EXPECT_EQ(waypoint_route(chain_steps(8), 4, 0, 3, 5), (std::vector<std::size_t>{1, 2, 3}));
  // Allowed and shorter in total (8 < 9): straight there.
  EXPECT_EQ(waypoint_route(chain_steps(8), 4, 0, 3, 10), (std::vector<std::size_t>{3}));
  // Allowed but longer in total (10 > 9): still through the waypoints.
  EXPECT_EQ(waypoint_route(chain_steps(10), 4, 0, 3, 10), (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_TRUE(waypoint_route(chain_steps(8), 4, 3, 0, 100).empty());  // unreachable
  EXPECT_TRUE(waypoint_route(chain_steps(8), 4, 2, 2, 100).empty());  // already there
  EXPECT_TRUE(waypoint_route(chain_steps(8), 4, 0, 3, 2).empty());    // every hop too long
}

TEST(Waypoints, LearnedStepsInvertTheMeasureAndFollowingARouteCountsSteps) {
  Corridor corridor(5);
  const TabularModel model = tabulate(corridor);
  FbAgent agent(architecture_for(corridor, 8, 16, 3), FbHyperparameters{}, 1);
  std::vector<double> nodes;
  for (const auto& o : model.observations) nodes.insert(nodes.end(), o.begin(), o.end());
  const std::size_t n = model.num_states();
  const double gamma = 0.9;
  const std::vector<double> steps = learned_steps(agent, nodes, n, gamma);
  ASSERT_EQ(steps.size(), n * n);
  std::vector<double> z(agent.z_dim()), q(2);
  for (std::size_t v = 0; v < n; ++v) {
    // Each target's measures relative to its nearest source: 1 step for that one.
    agent.embed(model.observations[v].data(), 1, z.data());
    std::vector<double> best(n);
    double top = 0;
    for (std::size_t u = 0; u < n; ++u) {
      agent.q_values(model.observations[u].data(), z.data(), 1, q.data());
      best[u] = std::max(q[0], q[1]);
      if (u != v) top = std::max(top, best[u]);
    }
    for (std::size_t u = 0; u < n; ++u) {
      if (u == v) {
        EXPECT_EQ(steps[u * n + v], 0.0);
      } else if (!(best[u] > 0) || !(top > 0)) {
        EXPECT_EQ(steps[u * n + v], kInf);
      } else {  // gamma^(k-1) == Q(u, v) / top; float products of a batch and of one row round
                // alike to ~1e-7
        EXPECT_NEAR(std::pow(gamma, steps[u * n + v] - 1), best[u] / top, 1e-5);
      }
    }
  }
  // A route to the start itself is reached at once; a waypoint with no budget is missed.
  const ChainResult here = follow_route(agent, model, model.start, {model.start}, {5});
  EXPECT_TRUE(here.reached);
  EXPECT_EQ(here.steps, 0);
  const std::size_t far = *model.find(std::vector<double>{3}.data());
  const ChainResult none = follow_route(agent, model, model.start, {far}, {0});
  EXPECT_FALSE(none.reached);
  EXPECT_EQ(none.missed, 1u);
  EXPECT_EQ(none.steps, 0);
}

}  // namespace
}  // namespace mofb::core
