// Fruit Tree Navigation against the reference data: every leaf by its action path, rewards
// only at the leaf, termination after exactly `depth` steps, and the reference fronts.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/env/fruit_tree.h"
#include "core/env/registry.h"
#include "core/pareto/dominance.h"
#include "core/util/error.h"
#include "refdata.h"

namespace mofb::core {
namespace {

using test::dst_refdata;
using test::fruit_tree_refdata;

const nlohmann::json& depth_data(int depth) {
  return fruit_tree_refdata()["depths"][std::to_string(depth)];
}

class FruitTreeTest : public ::testing::TestWithParam<int> {};

TEST_P(FruitTreeTest, EmbeddedLeafTableEqualsTheReferenceData) {
  const int depth = GetParam();
  const auto leaves = depth_data(depth)["leaves"].get<std::vector<std::vector<double>>>();
  ASSERT_EQ(leaves.size(), std::size_t{1} << depth);
  const double* table = fruit_tree_leaf_table(depth);
  ASSERT_NE(table, nullptr);
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    for (int j = 0; j < 6; ++j) EXPECT_EQ(table[i * 6 + j], leaves[i][j]) << i << "," << j;
  }
}

TEST_P(FruitTreeTest, EveryLeafIsReachedByItsActionPath) {
  const int depth = GetParam();
  const auto& data = depth_data(depth);
  const auto paths = data["leaf_action_paths"].get<std::vector<std::string>>();
  const auto leaves = data["leaves"].get<std::vector<std::vector<double>>>();
  FruitTree env(depth, {});
  for (std::size_t leaf = 0; leaf < paths.size(); ++leaf) {
    double obs[2], reward[6];
    env.reset(0, obs);
    EXPECT_EQ(obs[0], 0.0);
    EXPECT_EQ(obs[1], 0.0);
    long pos = 0;
    for (int step = 0; step < depth; ++step) {
      const int action = paths[leaf][step] - '0';
      const StepOutcome outcome = env.step(action, obs, reward);
      pos = 2 * pos + action;
      EXPECT_EQ(obs[0], step + 1);
      EXPECT_EQ(obs[1], pos);
      const bool last = step + 1 == depth;
      EXPECT_EQ(outcome.terminated, last);
      EXPECT_FALSE(outcome.truncated);
      for (int j = 0; j < 6; ++j) EXPECT_EQ(reward[j], last ? leaves[leaf][j] : 0.0);
    }
    EXPECT_EQ(pos, static_cast<long>(leaf));
    // Stepping past the leaf is refused (MO-Gymnasium would index past its array).
    EXPECT_THROW(env.step(0, obs, reward), Error);
  }
}

TEST_P(FruitTreeTest, SpecMatchesTheReference) {
  const int depth = GetParam();
  FruitTree env(depth, {});
  const EnvSpec& spec = env.spec();
  EXPECT_EQ(spec.name, "ftn-" + std::to_string(depth));
  EXPECT_EQ(spec.num_actions, 2u);
  EXPECT_EQ(spec.reward_dim, 6u);
  EXPECT_EQ(spec.objective_names,
            fruit_tree_refdata()["objectives"].get<std::vector<std::string>>());
  EXPECT_EQ(spec.max_steps, 0u);
  EXPECT_EQ(spec.obs_high[1], (1 << depth) - 1);
}

TEST_P(FruitTreeTest, ReferenceFrontIsEveryLeafDiscountedToItsStep) {
  const int depth = GetParam();
  FruitTree env(depth, {});
  const auto leaves = depth_data(depth)["leaves"].get<std::vector<std::vector<double>>>();
  for (double gamma : {1.0, 0.99, 0.5}) {
    const PointSet front = env.reference_front(gamma);
    ASSERT_EQ(front.size(), leaves.size());
    for (std::size_t i = 0; i < leaves.size(); ++i) {
      for (int j = 0; j < 6; ++j) {
        EXPECT_DOUBLE_EQ(front.point(i)[j], leaves[i][j] * std::pow(gamma, depth - 1));
      }
    }
    // Every leaf is Pareto optimal.
    EXPECT_EQ(nondominated(front).size(), leaves.size());
  }
}

TEST_P(FruitTreeTest, ScaledObservations) {
  const int depth = GetParam();
  BuiltinOptions options;
  options.obs_mode = ObsMode::scaled;
  FruitTree env(depth, options);
  double obs[2], reward[6];
  env.reset(0, obs);
  for (int step = 0; step < depth; ++step) env.step(1, obs, reward);
  EXPECT_DOUBLE_EQ(obs[0], 1.0);
  EXPECT_DOUBLE_EQ(obs[1], 1.0);
}

INSTANTIATE_TEST_SUITE_P(Depths, FruitTreeTest, ::testing::Values(5, 6, 7));

TEST(FruitTreeRegistry, DefaultAliasIsDepthSix) {
  auto env = make_builtin("fruit-tree-v0", {});
  EXPECT_EQ(env->spec().name, "ftn-6");
}

TEST(FruitTreeRegistry, UnsupportedDepthIsRefused) {
  EXPECT_THROW(FruitTree(4, {}), Error);
  EXPECT_THROW(FruitTree(8, {}), Error);
}

}  // namespace
}  // namespace mofb::core
