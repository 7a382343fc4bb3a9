// Exact hypervolume for maximisation problems.
#pragma once

#include <vector>

#include "point_set.h"

namespace mofb::core {

// Lebesgue measure of the union of the boxes [ref, p] over the points p that strictly
// dominate ref in every objective (others contribute nothing), computed with the WFG
// algorithm (While, Bradstreet & Barone, IEEE TEVC 2012) and a sweep for two objectives.
// ref.size() must equal points.dim.
double hypervolume(const PointSet& points, const std::vector<double>& ref);

}  // namespace mofb::core
