// Four-Room against its reference data (tests/data/refdata/four_room.json, transcribed from
// MO-Gymnasium 1.3.2): the spec, the item numbering, long random walks compared step by step
// with a model built from the JSON, walls and borders, items, the goal, truncation, and the
// exact front's invariants.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/env/four_room.h"
#include "core/env/grid_world.h"
#include "core/env/registry.h"
#include "core/pareto/dominance.h"
#include "core/util/random.h"
#include "refdata.h"

namespace mofb::core {
namespace {

using test::four_room_refdata;
using Cell = std::pair<int, int>;

// MO-Gymnasium's FourRoom.step(), re-derived from the JSON alone.
class FourRoomReference {
 public:
  FourRoomReference() {
    const auto& data = four_room_refdata();
    maze_ = data["maze"].get<std::vector<std::string>>();
    for (int c = 0; c < 13; ++c) {  // shape ids: column by column
      for (int r = 0; r < 13; ++r) {
        const char k = maze_[r][c];
        if (k >= '0' && k <= '9') shape_id_[{r, c}] = static_cast<int>(shape_id_.size());
        if (k == '_') start_ = {r, c};
      }
    }
    collected_.assign(shape_id_.size(), 0);
  }

  std::size_t shapes() const { return shape_id_.size(); }
  Cell start() const { return start_; }
  int shape_id(Cell c) const {
    auto it = shape_id_.find(c);
    return it == shape_id_.end() ? -1 : it->second;
  }
  char code(Cell c) const { return maze_[c.first][c.second]; }

  void reset() {
    cell_ = start_;
    collected_.assign(shape_id_.size(), 0);
  }

  // Returns the reward and sets `terminated`.
  std::vector<double> step(int action, bool& terminated) {
    const auto& delta = four_room_refdata()["action_delta_row_col"][std::to_string(action)];
    const Cell target = {cell_.first + delta[0].get<int>(), cell_.second + delta[1].get<int>()};
    std::vector<double> reward(3, 0.0);
    terminated = false;
    if (target.first < 0 || target.first >= 13 || target.second < 0 || target.second >= 13)
      return reward;
    if (code(target) == 'X') return reward;
    cell_ = target;
    if (code(target) == 'G') {
      terminated = true;
      return four_room_refdata()["goal_reward"].get<std::vector<double>>();
    }
    const int id = shape_id(target);
    if (id >= 0 && collected_[id] == 0) {
      collected_[id] = 1;
      reward[four_room_refdata()["shape_reward_index"][std::string(1, code(target))].get<int>()] =
          1.0;
    }
    return reward;
  }

  std::vector<double> observation() const {
    std::vector<double> obs = {static_cast<double>(cell_.first), static_cast<double>(cell_.second)};
    for (int flag : collected_) obs.push_back(flag);
    return obs;
  }

 private:
  std::vector<std::string> maze_;
  std::map<Cell, int> shape_id_;
  Cell start_{}, cell_{};
  std::vector<int> collected_;
};

std::unique_ptr<Environment> make_four_room(ObsMode mode = ObsMode::raw) {
  BuiltinOptions options;
  options.obs_mode = mode;
  return make_builtin("four-room-v0", options);
}

TEST(FourRoom, SpecFollowsTheSource) {
  const auto env = make_four_room();
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "four-room");
  EXPECT_EQ(spec.obs_dim, 14u);  // [row, col] + 12 flags
  EXPECT_EQ(spec.num_actions, 4u);
  EXPECT_EQ(spec.reward_dim, 3u);
  EXPECT_EQ(spec.max_steps, four_room_refdata()["max_episode_steps"].get<std::uint32_t>());
  EXPECT_EQ(spec.obs_high[0], 12.0);
  EXPECT_EQ(spec.obs_high[1], 12.0);
  for (std::size_t i = 2; i < 14; ++i) EXPECT_EQ(spec.obs_high[i], 1.0);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(spec.reward_low[j], 0.0);
    EXPECT_EQ(spec.reward_high[j], 1.0);
  }
  EXPECT_TRUE(env->deterministic());
  EXPECT_STREQ(canonical_builtin_id("four-room-v0"), "four-room");
}

TEST(FourRoom, ItemsAreNumberedColumnByColumnAsTheSourceDoes) {
  const FourRoomReference model;
  const GridMap& map = *four_room_map();
  ASSERT_EQ(map.num_items(), model.shapes());
  for (std::size_t i = 0; i < map.objects.size(); ++i) {
    const GridObject& object = map.objects[i];
    if (object.terminal) {
      EXPECT_EQ(model.code({object.row, object.col}), 'G');
      continue;
    }
    EXPECT_EQ(map.item_slot[i], model.shape_id({object.row, object.col}))
        << object.row << "," << object.col;
  }
}

// 400 episodes of uniformly random actions, every step compared with the model: positions,
// flags, rewards, termination and the 200-step truncation.
TEST(FourRoom, RandomWalksMatchTheSourceStepByStep) {
  const auto env = make_four_room();
  FourRoomReference model;
  RandomStream actions(2026, 0);
  std::vector<double> obs(14), reward(3);
  int goals = 0, truncations = 0, collections = 0;
  for (int episode = 0; episode < 400; ++episode) {
    env->reset(episode, obs.data());
    model.reset();
    ASSERT_EQ(obs, model.observation());
    for (int t = 1;; ++t) {
      const int action = static_cast<int>(actions.below(4));
      const StepOutcome outcome = env->step(action, obs.data(), reward.data());
      bool terminated = false;
      const std::vector<double> expected = model.step(action, terminated);
      ASSERT_EQ(reward, expected) << "episode " << episode << " step " << t;
      ASSERT_EQ(obs, model.observation()) << "episode " << episode << " step " << t;
      ASSERT_EQ(outcome.terminated, terminated);
      ASSERT_EQ(outcome.truncated, t == 200);
      collections += (reward[0] + reward[1] + reward[2] == 1.0) ? 1 : 0;
      if (outcome.terminated || outcome.truncated) {
        goals += outcome.terminated ? 1 : 0;
        truncations += outcome.truncated ? 1 : 0;
        break;
      }
    }
  }
  // The walks exercise every kind of step.
  EXPECT_GT(collections, 100);
  EXPECT_GT(truncations, 100);
  EXPECT_EQ(goals + truncations, 400);
}

// Scripted: bump the left border and the wall, collect a shape, re-enter it, reach the goal.
TEST(FourRoom, WallsBordersItemsAndTheGoal) {
  const auto env = make_four_room();
  std::vector<double> obs(14), reward(3);
  env->reset(0, obs.data());
  EXPECT_EQ(obs[0], 12.0);
  EXPECT_EQ(obs[1], 0.0);
  const int LEFT = 0, UP = 1, RIGHT = 2, DOWN = 3;
  StepOutcome outcome = env->step(LEFT, obs.data(), reward.data());  // border
  EXPECT_EQ((std::vector<double>{obs[0], obs[1]}), (std::vector<double>{12, 0}));
  outcome = env->step(DOWN, obs.data(), reward.data());  // border
  EXPECT_EQ(obs[0], 12.0);
  for (int i = 0; i < 5; ++i) env->step(RIGHT, obs.data(), reward.data());
  EXPECT_EQ(obs[1], 5.0);
  env->step(RIGHT, obs.data(), reward.data());  // (12, 6) is a wall
  EXPECT_EQ(obs[1], 5.0);
  // Up to row 10 and right into the green triangle at (10, 6).
  env->step(UP, obs.data(), reward.data());
  env->step(UP, obs.data(), reward.data());
  env->step(RIGHT, obs.data(), reward.data());
  EXPECT_EQ((std::vector<double>{obs[0], obs[1]}), (std::vector<double>{10, 6}));
  EXPECT_EQ(reward, (std::vector<double>{0, 1, 0}));
  const int flags = [&] {
    int n = 0;
    for (int i = 2; i < 14; ++i) n += obs[i] == 1.0;
    return n;
  }();
  EXPECT_EQ(flags, 1);
  env->step(LEFT, obs.data(), reward.data());
  env->step(RIGHT, obs.data(), reward.data());  // collected already: nothing
  EXPECT_EQ(reward, (std::vector<double>{0, 0, 0}));
  // Through the right rooms to the goal at (0, 12): right to col 9, up through the doorway at
  // (6, 9), up to row 0, right to col 12.
  for (int i = 0; i < 3; ++i) env->step(RIGHT, obs.data(), reward.data());
  for (int i = 0; i < 10; ++i) outcome = env->step(UP, obs.data(), reward.data());
  EXPECT_EQ((std::vector<double>{obs[0], obs[1]}), (std::vector<double>{0, 9}));
  EXPECT_FALSE(outcome.terminated);
  for (int i = 0; i < 3; ++i) outcome = env->step(RIGHT, obs.data(), reward.data());
  EXPECT_TRUE(outcome.terminated);
  EXPECT_EQ(reward, (std::vector<double>{1, 1, 1}));
}

TEST(FourRoom, ScaledObservationsDivideThePositionBy12) {
  const auto env = make_four_room(ObsMode::scaled);
  std::vector<double> obs(14), reward(3);
  env->reset(0, obs.data());
  EXPECT_EQ(obs[0], 1.0);
  EXPECT_EQ(obs[1], 0.0);
  env->step(2, obs.data(), reward.data());
  EXPECT_DOUBLE_EQ(obs[1], 1.0 / 12.0);
  EXPECT_EQ(env->spec().obs_high[0], 1.0);
}

// Undiscounted, a 200-step episode can collect all 12 shapes and reach the goal: the front is
// the single point [5, 5, 5]. Discounted, every point is non-dominated, reachable in
// principle (each coordinate at most 5), and the front contains the quickest goal-only path
// (22 steps: gamma^21 [1, 1, 1]).
TEST(FourRoom, ExactFront) {
  const auto env = make_four_room();
  const PointSet undiscounted = env->reference_front(1.0);
  ASSERT_EQ(undiscounted.size(), 1u);
  EXPECT_EQ(std::vector<double>(undiscounted.values), (std::vector<double>{5, 5, 5}));
  const PointSet front = env->reference_front(0.99);
  EXPECT_GT(front.size(), 10u);
  EXPECT_EQ(nondominated(front).size(), front.size());
  for (std::size_t i = 0; i < front.size(); ++i) {
    for (std::size_t j = 0; j < 3; ++j) EXPECT_LE(front.point(i)[j], 5.0);
  }
}

}  // namespace
}  // namespace mofb::core
