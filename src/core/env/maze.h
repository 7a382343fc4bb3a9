// Procedural multi-objective mazes: Deep Sea Treasure generalised to any size, 2 to 6
// objectives and random walls, with an exact Pareto front (docs/environments.md).
//
// A maze is a rows x cols grid world (core/env/grid_world.h): the agent starts in the top-left
// corner and moves up, down, left, right (actions 0..3, as in Deep Sea Treasure); every step
// costs -1 in the last objective ("time"); `treasures` terminal cells each reward a vector over
// the first k - 1 objectives and end the episode. Treasures lie at distinct walking distances
// from the start, spread over the maze, and the farther a treasure the larger its value, so
// that reaching far treasures is what the front asks for. The exact front comes from
// core/env/grid_front.h.
//
// Ids: "maze-<rows>x<cols>-k<objectives>-s<seed>", with optional tokens before the seed:
// "-n<treasures>" (default min(10, the farthest distance)), "-w<wall percent>" (default 20) and
// "-h<horizon>" (the step limit, default 2 * (rows + cols)); e.g. "maze-16x16-k3-s7",
// "maze-64x64-k2-n16-w30-s1".
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/env/grid_world.h"

namespace mofb::core {

struct MazeParams {
  int rows = 0, cols = 0;     // each in [kMinSide, kMaxSide]
  int objectives = 0;         // k, in [2, 6]
  int treasures = 0;          // n, in [1, 32]; 0 = the default
  int wall_percent = 20;      // w, in [0, 70]
  std::uint32_t horizon = 0;  // h, in [1, 100000]; 0 = 2 * (rows + cols)
  std::uint64_t seed = 0;

  static constexpr int kMinSide = 3;
  static constexpr int kMaxSide = 128;
};

// Whether `id` names a maze ("maze-" prefix); parse_maze_id then tells if it is well-formed.
bool is_maze_id(const std::string& id);

// Parses a maze id. Throws Error(invalid_argument) for a malformed id and
// Error(out_of_range) for a parameter out of range, naming the parameter.
MazeParams parse_maze_id(const std::string& id);

// The canonical id of `params` (default-valued optional tokens omitted).
std::string maze_id(const MazeParams& params);

// Generates the maze (deterministic in the parameters). Walls are drawn independently with
// probability w %, cells cut off from the start become walls, and treasures are placed; a
// layout in which the treasures cannot all be placed is drawn again, up to 64 times. Throws
// Error(invalid_argument) naming the seed when no attempt succeeds (too many walls for the
// size, or more treasures than distinct distances).
std::shared_ptr<const GridMap> make_maze(const MazeParams& params);

}  // namespace mofb::core
