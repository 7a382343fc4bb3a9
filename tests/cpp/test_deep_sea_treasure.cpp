// Deep Sea Treasure against the reference data: the maps, every (cell, action) transition,
// every treasure by a shortest path, truncation, observations and the reference fronts.
#include <gtest/gtest.h>

#include <deque>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "core/env/deep_sea_treasure.h"
#include "core/env/registry.h"
#include "core/util/error.h"
#include "refdata.h"

namespace mofb::core {
namespace {

using test::dst_refdata;
using test::fruit_tree_refdata;

using Cell = std::pair<int, int>;

struct Variant {
  const char* mo_gym_id;
  const char* id;
  DstVariant variant;
};

// gtest prints parameters in test listings; without this it dumps the struct's bytes.
void PrintTo(const Variant& v, std::ostream* os) { *os << v.id; }

const Variant kVariants[] = {
    {"deep-sea-treasure-v0", "dst-convex", DstVariant::convex},
    {"deep-sea-treasure-concave-v0", "dst-concave", DstVariant::concave},
    {"deep-sea-treasure-mirrored-v0", "dst-mirrored", DstVariant::mirrored},
};

// The reference model of a variant, read from the JSON grid (cell codes: 0 sea, -10 rock,
// anything else a treasure of that value) and the documented action deltas.
class DstReference {
 public:
  explicit DstReference(const nlohmann::json& variant) : v_(variant) {
    grid_ = v_["grid"].get<std::vector<std::vector<double>>>();
    start_ = {v_["start_row_col"][0].get<int>(), v_["start_row_col"][1].get<int>()};
  }
  int rows() const { return static_cast<int>(grid_.size()); }
  int cols() const { return static_cast<int>(grid_[0].size()); }
  Cell start() const { return start_; }
  double code(Cell c) const { return grid_[c.first][c.second]; }
  bool is_treasure(Cell c) const { return code(c) != 0.0 && code(c) != -10.0; }

  Cell move(Cell c, int action) const {
    const auto& delta = dst_refdata()["action_delta_row_col"][std::to_string(action)];
    const Cell target = {c.first + delta[0].get<int>(), c.second + delta[1].get<int>()};
    const bool in_range =
        target.first >= 0 && target.first < rows() && target.second >= 0 && target.second < cols();
    return in_range && code(target) != -10.0 ? target : c;
  }

  // Shortest action sequences from the start to every reachable cell (BFS; treasure cells are
  // absorbing).
  std::map<Cell, std::vector<int>> shortest_paths() const {
    std::map<Cell, std::vector<int>> paths = {{start_, {}}};
    std::deque<Cell> queue = {start_};
    while (!queue.empty()) {
      const Cell c = queue.front();
      queue.pop_front();
      if (is_treasure(c)) continue;
      for (int a = 0; a < 4; ++a) {
        const Cell next = move(c, a);
        if (paths.count(next)) continue;
        paths[next] = paths[c];
        paths[next].push_back(a);
        queue.push_back(next);
      }
    }
    return paths;
  }

 private:
  const nlohmann::json& v_;
  std::vector<std::vector<double>> grid_;
  Cell start_;
};

const nlohmann::json& variant_data(const Variant& v) {
  return dst_refdata()["variants"][v.mo_gym_id];
}

class DstTest : public ::testing::TestWithParam<Variant> {};

TEST_P(DstTest, MapMatchesReferenceGrid) {
  const DstReference model(variant_data(GetParam()));
  const DstMap& map = dst_map(GetParam().variant);
  ASSERT_EQ(map.rows, model.rows());
  ASSERT_EQ(map.cols, model.cols());
  EXPECT_EQ(Cell(map.start_row, map.start_col), model.start());
  int treasures = 0;
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      const double code = model.code({r, c});
      EXPECT_EQ(map.is_rock(r, c), code == -10.0) << r << "," << c;
      const DstTreasure* t = map.treasure_at(r, c);
      if (model.is_treasure({r, c})) {
        ASSERT_NE(t, nullptr) << r << "," << c;
        EXPECT_EQ(t->value, code);
        ++treasures;
      } else {
        EXPECT_EQ(t, nullptr) << r << "," << c;
      }
    }
  }
  EXPECT_EQ(treasures, 10);
}

TEST_P(DstTest, EveryTransitionFollowsTheReferenceRule) {
  const DstReference model(variant_data(GetParam()));
  DeepSeaTreasure env(GetParam().variant, {});
  const auto paths = model.shortest_paths();
  int transitions = 0;
  for (const auto& [cell, path] : paths) {
    if (model.is_treasure(cell)) continue;
    for (int action = 0; action < 4; ++action) {
      double obs[2], reward[2];
      env.reset(0, obs);
      for (int a : path) env.step(a, obs, reward);
      ASSERT_EQ(obs[0], cell.first);
      ASSERT_EQ(obs[1], cell.second);
      const StepOutcome outcome = env.step(action, obs, reward);
      const Cell expected = model.move(cell, action);
      EXPECT_EQ(Cell(static_cast<int>(obs[0]), static_cast<int>(obs[1])), expected)
          << "from " << cell.first << "," << cell.second << " action " << action;
      EXPECT_EQ(reward[0], model.is_treasure(expected) ? model.code(expected) : 0.0);
      EXPECT_EQ(reward[1], -1.0);
      EXPECT_EQ(outcome.terminated, model.is_treasure(expected));
      EXPECT_FALSE(outcome.truncated);
      ++transitions;
    }
  }
  // Every sea cell is reachable: 62 on the 11x11 maps, 112 on the mirrored one.
  const int sea = variant_data(GetParam())["counts"]["sea_cells"].get<int>();
  EXPECT_EQ(transitions, 4 * sea);
}

TEST_P(DstTest, EveryTreasureIsReachedInItsShortestStepCount) {
  const DstReference model(variant_data(GetParam()));
  const auto paths = model.shortest_paths();
  DeepSeaTreasure env(GetParam().variant, {});
  for (const auto& t : variant_data(GetParam())["treasures"]) {
    const Cell cell = {t["row"].get<int>(), t["col"].get<int>()};
    const int min_steps = t["min_steps"].get<int>();
    ASSERT_TRUE(paths.count(cell));
    EXPECT_EQ(static_cast<int>(paths.at(cell).size()), min_steps);
    // The documented example path, replayed, returns (value, -min_steps).
    const auto actions = t["example_shortest_action_sequence"].get<std::vector<int>>();
    ASSERT_EQ(static_cast<int>(actions.size()), min_steps);
    double obs[2], reward[2], total[2] = {0, 0};
    env.reset(0, obs);
    for (std::size_t i = 0; i < actions.size(); ++i) {
      const StepOutcome outcome = env.step(actions[i], obs, reward);
      total[0] += reward[0];
      total[1] += reward[1];
      EXPECT_EQ(outcome.terminated, i + 1 == actions.size());
    }
    EXPECT_EQ(total[0], t["value"].get<double>());
    EXPECT_EQ(total[1], -min_steps);
    // The library's own front table agrees.
    bool listed = false;
    for (const DstTreasure& lt : env.map().treasures) {
      if (lt.row == cell.first && lt.col == cell.second) {
        listed = true;
        EXPECT_EQ(lt.shortest_steps, min_steps);
      }
    }
    EXPECT_TRUE(listed);
  }
}

TEST_P(DstTest, TruncatesAtTheRegisteredLimit) {
  DeepSeaTreasure env(GetParam().variant, {});
  EXPECT_EQ(env.spec().max_steps, variant_data(GetParam())["max_episode_steps"].get<unsigned>());
  double obs[2], reward[2], time_total = 0;
  env.reset(0, obs);
  for (int step = 1; step <= 100; ++step) {
    const StepOutcome outcome = env.step(0, obs, reward);  // up: stays at the surface
    time_total += reward[1];
    EXPECT_EQ(reward[0], 0.0);
    EXPECT_FALSE(outcome.terminated);
    EXPECT_EQ(outcome.truncated, step == 100) << step;
  }
  EXPECT_EQ(time_total, -100.0);
  EXPECT_THROW(env.step(0, obs, reward), Error);
}

TEST_P(DstTest, ScaledObservationsAreCoordinatesTimesATenth) {
  BuiltinOptions options;
  options.obs_mode = ObsMode::scaled;
  DeepSeaTreasure env(GetParam().variant, options);
  double obs[2], reward[2];
  env.reset(0, obs);
  const DstReference model(variant_data(GetParam()));
  EXPECT_DOUBLE_EQ(obs[0], model.start().first * 0.1);
  EXPECT_DOUBLE_EQ(obs[1], model.start().second * 0.1);
  env.step(3, obs, reward);  // right
  EXPECT_DOUBLE_EQ(obs[1], (model.start().second + 1) * 0.1);
  EXPECT_DOUBLE_EQ(env.spec().obs_high[1], (model.cols() - 1) * 0.1);
}

TEST_P(DstTest, SpecMatchesTheReference) {
  DeepSeaTreasure env(GetParam().variant, {});
  const EnvSpec& spec = env.spec();
  EXPECT_EQ(spec.name, GetParam().id);
  EXPECT_EQ(spec.obs_dim, 2u);
  EXPECT_EQ(spec.num_actions, 4u);
  EXPECT_EQ(spec.reward_dim, 2u);
  EXPECT_EQ(spec.objective_names, (std::vector<std::string>{"treasure", "time"}));
  const auto& declared = variant_data(GetParam())["reward_space_declared"];
  EXPECT_EQ(spec.reward_low, declared["low"].get<std::vector<double>>());
  EXPECT_EQ(spec.reward_high, declared["high"].get<std::vector<double>>());
}

TEST_P(DstTest, ReferenceFrontsMatchUndiscountedAndDiscountedData) {
  DeepSeaTreasure env(GetParam().variant, {});
  const auto& v = variant_data(GetParam());
  const auto undiscounted = v["pareto_front_gamma_1"].get<std::vector<std::vector<double>>>();
  const PointSet front1 = env.reference_front(1.0);
  ASSERT_EQ(front1.size(), undiscounted.size());
  for (std::size_t i = 0; i < front1.size(); ++i) {
    EXPECT_EQ(front1.point(i)[0], undiscounted[i][0]);
    EXPECT_EQ(front1.point(i)[1], undiscounted[i][1]);
  }
  const auto discounted =
      v["pareto_front_gamma_0.99_derived"].get<std::vector<std::vector<double>>>();
  const PointSet front99 = env.reference_front(0.99);
  ASSERT_EQ(front99.size(), discounted.size());
  for (std::size_t i = 0; i < front99.size(); ++i) {
    EXPECT_NEAR(front99.point(i)[0], discounted[i][0], 1e-9) << i;
    EXPECT_NEAR(front99.point(i)[1], discounted[i][1], 1e-9) << i;
  }
}

TEST_P(DstTest, DiscountedFrontEqualsDiscountedReturnOfShortestPaths) {
  DeepSeaTreasure env(GetParam().variant, {});
  const double gamma = 0.95;
  const PointSet front = env.reference_front(gamma);
  std::size_t i = 0;
  for (const auto& t : variant_data(GetParam())["treasures"]) {
    double obs[2], reward[2], total[2] = {0, 0}, discount = 1.0;
    env.reset(0, obs);
    for (int a : t["example_shortest_action_sequence"].get<std::vector<int>>()) {
      env.step(a, obs, reward);
      total[0] += discount * reward[0];
      total[1] += discount * reward[1];
      discount *= gamma;
    }
    EXPECT_NEAR(front.point(i)[0], total[0], 1e-12);
    EXPECT_NEAR(front.point(i)[1], total[1], 1e-12);
    ++i;
  }
}

TEST_P(DstTest, IdAndAliasCreateTheSameEnvironment) {
  auto by_id = make_builtin(GetParam().id, {});
  auto by_alias = make_builtin(GetParam().mo_gym_id, {});
  EXPECT_EQ(by_id->spec().name, by_alias->spec().name);
  EXPECT_EQ(by_id->reference_front(1.0).values, by_alias->reference_front(1.0).values);
}

INSTANTIATE_TEST_SUITE_P(AllVariants, DstTest, ::testing::ValuesIn(kVariants),
                         [](const auto& info) {
                           std::string name = info.param.id;
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

TEST(DstMirrored, FrontIsTheConcaveFront) {
  DeepSeaTreasure mirrored(DstVariant::mirrored, {});
  DeepSeaTreasure concave(DstVariant::concave, {});
  EXPECT_EQ(mirrored.reference_front(1.0).values, concave.reference_front(1.0).values);
  EXPECT_EQ(mirrored.reference_front(0.9).values, concave.reference_front(0.9).values);
}

TEST(DstOptions, MaxStepsOverride) {
  BuiltinOptions options;
  options.max_steps = 3;
  DeepSeaTreasure env(DstVariant::convex, options);
  double obs[2], reward[2];
  env.reset(0, obs);
  EXPECT_FALSE(env.step(0, obs, reward).truncated);
  EXPECT_FALSE(env.step(0, obs, reward).truncated);
  EXPECT_TRUE(env.step(0, obs, reward).truncated);
}

TEST(DstOptions, TreasureOnTheLastAllowedStepIsBothTerminatedAndTruncated) {
  BuiltinOptions options;
  options.max_steps = 1;
  DeepSeaTreasure env(DstVariant::convex, options);
  double obs[2], reward[2];
  env.reset(0, obs);
  const StepOutcome outcome = env.step(1, obs, reward);  // down onto the 0.7 treasure
  EXPECT_TRUE(outcome.terminated);
  EXPECT_TRUE(outcome.truncated);
  EXPECT_DOUBLE_EQ(reward[0], 0.7);
}

}  // namespace
}  // namespace mofb::core
