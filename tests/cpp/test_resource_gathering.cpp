// Resource Gathering against its reference data (tests/data/refdata/resource_gathering.json,
// from MO-Gymnasium 1.3.2): the spec, scripted episodes (resources, home, borders), the enemies'
// kill rate, and the exact expected-return front against brute force over every action
// sequence, against Monte Carlo returns of the environment, and against MO-Gymnasium's own
// front.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "brute_force_front.h"
#include "core/env/registry.h"
#include "core/env/resource_gathering.h"
#include "refdata.h"

namespace mofb::core {
namespace {

using test::resource_gathering_refdata;

// The map and moves of the JSON, and the exact expected return of an action sequence.
struct ResourceGatheringReference {
  std::string cell(int row, int col) const {
    return resource_gathering_refdata()["map"][row][col].get<std::string>();
  }

  std::vector<double> expected_return(const std::vector<int>& actions, double gamma) const {
    const auto& data = resource_gathering_refdata();
    const double kill = data["enemy_kill_probability"].get<double>();
    int row = data["initial_pos"][0].get<int>(), col = data["initial_pos"][1].get<int>();
    bool gold = false, gem = false;
    double alive = 1.0, discount = 1.0;
    std::vector<double> total(3, 0.0);
    for (int action : actions) {
      const auto& delta = data["action_delta_row_col"][std::to_string(action)];
      const int r = row + delta[0].get<int>(), c = col + delta[1].get<int>();
      if (r >= 0 && r < 5 && c >= 0 && c < 5) {
        row = r;
        col = c;
      }
      const std::string here = cell(row, col);
      if (here == "R1") gold = true;
      if (here == "R2") gem = true;
      if (here == "E1" || here == "E2") {
        total[0] -= alive * kill * discount;
        alive *= 1.0 - kill;
      }
      if (here == "H") {
        total[1] += alive * (gold ? 1.0 : 0.0) * discount;
        total[2] += alive * (gem ? 1.0 : 0.0) * discount;
        break;
      }
      discount *= gamma;
    }
    return total;
  }
};

TEST(ResourceGathering, SpecFollowsTheSource) {
  const auto env = make_builtin("resource-gathering-v0", {});
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "resource-gathering");
  EXPECT_EQ(spec.obs_dim, 4u);
  EXPECT_EQ(spec.num_actions, 4u);
  EXPECT_EQ(spec.max_steps, resource_gathering_refdata()["max_episode_steps"].get<std::uint32_t>());
  EXPECT_EQ(spec.objective_names,
            resource_gathering_refdata()["objectives"].get<std::vector<std::string>>());
  EXPECT_EQ(spec.obs_high, (std::vector<double>{4, 4, 1, 1}));
  EXPECT_FALSE(env->deterministic());
}

// Bumping the bottom border from home ends the episode at once (the agent is still home).
TEST(ResourceGathering, BumpingAtHomeEndsTheEpisode) {
  const auto env = make_builtin("resource-gathering", {});
  std::vector<double> obs(4), reward(3);
  env->reset(0, obs.data());
  EXPECT_EQ(obs, (std::vector<double>{4, 2, 0, 0}));
  const StepOutcome outcome = env->step(1, obs.data(), reward.data());
  EXPECT_TRUE(outcome.terminated);
  EXPECT_EQ(reward, (std::vector<double>{0, 0, 0}));
}

// The safe route to the gem and the gold (around both enemies) and home: flags, then [0, 1, 1].
TEST(ResourceGathering, SafeRouteCollectsBothResources) {
  const auto env = make_builtin("resource-gathering", {});
  std::vector<double> obs(4), reward(3);
  env->reset(0, obs.data());
  // right, right, up x3 -> (1, 4) gem; up -> (0, 4); left would be E2: go down-left instead.
  const int route[] = {3, 3, 0, 0, 0};
  for (int a : route) ASSERT_FALSE(env->step(a, obs.data(), reward.data()).terminated);
  EXPECT_EQ(obs, (std::vector<double>{1, 4, 0, 1}));
  // Down to row 2, left to col 1, up to row 0, right to the gold at (0, 2).
  const int to_gold[] = {1, 2, 2, 2, 0, 0, 3};
  for (int a : to_gold) ASSERT_FALSE(env->step(a, obs.data(), reward.data()).terminated);
  EXPECT_EQ(obs, (std::vector<double>{0, 2, 1, 1}));
  const int home[] = {2, 1, 1, 1, 1, 3};  // around E1 at (1, 2)
  StepOutcome outcome;
  for (int a : home) outcome = env->step(a, obs.data(), reward.data());
  EXPECT_TRUE(outcome.terminated);
  EXPECT_EQ(reward, (std::vector<double>{0, 1, 1}));
}

// Standing on E2 (pushing against the top border) kills with probability 0.1 per step.
TEST(ResourceGathering, EnemiesKillOneStepInTen) {
  const auto env = make_builtin("resource-gathering", {});
  std::vector<double> obs(4), reward(3);
  int kills = 0, steps = 0;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    env->reset(seed, obs.data());
    for (int a : {3, 0, 0, 0}) env->step(a, obs.data(), reward.data());  // to (1, 3): no enemy
    ASSERT_EQ(reward[0], 0.0);
    env->step(0, obs.data(), reward.data());  // into E2 at (0, 3)
    ++steps;
    if (reward[0] == -1.0) {
      ++kills;
      continue;
    }
    EXPECT_EQ(obs[0], 0.0);
    EXPECT_EQ(obs[1], 3.0);
    for (int t = 0; t < 5; ++t) {
      const StepOutcome outcome = env->step(0, obs.data(), reward.data());
      ++steps;
      if (outcome.terminated) {
        EXPECT_EQ(reward, (std::vector<double>{-1, 0, 0}));
        ++kills;
        break;
      }
    }
  }
  const double rate = static_cast<double>(kills) / steps;
  const double sigma = std::sqrt(0.1 * 0.9 / steps);
  EXPECT_NEAR(rate, 0.1, 4 * sigma) << kills << " kills in " << steps << " enemy steps";
}

// Brute force: the exact expected return of every action sequence of 9 steps (4^9), against
// the solver at the same horizon.
TEST(ResourceGathering, ExactFrontEqualsBruteForceAtShortHorizons) {
  const ResourceGatheringReference model;
  for (const double gamma : {1.0, 0.9}) {
    const int horizon = 9;
    PointSet returns(3);
    std::vector<int> actions(horizon);
    for (std::uint64_t code = 0; code < (std::uint64_t{1} << (2 * horizon)); ++code) {
      for (int t = 0; t < horizon; ++t) actions[t] = static_cast<int>((code >> (2 * t)) & 3U);
      const std::vector<double> r = model.expected_return(actions, gamma);
      returns.push_back(r.data());
    }
    const PointSet brute = nondominated_sorted(returns);
    const PointSet exact = resource_gathering_front(gamma, horizon);
    EXPECT_TRUE(test::same_front(exact, brute, 1e-12))
        << "gamma " << gamma << ": " << exact.size() << " vs " << brute.size() << " points";
  }
}

// Monte Carlo: the environment's mean return of a risky route (through E1 to the gold and back)
// matches the model's expectation.
TEST(ResourceGathering, MonteCarloReturnsMatchTheExpectation) {
  const ResourceGatheringReference model;
  const std::vector<int> route = {0, 0, 0, 0, 1, 1, 1, 1};  // up through E1 to R1, back down
  const std::vector<double> expected = model.expected_return(route, 0.95);
  const auto env = make_builtin("resource-gathering", {});
  std::vector<double> obs(4), reward(3), mean(3, 0.0);
  const int episodes = 40000;
  for (int e = 0; e < episodes; ++e) {
    env->reset(static_cast<std::uint64_t>(e), obs.data());
    double discount = 1.0;
    for (int a : route) {
      const StepOutcome outcome = env->step(a, obs.data(), reward.data());
      for (int j = 0; j < 3; ++j) mean[j] += discount * reward[j] / episodes;
      discount *= 0.95;
      if (outcome.terminated) break;
    }
  }
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(mean[j], expected[j], 0.01) << "objective " << j;
  EXPECT_NEAR(expected[1], 0.81 * std::pow(0.95, 7), 1e-12);  // survives E1 twice
}

// MO-Gymnasium's front lists returns of particular routes; each must be weakly dominated by a
// point of the exact front (which also shows where MO-Gymnasium's front is not the front).
TEST(ResourceGathering, ExactFrontCoversMoGymnasiumsFront) {
  const double gamma = 0.99;
  const PointSet exact = make_builtin("resource-gathering", {})->reference_front(gamma);
  ASSERT_GE(exact.size(), 3u);  // gem only, gold only and both by the safe routes at least
  for (const auto& candidate : resource_gathering_refdata()["mo_gymnasium_pareto_front"]) {
    std::vector<double> point(3, 0.0);
    for (const auto& term : candidate) {
      for (int j = 0; j < 3; ++j) {
        point[j] +=
            term[0].get<double>() * term[1][j].get<double>() * std::pow(gamma, term[2].get<int>());
      }
    }
    bool covered = false;
    for (std::size_t i = 0; i < exact.size() && !covered; ++i) {
      covered = true;
      for (int j = 0; j < 3; ++j) covered = covered && exact.point(i)[j] >= point[j] - 1e-12;
    }
    EXPECT_TRUE(covered) << point[0] << ", " << point[1] << ", " << point[2];
  }
}

}  // namespace
}  // namespace mofb::core
