#include "core/env/reference_front.h"

#include <cmath>
#include <string>

#include "core/pareto/dominance.h"
#include "core/util/error.h"

namespace mofb::core {

void check_discount(double gamma) {
  require(std::isfinite(gamma) && gamma > 0.0 && gamma <= 1.0, ErrorKind::invalid_argument,
          "gamma must be in (0, 1], got " + std::to_string(gamma));
}

double discount_power(double gamma, int k) { return std::pow(gamma, k); }

double discounted_step_count(double gamma, int n) {
  double total = 0.0;
  for (int i = 0; i < n; ++i) total += std::pow(gamma, i);
  return total;
}

PointSet project_objectives(const PointSet& points, const std::vector<std::size_t>& objectives) {
  if (objectives.empty()) return points;
  std::vector<bool> seen(points.dim, false);
  for (std::size_t index : objectives) {
    require(index < points.dim, ErrorKind::out_of_range,
            "objectives: index " + std::to_string(index) + " is out of range [0, " +
                std::to_string(points.dim) + ")");
    require(!seen[index], ErrorKind::invalid_argument,
            "objectives: index " + std::to_string(index) + " is repeated");
    seen[index] = true;
  }
  PointSet projected(objectives.size());
  projected.values.reserve(points.size() * objectives.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t index : objectives) projected.values.push_back(points.point(i)[index]);
  }
  return projected;
}

PointSet reference_front(const Environment& env, double gamma,
                         const std::vector<std::size_t>& objectives, bool nondominated_only) {
  PointSet front = project_objectives(env.reference_front(gamma), objectives);
  return nondominated_only ? nondominated(front) : front;
}

}  // namespace mofb::core
