// Procedural mazes: id parsing and its errors, deterministic generation, connectivity, the
// treasures' placement and values, and seeds that cannot produce a maze.
#include <gtest/gtest.h>

#include <deque>
#include <set>
#include <string>
#include <vector>

#include "core/env/maze.h"
#include "core/env/registry.h"
#include "core_errors.h"

namespace mofb::core {
namespace {

TEST(MazeId, ParsesRequiredAndOptionalTokens) {
  MazeParams p = parse_maze_id("maze-16x12-k3-s7");
  EXPECT_EQ(p.rows, 16);
  EXPECT_EQ(p.cols, 12);
  EXPECT_EQ(p.objectives, 3);
  EXPECT_EQ(p.seed, 7u);
  EXPECT_EQ(p.treasures, 0);
  EXPECT_EQ(p.wall_percent, 20);
  EXPECT_EQ(p.horizon, 0u);
  p = parse_maze_id("maze-64x64-k6-n16-w35-h300-s18446744073709551615");
  EXPECT_EQ(p.treasures, 16);
  EXPECT_EQ(p.wall_percent, 35);
  EXPECT_EQ(p.horizon, 300u);
  EXPECT_EQ(p.seed, 18446744073709551615ull);
  // Canonical ids drop default-valued tokens and put the seed last.
  EXPECT_EQ(maze_id(parse_maze_id("maze-8x8-s3-w20-k2")), "maze-8x8-k2-s3");
  EXPECT_EQ(maze_id(parse_maze_id("maze-8x8-k2-h32-s3")), "maze-8x8-k2-s3");
  EXPECT_EQ(maze_id(parse_maze_id("maze-8x8-k2-h40-n4-s3")), "maze-8x8-k2-n4-h40-s3");
}

TEST(MazeId, BadIdsNameTheParameter) {
  struct Case {
    const char* id;
    ErrorKind kind;
    const char* names;
  };
  const Case cases[] = {
      {"maze-16-k3-s1", ErrorKind::invalid_argument, "size"},
      {"maze-16xa-k3-s1", ErrorKind::invalid_argument, "size"},
      {"maze-2x16-k3-s1", ErrorKind::out_of_range, "rows"},
      {"maze-16x129-k3-s1", ErrorKind::out_of_range, "cols"},
      {"maze-16x16-k1-s1", ErrorKind::out_of_range, "k (objectives)"},
      {"maze-16x16-k7-s1", ErrorKind::out_of_range, "k (objectives)"},
      {"maze-16x16-k3-n0-s1", ErrorKind::out_of_range, "n (treasures)"},
      {"maze-16x16-k3-n33-s1", ErrorKind::out_of_range, "n (treasures)"},
      {"maze-16x16-k3-w71-s1", ErrorKind::out_of_range, "w (wall percent)"},
      {"maze-16x16-k3-h0-s1", ErrorKind::out_of_range, "h (horizon)"},
      {"maze-16x16-s1", ErrorKind::invalid_argument, "k (objectives) is missing"},
      {"maze-16x16-k3", ErrorKind::invalid_argument, "s (seed) is missing"},
      {"maze-16x16-k3-k2-s1", ErrorKind::invalid_argument, "given twice"},
      {"maze-16x16-k3-q2-s1", ErrorKind::invalid_argument, "unknown token"},
      {"maze-16x16-k3-s", ErrorKind::invalid_argument, "'s'"},
      {"maze-16x16-k3-s-1", ErrorKind::invalid_argument, "token"},
      {"maze-16x16-k3-s99999999999999999999", ErrorKind::invalid_argument, "token"},
  };
  for (const Case& c : cases) {
    const std::string message = error_message(c.kind, [&] { make_builtin(c.id, {}); });
    EXPECT_NE(message.find(c.names), std::string::npos) << c.id << ": " << message;
    EXPECT_NE(message.find(c.id), std::string::npos) << c.id << ": " << message;
  }
}

TEST(Maze, SeedsThatCannotProduceAMazeSaySo) {
  // A 3x3 grid has no cell 8 steps away, so 8 treasures at distinct distances cannot fit.
  std::string message =
      error_message(ErrorKind::invalid_argument, [] { make_builtin("maze-3x3-k2-n8-s0", {}); });
  EXPECT_NE(message.find("seed 0 cannot produce"), std::string::npos) << message;
  // 70% walls on a small grid leave the start walled in.
  message =
      error_message(ErrorKind::invalid_argument, [] { make_builtin("maze-6x6-k2-n5-w70-s1", {}); });
  EXPECT_NE(message.find("lower w"), std::string::npos) << message;
}

// Walking distances from the start on the generated layout (walls block; nothing absorbs).
std::vector<int> walking_distances(const GridMap& map) {
  std::vector<int> distance(map.walls.size(), -1);
  std::deque<std::size_t> queue{map.cell(map.start_row, map.start_col)};
  distance[queue.front()] = 0;
  const int deltas[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  while (!queue.empty()) {
    const std::size_t cell = queue.front();
    queue.pop_front();
    for (const auto& d : deltas) {
      const int r = static_cast<int>(cell / map.cols) + d[0],
                c = static_cast<int>(cell % map.cols) + d[1];
      if (!map.inside(r, c) || map.is_wall(r, c) || distance[map.cell(r, c)] >= 0) continue;
      distance[map.cell(r, c)] = distance[cell] + 1;
      queue.push_back(map.cell(r, c));
    }
  }
  return distance;
}

class MazeLayouts : public ::testing::TestWithParam<const char*> {};

TEST_P(MazeLayouts, ConnectedDeterministicAndTreasuresSpreadOut) {
  const MazeParams params = parse_maze_id(GetParam());
  const auto map = make_maze(params);
  const auto again = make_maze(params);
  EXPECT_EQ(map->walls, again->walls);
  ASSERT_EQ(map->objects.size(), again->objects.size());
  for (std::size_t i = 0; i < map->objects.size(); ++i) {
    EXPECT_EQ(map->objects[i].reward, again->objects[i].reward);
  }
  const std::vector<int> distance = walking_distances(*map);
  for (std::size_t cell = 0; cell < map->walls.size(); ++cell) {
    EXPECT_EQ(map->walls[cell] == 0, distance[cell] >= 0)
        << "cell " << cell << " is open but cut off";
  }
  EXPECT_EQ(map->num_items(), 0u);  // every treasure is terminal
  std::set<int> distances;
  double previous_value = 0.0;
  for (const GridObject& treasure : map->objects) {
    EXPECT_TRUE(treasure.terminal);
    const int d = distance[map->cell(treasure.row, treasure.col)];
    EXPECT_GT(d, 0);
    EXPECT_LE(d, static_cast<int>(map->max_steps));
    distances.insert(d);
    double value = 0.0;
    for (std::size_t j = 0; j + 1 < treasure.reward.size(); ++j) value += treasure.reward[j];
    EXPECT_EQ(treasure.reward.back(), 0.0);   // the time objective gets no treasure
    EXPECT_GE(value, previous_value - 0.05);  // values grow with distance (up to rounding)
    previous_value = value;
  }
  EXPECT_EQ(distances.size(), map->objects.size());  // distinct distances
  EXPECT_EQ(map->step_reward.back(), -1.0);
  EXPECT_EQ(map->objective_names.back(), "time");
}

INSTANTIATE_TEST_SUITE_P(Ids, MazeLayouts,
                         ::testing::Values("maze-4x4-k2-s0", "maze-8x8-k3-s7",
                                           "maze-16x16-k4-n12-w30-s3", "maze-32x24-k6-s11",
                                           "maze-64x64-k2-n16-w25-s1"));

TEST(Maze, DifferentSeedsGiveDifferentLayouts) {
  EXPECT_NE(make_maze(parse_maze_id("maze-16x16-k2-s1"))->walls,
            make_maze(parse_maze_id("maze-16x16-k2-s2"))->walls);
}

TEST(Maze, EnvironmentSpecAndEpisode) {
  BuiltinOptions options;
  options.obs_mode = ObsMode::scaled;
  const auto env = make_builtin("maze-8x10-k3-s5", options);
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "maze-8x10-k3-s5");
  EXPECT_EQ(spec.obs_dim, 2u);
  EXPECT_EQ(spec.reward_dim, 3u);
  EXPECT_EQ(spec.max_steps, 36u);
  EXPECT_EQ(spec.obs_high[0], 1.0);
  EXPECT_EQ(spec.obs_high[1], 1.0);
  EXPECT_EQ(spec.reward_low[2], -1.0);
  EXPECT_EQ(env->hypervolume_reference(), (std::vector<double>{0.0, 0.0, -36.0}));
  std::vector<double> obs(2), reward(3);
  env->reset(0, obs.data());
  EXPECT_EQ(obs, (std::vector<double>{0.0, 0.0}));
  env->step(0, obs.data(), reward.data());  // up from the top row: stays
  EXPECT_EQ(obs, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(reward, (std::vector<double>{0.0, 0.0, -1.0}));
  const auto clone = env->clone();
  EXPECT_EQ(clone->spec().name, spec.name);
}

}  // namespace
}  // namespace mofb::core
