// The exact grid-world solver (core/env/grid_front.h) against brute force: every action
// sequence of small mazes and of small random item worlds, undiscounted and discounted.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "brute_force_front.h"
#include "core/env/grid_front.h"
#include "core/env/grid_world.h"
#include "core/env/maze.h"
#include "core/env/registry.h"
#include "core/util/random.h"
#include "core_errors.h"

namespace mofb::core {
namespace {

std::string describe(const PointSet& front) {
  std::string text;
  for (std::size_t i = 0; i < front.size(); ++i) {
    text += "[";
    for (std::size_t j = 0; j < front.dim; ++j)
      text += (j ? ", " : "") + std::to_string(front.point(i)[j]);
    text += "] ";
  }
  return text;
}

void expect_solver_matches_brute_force(const std::shared_ptr<const GridMap>& map, double gamma) {
  GridWorld env(map, {});
  const PointSet exact = exact_grid_front(*map, gamma, map->max_steps);
  const PointSet brute = test::brute_force_front(env, gamma, static_cast<int>(map->max_steps));
  EXPECT_TRUE(test::same_front(exact, brute, 1e-9))
      << map->name << " gamma " << gamma << "\nsolver:      " << describe(exact)
      << "\nbrute force: " << describe(brute);
  EXPECT_GE(exact.size(), 1u);
}

class SmallMazes : public ::testing::TestWithParam<const char*> {};

TEST_P(SmallMazes, SolverEqualsBruteForce) {
  const auto map = make_maze(parse_maze_id(GetParam()));
  for (double gamma : {1.0, 0.9}) expect_solver_matches_brute_force(map, gamma);
}

INSTANTIATE_TEST_SUITE_P(Ids, SmallMazes,
                         ::testing::Values("maze-4x4-k2-h7-s0", "maze-4x4-k2-h7-s1",
                                           "maze-4x4-k2-n4-h7-s2", "maze-4x5-k3-n3-h7-s0",
                                           "maze-4x5-k3-n4-w30-h7-s5", "maze-5x4-k4-n5-w10-h7-s9",
                                           "maze-3x6-k6-n4-h7-s4"));

// A small world with items (collected once, no step cost) and a terminal goal, drawn from
// `seed`: 3 x 4 cells, 15 % walls, 4 items each rewarding 1 in one of 3 objectives, a goal
// rewarding [0.5, 0.5, 0.5], an 8-step limit.
std::shared_ptr<const GridMap> random_item_world(std::uint64_t seed) {
  RandomStream stream(seed, 1000);
  GridMap map;
  map.name = "items-" + std::to_string(seed);
  map.rows = 3;
  map.cols = 4;
  map.walls.assign(12, 0);
  map.step_reward = {0.0, 0.0, 0.0};
  map.objective_names = {"a", "b", "c"};
  const int moves[4][2] = {{0, -1}, {-1, 0}, {0, 1}, {1, 0}};
  map.set_moves(moves);
  map.max_steps = 8;
  map.start_row = static_cast<int>(stream.below(3));
  map.start_col = static_cast<int>(stream.below(4));
  std::vector<std::size_t> free_cells;
  for (std::size_t cell = 0; cell < 12; ++cell) {
    if (cell == map.cell(map.start_row, map.start_col)) continue;
    if (stream.uniform() < 0.15) {
      map.walls[cell] = 1;
    } else {
      free_cells.push_back(cell);
    }
  }
  for (int i = 0; i < 5 && !free_cells.empty(); ++i) {
    const std::size_t pick = stream.below(free_cells.size());
    const std::size_t cell = free_cells[pick];
    free_cells.erase(free_cells.begin() + static_cast<std::ptrdiff_t>(pick));
    GridObject object{
        static_cast<int>(cell / 4), static_cast<int>(cell % 4), {0.0, 0.0, 0.0}, i == 4};
    if (object.terminal) {
      object.reward = {0.5, 0.5, 0.5};
    } else {
      object.reward[stream.below(3)] = 1.0;
    }
    map.objects.push_back(object);
  }
  map.finalize();
  return std::make_shared<const GridMap>(std::move(map));
}

TEST(GridFront, ItemWorldsEqualBruteForce) {
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const auto map = random_item_world(seed);
    for (double gamma : {1.0, 0.8}) expect_solver_matches_brute_force(map, gamma);
  }
}

TEST(GridFront, RefusesWhatItCannotSolveExactly) {
  GridMap map = *random_item_world(0);
  map.step_reward = {0.0, 0.0, -1.0};  // items together with a step cost
  expect_error(ErrorKind::not_supported, [&] { exact_grid_front(map, 0.9, 8); });
  map.step_reward = {0.0, 0.0, 1.0};  // a positive step reward
  expect_error(ErrorKind::not_supported, [&] { exact_grid_front(map, 0.9, 8); });
  const auto maze = make_maze(parse_maze_id("maze-4x4-k2-s0"));
  expect_error(ErrorKind::invalid_argument, [&] { exact_grid_front(*maze, 0.0, 8); });
  expect_error(ErrorKind::invalid_argument, [&] { exact_grid_front(*maze, 1.5, 8); });
  expect_error(ErrorKind::invalid_argument, [&] { exact_grid_front(*maze, 0.9, 0); });
}

// The front of a larger maze: one point per reachable treasure at most, each the treasure's
// value discounted over its walking distance.
TEST(GridFront, LargeMazeFrontHasOnePointPerTreasureAtMost) {
  BuiltinOptions options;
  const auto env = make_builtin("maze-64x64-k2-n16-w25-s1", options);
  const PointSet front = env->reference_front(1.0);
  EXPECT_GE(front.size(), 8u);
  EXPECT_LE(front.size(), 16u);
  for (std::size_t i = 0; i < front.size(); ++i) {
    EXPECT_GT(front.point(i)[0], 0.0);
    EXPECT_LT(front.point(i)[1], 0.0);
    EXPECT_GE(front.point(i)[1], -static_cast<double>(env->spec().max_steps));
  }
}

}  // namespace
}  // namespace mofb::core
