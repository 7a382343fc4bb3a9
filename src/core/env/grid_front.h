// The exact Pareto front of a grid world (core/env/grid_world.h), by multi-objective dynamic
// programming.
//
// The world is deterministic, so its front is the non-dominated set of the returns of all
// action sequences of at most `horizon` steps (an episode may also end at a terminal cell).
// Returns are discounted as everywhere in libmofb: the reward of step t (t = 1, 2, ...) is
// weighted by gamma^(t-1).
//
// Rewards change only at events: entering an uncollected item or a terminal cell. Between
// events the agent walks, and a shortest walk is never worse (object rewards are >= 0, and
// reaching the same event later only discounts it more or costs more steps), so the solver
// works on the event graph: nodes are (cell of the last event, items collected), edges are
// breadth-first shortest walks in which uncollected items and terminal cells absorb. Each node
// keeps the labels (return so far, time) that no other label of that node dominates (a larger
// or equal return, reached no later). That pruning is exact only when the per-step reward is
// zero wherever items exist: with a step cost an earlier arrival can cost more after
// discounting, so such worlds (items together with a step cost) are refused. Worlds with
// terminal cells only may have any per-step reward <= 0 (each episode has one event).
#pragma once

#include <cstdint>

#include "core/env/grid_world.h"
#include "core/pareto/point_set.h"

namespace mofb::core {

// Throws Error(invalid_argument) for gamma outside (0, 1] or horizon 0, and
// Error(not_supported) for a world the solver cannot treat exactly (see above) or one with
// more than 20 items (the state space is 2^items).
PointSet exact_grid_front(const GridMap& map, double gamma, std::uint32_t horizon);

}  // namespace mofb::core
