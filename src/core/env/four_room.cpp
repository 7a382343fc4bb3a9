#include "core/env/four_room.h"

#include <string>
#include <vector>

namespace mofb::core {
namespace {

// Transcribed from MO-Gymnasium 1.3.2's MAZE: '#' barrier, 'S' initial state, 'G' goal,
// '1' '2' '3' shapes (blue square, green triangle, red circle), '.' empty.
const char* const kLayout[13] = {
    "1....2#.....G", "......#......", "......1......", ".............", "......#......",
    "2....3#......", "##3.#####.1##", "......#2....3", "......#......", ".............",
    "......2......", "......#......", "S.....#3....1",
};

GridMap make_four_room() {
  GridMap map;
  map.name = "four-room";
  map.rows = 13;
  map.cols = 13;
  map.walls.assign(13 * 13, 0);
  map.step_reward = {0.0, 0.0, 0.0};
  map.objective_names = {"blue_square", "green_triangle", "red_circle"};
  // LEFT, UP, RIGHT, DOWN.
  const int moves[4][2] = {{0, -1}, {-1, 0}, {0, 1}, {1, 0}};
  map.set_moves(moves);
  map.max_steps = 200;
  // Below zero, so that a front that collects some shapes but not all three kinds still has a
  // volume (with [0, 0, 0] any point with a zero coordinate counts for nothing).
  map.hypervolume_reference = {-1.0, -1.0, -1.0};
  map.row_scale = 12.0;
  map.col_scale = 12.0;
  // MO-Gymnasium numbers the shapes column by column (its scan is `for c: for r:`), and the
  // observation's flags follow that numbering.
  for (int col = 0; col < 13; ++col) {
    for (int row = 0; row < 13; ++row) {
      const char cell = kLayout[row][col];
      if (cell == '#') map.walls[map.cell(row, col)] = 1;
      if (cell == 'S') {
        map.start_row = row;
        map.start_col = col;
      }
      if (cell >= '1' && cell <= '3') {
        GridObject item{row, col, {0.0, 0.0, 0.0}, false};
        item.reward[cell - '1'] = 1.0;
        map.objects.push_back(item);
      }
    }
  }
  for (int row = 0; row < 13; ++row) {
    for (int col = 0; col < 13; ++col) {
      if (kLayout[row][col] == 'G') map.objects.push_back({row, col, {1.0, 1.0, 1.0}, true});
    }
  }
  map.finalize();
  return map;
}

}  // namespace

std::shared_ptr<const GridMap> four_room_map() {
  static const auto map = std::make_shared<const GridMap>(make_four_room());
  return map;
}

}  // namespace mofb::core
