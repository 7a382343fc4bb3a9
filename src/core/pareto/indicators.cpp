#include "core/pareto/indicators.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/pareto/dominance.h"
#include "core/util/error.h"

namespace mofb::core {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The callers (src/capi) validate the arguments; these guards only catch a broken caller
// before it reads out of bounds.
void require_same_dim(const PointSet& a, const PointSet& b, const char* what) {
  require(a.dim == b.dim, ErrorKind::out_of_range,
          std::string(what) + ": point sets of " + std::to_string(a.dim) + " and " +
              std::to_string(b.dim) + " objectives");
}

void require_non_empty(const PointSet& set, const char* what, const char* name) {
  require(!set.empty(), ErrorKind::out_of_range, std::string(what) + ": empty " + name);
}

double squared_distance(const double* a, const double* b, std::size_t dim) {
  double sum = 0.0;
  for (std::size_t i = 0; i < dim; ++i) {
    const double gap = a[i] - b[i];
    sum += gap * gap;
  }
  return sum;
}

// Only the amount by which the front point a falls short of the reference point r counts.
double squared_shortfall(const double* r, const double* a, std::size_t dim) {
  double sum = 0.0;
  for (std::size_t i = 0; i < dim; ++i) {
    const double gap = std::max(r[i] - a[i], 0.0);
    sum += gap * gap;
  }
  return sum;
}

using SquaredDistance = double (*)(const double*, const double*, std::size_t);

// Mean over reference points of the distance to the nearest front point. The minimum is taken
// over squared distances: sqrt is monotone, so one sqrt per reference point suffices.
double mean_nearest_distance(const PointSet& front, const PointSet& reference,
                             SquaredDistance squared) {
  if (front.empty()) return kInfinity;
  double total = 0.0;
  for (std::size_t r = 0; r < reference.size(); ++r) {
    double nearest = kInfinity;
    for (std::size_t a = 0; a < front.size(); ++a) {
      nearest = std::min(nearest, squared(reference.point(r), front.point(a), front.dim));
    }
    total += std::sqrt(nearest);
  }
  return total / static_cast<double>(reference.size());
}

double dot(const double* w, const double* v, std::size_t dim) {
  double sum = 0.0;
  for (std::size_t i = 0; i < dim; ++i) sum += w[i] * v[i];
  return sum;
}

// max over the set of w . v; -infinity for an empty set.
double best_utility(const double* w, const PointSet& set) {
  double best = -kInfinity;
  for (std::size_t i = 0; i < set.size(); ++i) best = std::max(best, dot(w, set.point(i), set.dim));
  return best;
}

bool within_tolerance(const double* a, const double* r, std::size_t dim, double tolerance) {
  for (std::size_t i = 0; i < dim; ++i) {
    if (!(std::fabs(a[i] - r[i]) <= tolerance)) return false;
  }
  return true;
}

}  // namespace

double igd(const PointSet& front, const PointSet& reference) {
  require_same_dim(front, reference, "igd");
  require_non_empty(reference, "igd", "reference front");
  return mean_nearest_distance(front, reference, squared_distance);
}

double igd_plus(const PointSet& front, const PointSet& reference) {
  require_same_dim(front, reference, "igd_plus");
  require_non_empty(reference, "igd_plus", "reference front");
  return mean_nearest_distance(front, reference, squared_shortfall);
}

double expected_utility(const PointSet& front, const PointSet& weights) {
  require_same_dim(front, weights, "expected_utility");
  require_non_empty(front, "expected_utility", "front");
  require_non_empty(weights, "expected_utility", "weight set");
  double total = 0.0;
  for (std::size_t w = 0; w < weights.size(); ++w) total += best_utility(weights.point(w), front);
  return total / static_cast<double>(weights.size());
}

// An empty front has no utility under any weight, so its loss is +infinity (as its IGD is).
double maximum_utility_loss(const PointSet& front, const PointSet& reference,
                            const PointSet& weights) {
  require_same_dim(front, reference, "maximum_utility_loss");
  require_same_dim(front, weights, "maximum_utility_loss");
  require_non_empty(reference, "maximum_utility_loss", "reference front");
  require_non_empty(weights, "maximum_utility_loss", "weight set");
  if (front.empty()) return kInfinity;
  double worst = -kInfinity;
  for (std::size_t w = 0; w < weights.size(); ++w) {
    const double* weight = weights.point(w);
    worst = std::max(worst, best_utility(weight, reference) - best_utility(weight, front));
  }
  return worst;
}

double sparsity(const PointSet& points) {
  const std::size_t n = points.size();
  if (n < 2) return 0.0;
  std::vector<double> column(n);
  double total = 0.0;
  for (std::size_t j = 0; j < points.dim; ++j) {
    for (std::size_t i = 0; i < n; ++i) column[i] = points.point(i)[j];
    std::sort(column.begin(), column.end());
    for (std::size_t i = 1; i < n; ++i) {
      const double gap = column[i] - column[i - 1];
      total += gap * gap;
    }
  }
  return total / static_cast<double>(n - 1);
}

std::size_t cardinality(const PointSet& points) { return nondominated_indices(points).size(); }

std::size_t recovered_count(const PointSet& front, const PointSet& reference, double tolerance) {
  require_same_dim(front, reference, "recovered_count");
  require(tolerance >= 0.0, ErrorKind::invalid_argument,
          "recovered_count: the tolerance must be >= 0");
  std::size_t recovered = 0;
  for (std::size_t r = 0; r < reference.size(); ++r) {
    for (std::size_t a = 0; a < front.size(); ++a) {
      if (within_tolerance(front.point(a), reference.point(r), front.dim, tolerance)) {
        ++recovered;
        break;
      }
    }
  }
  return recovered;
}

}  // namespace mofb::core
