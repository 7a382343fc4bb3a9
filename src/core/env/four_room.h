// Four-Room (MO-Gymnasium 1.3.2's four-room-v0; see docs/environments.md).
//
// A 13 x 13 grid split into four rooms by walls with doorways (Barreto et al., "Successor
// Features for Transfer in Reinforcement Learning", NIPS 2017). Twelve items of three shapes
// (4 blue squares, 4 green triangles, 4 red circles) each reward +1 in their shape's objective
// the first time they are entered; the goal cell in the top-right corner rewards [1, 1, 1] and
// terminates. Actions 0..3 are left, up, right, down. The observation is [row, col] and one
// collected flag per item, items numbered column by column as MO-Gymnasium numbers them.
// Registered with a 200-step limit.
#pragma once

#include <memory>

#include "core/env/grid_world.h"

namespace mofb::core {

// The map (shared, immutable).
std::shared_ptr<const GridMap> four_room_map();

}  // namespace mofb::core
