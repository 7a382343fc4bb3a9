// Goal reaching after a small pretraining budget on Deep Sea Treasure: the CI-sized version of
// `bench/fb_ground_truth.cpp` (docs/fb-training.md has the full-budget numbers).
//
// Measured with the library defaults at 20k env steps (2-core AMD EPYC, OpenBLAS Haswell
// kernels; `build/bench/mofb_bench_fb_ground_truth dst-convex 20000 SEED`): seeds 0-3 reach 3,
// 4, 4 and 4 of the 10 treasures in their shortest step count, and not the same ones (seed 2:
// 8.2, 11.5, 24.0 and 74.0; deep ones too). The untrained control reaches none. The test uses
// seed 2 and asks for 2 of 10: a margin of 2 goals for a different CPU's kernels, which round
// differently.
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/env/deep_sea_treasure.h"
#include "core/env/registry.h"
#include "core/fb/fb_agent.h"
#include "core/fb/goal_reaching.h"
#include "env_architecture.h"

namespace mofb::core {
namespace {

// How many treasures z = B(treasure) reaches from the start in their shortest step count.
int treasures_by_shortest_path(const FbAgent& agent, Environment& env, const DstMap& map) {
  int count = 0;
  for (const DstTreasure& treasure : map.treasures) {
    const GoalOutcome g = reach_goal(agent, env, {double(treasure.row), double(treasure.col)}, 100);
    count += g.reached && g.steps == static_cast<std::uint64_t>(treasure.shortest_steps);
  }
  return count;
}

TEST(FbGoalReaching, SmallBudgetOnDstReachesTreasuresByShortestPathsWhereTheControlReachesNone) {
  // A quality test of 20,000 training steps; the sanitizer runs skip it (MOFB_TEST_QUICK).
  if (std::getenv("MOFB_TEST_QUICK") != nullptr) GTEST_SKIP() << "MOFB_TEST_QUICK is set";
  auto env = make_builtin("dst-convex", {});
  const auto& map = dynamic_cast<const DeepSeaTreasure&>(*env).map();
  const FbArchitecture arch = architecture_for(*env, 100, 128, /*seed=*/2);
  FbHyperparameters hp;
  hp.batch_size = 128;
  hp.gamma = 0.9;
  hp.learning_rate_f = 1e-3;
  hp.learning_rate_b = 1e-3;
  FbAgent agent(arch, hp, env->spec().reward_dim);
  agent.set_threads(2);

  EXPECT_EQ(treasures_by_shortest_path(agent, *env, map), 0) << "the untrained control";

  agent.train_online(*env, 20000, nullptr, 0);
  const int trained = treasures_by_shortest_path(agent, *env, map);
  EXPECT_GE(trained, 2);
  RecordProperty("goals_in_shortest_steps", trained);
}

}  // namespace
}  // namespace mofb::core
