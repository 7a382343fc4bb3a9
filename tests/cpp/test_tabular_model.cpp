// The exact ground truth of analysis/tabular_model.h, checked on cases solvable by hand, and on
// DST against the shortest paths of its map.
//
// The hand case is a corridor of 4 cells 0 - 1 - 2 - 3 with actions left (0) and right (1),
// starting at 0; entering cell 3 ends the episode, a move into the wall at 0 stays. With
// gamma = 0.5 and the policy "always right" from cell 0 the next states are 1, 2, 3, so
// M(0, right, .) = (0, 1, 0.5, 0.25); from cell 0 "left" stays at 0 first:
// M(0, left, .) = (1, 0.5, 0.25, 0.125) (the measure counts next states).
#include <gtest/gtest.h>

#include <cmath>

#include "core/analysis/fb_ground_truth.h"
#include "core/analysis/tabular_model.h"
#include "core/env/deep_sea_treasure.h"
#include "core/env/registry.h"
#include "core/util/error.h"
#include "corridor_env.h"
#include "env_architecture.h"

namespace mofb::core {
namespace {

std::size_t state_of(const TabularModel& m, double cell) {
  const auto s = m.find(&cell);
  EXPECT_TRUE(s.has_value());
  return s.value_or(0);
}

TEST(TabularModel, CorridorByHand) {
  Corridor env;
  const TabularModel m = tabulate(env);
  ASSERT_EQ(m.num_states(), 4u);
  const std::size_t c0 = state_of(m, 0), c1 = state_of(m, 1), c2 = state_of(m, 2),
                    c3 = state_of(m, 3);
  EXPECT_EQ(m.start, c0);
  EXPECT_TRUE(m.terminal[c3]);
  EXPECT_FALSE(m.terminal[c2]);
  EXPECT_EQ(m.successor(c0, 0), c0);
  EXPECT_EQ(m.successor(c2, 1), c3);
  EXPECT_TRUE(m.step_ends(c2, 1));
  EXPECT_EQ(m.reward[(c2 * 2 + 1) * 1], 1.0);

  std::vector<int> right(4, 1);
  const Eigen::MatrixXd M = successor_measure(m, right, 0.5);
  const double expect_right[4] = {0, 1, 0.5, 0.25};
  const double expect_left[4] = {1, 0.5, 0.25, 0.125};
  const std::size_t cells[4] = {c0, c1, c2, c3};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(M(static_cast<Eigen::Index>(c0 * 2 + 1), static_cast<Eigen::Index>(cells[k])),
                expect_right[k], 1e-12);
    EXPECT_NEAR(M(static_cast<Eigen::Index>(c0 * 2 + 0), static_cast<Eigen::Index>(cells[k])),
                expect_left[k], 1e-12);
  }
  // Always left never leaves cell 0: M(0, left, 0) = 1 / (1 - gamma) = 2.
  std::vector<int> left(4, 0);
  EXPECT_NEAR(successor_measure(m, left, 0.5)(static_cast<Eigen::Index>(c0 * 2),
                                              static_cast<Eigen::Index>(c0)),
              2.0, 1e-12);

  // Optimal goal measures: the terminal goal 3 is worth gamma^(steps - 1) by the shortest path;
  // the non-terminal cell 0 from itself by "left" forever: 1 / (1 - gamma).
  const Eigen::MatrixXd star = optimal_goal_measure(m, 0.5);
  EXPECT_NEAR(star(static_cast<Eigen::Index>(c0 * 2 + 1), static_cast<Eigen::Index>(c3)), 0.25,
              1e-10);
  EXPECT_NEAR(star(static_cast<Eigen::Index>(c0 * 2 + 0), static_cast<Eigen::Index>(c3)), 0.125,
              1e-10);
  EXPECT_NEAR(star(static_cast<Eigen::Index>(c0 * 2 + 0), static_cast<Eigen::Index>(c0)), 2.0,
              1e-10);
  EXPECT_NEAR(star(static_cast<Eigen::Index>(c1 * 2 + 0), static_cast<Eigen::Index>(c0)), 2.0,
              1e-10);
  const auto dist = shortest_distances(m);
  EXPECT_EQ(dist[c0][c3], 3);
  EXPECT_EQ(dist[c3][c0], -1);  // nothing leaves a terminal state
  EXPECT_EQ(dist[c2][c0], 2);
  EXPECT_EQ(greedy_policy(m, star, static_cast<Eigen::Index>(c3))[c0], 1);
  EXPECT_EQ(follow(m, right, c0, 10), (std::vector<std::size_t>{c1, c2, c3}));
}

TEST(TabularModel, DeepSeaTreasureMatchesItsMap) {
  for (const char* id : {"dst-convex", "dst-mirrored"}) {
    auto env = make_builtin(id, {});
    const auto& dst = dynamic_cast<const DeepSeaTreasure&>(*env);
    const TabularModel m = tabulate(*env);
    std::size_t terminals = 0;
    for (auto t : m.terminal) terminals += t;
    EXPECT_EQ(terminals, dst.map().treasures.size()) << id;
    const double gamma = 0.9;
    const Eigen::MatrixXd star = optimal_goal_measure(m, gamma);
    const auto dist = shortest_distances(m);
    for (const DstTreasure& t : dst.map().treasures) {
      const double obs[2] = {double(t.row), double(t.col)};
      const std::size_t g = m.find(obs).value();
      EXPECT_EQ(dist[m.start][g], t.shortest_steps) << id << " treasure " << t.value;
      double best = 0;
      for (std::size_t a = 0; a < 4; ++a)
        best = std::max(
            best, star(static_cast<Eigen::Index>(m.start * 4 + a), static_cast<Eigen::Index>(g)));
      EXPECT_NEAR(best, std::pow(gamma, t.shortest_steps - 1), 1e-12)
          << id << " treasure " << t.value;
    }
  }
}

TEST(TabularModel, RefusesStochasticEnvironmentsAndTooManyStates) {
  try {
    tabulate(Corridor(4, /*deterministic=*/false));
    ADD_FAILURE() << "a stochastic environment was tabulated";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::not_supported);
  }
  auto dst = make_builtin("dst-convex", {});
  try {
    tabulate(*dst, 10);
    ADD_FAILURE() << "72 states fit in 10";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::out_of_range);
  }
}

// The diagnosis of an untrained agent: well formed, and honest about what it reaches.
TEST(FbGroundTruth, ReportOfAnUntrainedAgentIsWellFormed) {
  auto env = make_builtin("dst-convex", {});
  const TabularModel m = tabulate(*env);
  FbAgent agent(architecture_for(*env, 16, 32), FbHyperparameters{}, 2);
  std::vector<std::size_t> goals;
  for (std::size_t s = 0; s < m.num_states(); ++s) {
    if (m.terminal[s]) goals.push_back(s);
  }
  const GroundTruthReport r =
      diagnose_goal_latents(agent, m, goals, replay_state_distribution(agent, m));
  // A terminal goal reached in d steps is worth gamma^(d-1) once, or for ever after when the
  // agent's semantics make terminals absorbing (the default): gamma^(d-1) / (1 - gamma).
  const double gamma = agent.hyperparameters().gamma;
  const double stay = agent.hyperparameters().absorbing_terminals ? 1.0 / (1.0 - gamma) : 1.0;
  ASSERT_EQ(r.goals.size(), 10u);
  EXPECT_LE(r.shortest, 10u);
  ASSERT_FALSE(r.by_distance.empty());
  EXPECT_EQ(r.by_distance.front().distance, 1);
  for (const DistanceDiagnosis& d : r.by_distance) {
    EXPECT_NEAR(d.optimal, std::pow(gamma, d.distance - 1) * stay, 1e-9);
    EXPECT_GE(d.policy_accuracy, 0.0);
    EXPECT_LE(d.policy_accuracy, 1.0);
  }
  for (const GoalDiagnosis& g : r.goals) {
    EXPECT_EQ(g.shortest, g.steps == g.distance);
    EXPECT_NEAR(g.start_optimal, std::pow(gamma, g.distance - 1) * stay, 1e-9);
  }
}

}  // namespace
}  // namespace mofb::core
