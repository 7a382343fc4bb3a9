// Quality indicators of an approximate Pareto front (every objective maximised); see
// include/mofb/pareto.h for the definitions. Arguments are validated by the caller (src/capi)
// except where noted.
#pragma once

#include <cstddef>

#include "point_set.h"

namespace mofb::core {

// Inverted generational distance: mean over reference points of the Euclidean distance to the
// nearest front point. +infinity for an empty front.
double igd(const PointSet& front, const PointSet& reference);

// IGD+ for maximisation: the distance counts only the shortfall max(r_i - a_i, 0).
double igd_plus(const PointSet& front, const PointSet& reference);

// Expected utility metric under linear utilities: mean over weights of max over front of w.a.
double expected_utility(const PointSet& front, const PointSet& weights);

// Maximum utility loss of front against reference over the weights.
double maximum_utility_loss(const PointSet& front, const PointSet& reference,
                            const PointSet& weights);

// PGMORL sparsity: squared gaps of each objective's sorted values, summed, over (n - 1).
double sparsity(const PointSet& points);

// Number of distinct non-dominated points.
std::size_t cardinality(const PointSet& points);

// Reference points matched by some front point within tolerance in every coordinate.
std::size_t recovered_count(const PointSet& front, const PointSet& reference, double tolerance);

}  // namespace mofb::core
