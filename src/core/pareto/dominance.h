// Pareto dominance and non-dominated filtering (every objective maximised).
#pragma once

#include <cstddef>
#include <vector>

#include "point_set.h"

namespace mofb::core {

// a dominates b: a >= b everywhere and a > b somewhere.
bool dominates(const double* a, const double* b, std::size_t dim);

// Indices (ascending) of the points that no other point dominates, keeping only the first
// occurrence of duplicated points.
std::vector<std::size_t> nondominated_indices(const PointSet& points);

// The non-dominated subset, duplicates removed, in input order.
PointSet nondominated(const PointSet& points);

// The same set in decreasing lexicographic order, for large inputs: after sorting, a point can
// only be dominated by (or repeat) a point before it, so each point is compared with the kept
// points only, O(n log n + n * kept) against nondominated()'s O(n^2). The exact fronts' solvers
// filter hundreds of thousands of candidate returns with it.
PointSet nondominated_sorted(const PointSet& points);

}  // namespace mofb::core
