// Go-Explore restarts: the paths kept for each entered observation (shortest found, never a
// cycle, rarely entered ones chosen most), and collection that returns along them: refused on
// a stochastic environment, deterministic for any thread count and in lanes, and reaching more
// of a maze than the same budget without them.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "checkpoint_bytes.h"
#include "core/env/registry.h"
#include "core/fb/checkpoint.h"
#include "core/fb/exploration_paths.h"
#include "core/fb/fb_agent.h"
#include "core/io/safetensors.h"
#include "core/util/error.h"
#include "corridor_env.h"
#include "env_architecture.h"

namespace mofb::core {
namespace {

constexpr std::size_t kNoPath = ExplorationPaths::kNone;

TEST(ExplorationPaths, KeepTheShortestPathToEachObservation) {
  ExplorationPaths paths(1);
  const double cells[] = {0, 1, 2, 3};
  const std::size_t start = paths.root(&cells[0], 7);
  // A detour 0 -> 1 -> 0 -> 1 -> 2, then the direct way 0 -> 1 -> 2 -> 3.
  std::size_t at = paths.step(start, 1, &cells[1]);
  at = paths.step(at, 0, &cells[0]);
  EXPECT_EQ(at, start);
  at = paths.step(at, 1, &cells[1]);
  at = paths.step(at, 1, &cells[2]);
  at = paths.step(at, 1, &cells[3]);
  std::vector<int> actions;
  EXPECT_EQ(paths.path(at, actions), 7u);
  EXPECT_EQ(actions, (std::vector<int>{1, 1, 1}));
  EXPECT_EQ(paths.visits(paths.step(kNoPath, 0, &cells[1])), 3u);  // entered three times
  // A longer way in keeps the shorter path; a shorter one replaces it.
  const double far = 9;
  std::size_t long_way = paths.step(at, 5, &far);  // 0 1 2 3 -> 9: four steps
  paths.path(long_way, actions);
  EXPECT_EQ(actions.size(), 4u);
  long_way = paths.step(start, 6, &far);  // 0 -> 9 directly
  paths.path(long_way, actions);
  EXPECT_EQ(actions, (std::vector<int>{6}));
  paths.step(at, 5, &far);  // the long way again changes nothing
  paths.path(long_way, actions);
  EXPECT_EQ(actions, (std::vector<int>{6}));
}

TEST(ExplorationPaths, NeverMakeACycleAndRootsStayRoots) {
  ExplorationPaths paths(1);
  const double a = 0, b = 1, c = 2;
  const std::size_t na = paths.root(&a, 1);
  const std::size_t nb = paths.step(na, 0, &b);
  const std::size_t nc = paths.step(nb, 0, &c);
  // Entering a from c (a root) and b from c (b is c's ancestor) changes no path.
  paths.step(nc, 1, &a);
  paths.step(nc, 1, &b);
  std::vector<int> actions;
  paths.path(nc, actions);
  EXPECT_EQ(actions, (std::vector<int>{0, 0}));
  paths.path(na, actions);
  EXPECT_TRUE(actions.empty());
}

TEST(ExplorationPaths, ChooseRarelyEnteredObservationsMost) {
  ExplorationPaths paths(1);
  const double a = 0, common = 1, rare = 2;
  const std::size_t root = paths.root(&a, 0);
  for (int i = 0; i < 100; ++i) paths.step(root, 0, &common);
  const std::size_t rare_node = paths.step(root, 1, &rare);
  std::map<std::size_t, int> picks;
  for (std::uint64_t i = 0; i < 2000; ++i) {
    RandomStream stream(3, kPurposeRestart, i);
    ++picks[paths.choose(stream)];
  }
  EXPECT_EQ(picks.count(root), 0u);  // never entered: never chosen
  // Weights 1 and 1/10: the rare one about 10 times as often.
  EXPECT_GT(picks[rare_node], 8 * picks[paths.step(kNoPath, 0, &common)] / 2);
  ExplorationPaths empty(1);
  RandomStream stream(3, kPurposeRestart, 0);
  EXPECT_EQ(empty.choose(stream), kNoPath);
}

FbHyperparameters restart_hyperparameters(double ratio) {
  FbHyperparameters hp;
  hp.batch_size = 32;
  hp.random_steps = 100000;  // uniform random actions throughout: exploration is the restarts'
  hp.restart_ratio = ratio;
  return hp;
}

TEST(Restarts, AreRefusedOnAStochasticEnvironmentBeforeAnythingChanges) {
  Corridor slippery(5, /*deterministic=*/false);
  FbAgent agent(architecture_for(slippery, 8, 16), restart_hyperparameters(0.5), 1);
  try {
    agent.train_online(slippery, 100, nullptr, 0);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::not_supported);
    EXPECT_NE(std::string(e.what()).find("restart_ratio"), std::string::npos);
  }
  EXPECT_EQ(agent.env_steps(), 0u);
  EXPECT_EQ(agent.buffer().size(), 0u);
}

std::unique_ptr<FbAgent> explore(const std::string& env_id, double ratio, std::uint64_t steps,
                                 std::size_t lanes = 1, int threads = 1) {
  BuiltinOptions options;
  options.max_steps = 40;
  auto env = make_builtin(env_id, options);
  FbHyperparameters hp = restart_hyperparameters(ratio);
  hp.collection_envs = lanes;
  auto agent =
      std::make_unique<FbAgent>(architecture_for(*env, 8, 16, 4), hp, env->spec().reward_dim);
  agent->set_threads(threads);
  agent->train_online(*env, steps, nullptr, 0);
  return agent;
}

// 40-step episodes of random actions from the corner of a 16x16 maze: returning to rarely
// entered cells first reaches many more cells for the same number of steps (replays included).
TEST(Restarts, ReachMoreOfAMazeForTheSameSteps) {
  const auto plain = explore("maze-16x16-k2-s1", 0.0, 6000);
  const auto restarts = explore("maze-16x16-k2-s1", 0.8, 6000);
  EXPECT_EQ(restarts->env_steps(), plain->env_steps());
  const std::size_t plain_cells = plain->buffer().num_groups();
  const std::size_t restart_cells = restarts->buffer().num_groups();
  std::cout << "[ restarts ] distinct next states after 6000 steps: " << plain_cells << " without, "
            << restart_cells << " with restarts\n";
  EXPECT_GT(restart_cells, plain_cells * 3 / 2);
}

TEST(Restarts, AreDeterministicAcrossThreadsAndInLanes) {
  EXPECT_EQ(checkpoint_bytes(*explore("dst-convex", 0.5, 1500, 1, 1)),
            checkpoint_bytes(*explore("dst-convex", 0.5, 1500, 1, 2)));
  const auto lanes_one = explore("maze-8x8-k2-s1", 0.5, 1500, 3, 1);
  EXPECT_EQ(checkpoint_bytes(*lanes_one),
            checkpoint_bytes(*explore("maze-8x8-k2-s1", 0.5, 1500, 3, 2)));
  EXPECT_NE(checkpoint_bytes(*lanes_one),
            checkpoint_bytes(*explore("maze-8x8-k2-s1", 0.0, 1500, 3, 1)));
}

}  // namespace
}  // namespace mofb::core
