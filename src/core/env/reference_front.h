// Reference Pareto fronts: the discounting rule of MO-Gymnasium's pareto_front(gamma), and the
// projection of a front onto a subset of objectives.
#pragma once

#include <cstddef>
#include <vector>

#include "core/env/environment.h"
#include "core/pareto/point_set.h"

namespace mofb::core {

// Throws Error(invalid_argument) unless gamma is in (0, 1].
void check_discount(double gamma);

// gamma^k.
double discount_power(double gamma, int k);

// 1 + gamma + ... + gamma^(n-1): the discounted cost of n steps of -1.
double discounted_step_count(double gamma, int n);

// The columns `objectives` (each < points.dim, no repeats) of every point, in that order.
// An empty list selects every objective.
PointSet project_objectives(const PointSet& points, const std::vector<std::size_t>& objectives);

// The environment's reference front at gamma, projected onto `objectives` and, when
// `nondominated_only`, filtered to its non-dominated points (first occurrences, in order).
PointSet reference_front(const Environment& env, double gamma,
                         const std::vector<std::size_t>& objectives, bool nondominated_only);

}  // namespace mofb::core
