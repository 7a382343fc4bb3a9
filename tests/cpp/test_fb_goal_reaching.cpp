// Goal reaching after a small pretraining budget on Deep Sea Treasure: the CI-sized version of
// the benchmark `bench/fb_goal_reaching.cpp` (docs/fb-training.md has the full-budget numbers).
//
// Measured with this configuration at 20k env steps (2-core AMD EPYC, OpenBLAS Haswell
// kernels): seeds 0-3 reach 4, 3, 5 and 4 of the 10 treasures in their shortest step count,
// and every seed reaches the two shallowest ones (0.7 in 1 step, 8.2 in 3). The test uses seed
// 2 and asks for 3 of 10 including those two: a margin of 2 goals for a different CPU's
// kernels, which round differently. An untrained agent reaches at most the first treasure.
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/env/deep_sea_treasure.h"
#include "core/env/registry.h"
#include "core/fb/fb_agent.h"
#include "core/fb/goal_reaching.h"

namespace mofb::core {
namespace {

struct GoalTally {
  int shortest = 0;
  std::vector<bool> per_treasure;
};

GoalTally tally(const FbAgent& agent, Environment& env, const DstMap& map) {
  GoalTally t;
  for (const DstTreasure& treasure : map.treasures) {
    const GoalOutcome g = reach_goal(agent, env, {double(treasure.row), double(treasure.col)}, 100);
    const bool ok = g.reached && g.steps == static_cast<std::uint64_t>(treasure.shortest_steps);
    t.per_treasure.push_back(ok);
    t.shortest += ok;
  }
  return t;
}

TEST(FbGoalReaching, SmallBudgetOnDstReachesShallowTreasuresByShortestPaths) {
  // A quality test of 20,000 training steps; the sanitizer runs skip it (MOFB_TEST_QUICK).
  if (std::getenv("MOFB_TEST_QUICK") != nullptr) GTEST_SKIP() << "MOFB_TEST_QUICK is set";
  auto env = make_builtin("dst-convex", {});
  const auto& map = dynamic_cast<const DeepSeaTreasure&>(*env).map();
  FbArchitecture arch;
  arch.obs_dim = 2;
  arch.num_actions = 4;
  arch.obs_low = env->spec().obs_low;
  arch.obs_high = env->spec().obs_high;
  arch.z_dim = 100;
  arch.f_hidden = 128;
  arch.b_hidden = 128;
  arch.seed = 2;
  FbHyperparameters hp;
  hp.batch_size = 128;
  hp.gamma = 0.9;
  hp.learning_rate_f = 1e-3;
  hp.learning_rate_b = 1e-3;
  FbAgent agent(arch, hp, env->spec().reward_dim);
  agent.set_threads(2);

  const GoalTally untrained = tally(agent, *env, map);
  EXPECT_LE(untrained.shortest, 1);

  agent.train_online(*env, 20000, nullptr, 0);
  const GoalTally trained = tally(agent, *env, map);
  EXPECT_TRUE(trained.per_treasure[0]) << "treasure 0.7 (1 step)";
  EXPECT_TRUE(trained.per_treasure[1]) << "treasure 8.2 (3 steps)";
  EXPECT_GE(trained.shortest, 3);
  RecordProperty("goals_in_shortest_steps", trained.shortest);
}

}  // namespace
}  // namespace mofb::core
