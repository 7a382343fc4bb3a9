#include "core/pareto/dominance.h"

#include <algorithm>
#include <numeric>

namespace mofb::core {

namespace {

enum class Comparison { dominates, equal, other };

// How a relates to b, in one pass over the coordinates.
Comparison compare(const double* a, const double* b, std::size_t dim) {
  bool better_somewhere = false;
  for (std::size_t i = 0; i < dim; ++i) {
    if (a[i] < b[i]) return Comparison::other;
    if (a[i] > b[i]) better_somewhere = true;
  }
  return better_somewhere ? Comparison::dominates : Comparison::equal;
}

// Point i is dropped if another point dominates it, or if it repeats an earlier point (so the
// first occurrence of a duplicate is the one kept).
bool is_kept(const PointSet& points, std::size_t i) {
  const std::size_t n = points.size();
  for (std::size_t j = 0; j < n; ++j) {
    if (j == i) continue;
    const Comparison c = compare(points.point(j), points.point(i), points.dim);
    if (c == Comparison::dominates) return false;
    if (c == Comparison::equal && j < i) return false;
  }
  return true;
}

}  // namespace

bool dominates(const double* a, const double* b, std::size_t dim) {
  return compare(a, b, dim) == Comparison::dominates;
}

std::vector<std::size_t> nondominated_indices(const PointSet& points) {
  std::vector<std::size_t> kept;
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (is_kept(points, i)) kept.push_back(i);
  }
  return kept;
}

PointSet nondominated(const PointSet& points) {
  PointSet result(points.dim);
  for (std::size_t i : nondominated_indices(points)) result.push_back(points.point(i));
  return result;
}

PointSet nondominated_sorted(const PointSet& points) {
  const std::size_t dim = points.dim;
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::lexicographical_compare(points.point(b), points.point(b) + dim, points.point(a),
                                        points.point(a) + dim);
  });
  PointSet kept(dim);
  for (std::size_t index : order) {
    const double* p = points.point(index);
    bool covered = false;  // some kept point is >= p everywhere: p is dominated or a repeat
    for (std::size_t k = kept.size(); k-- > 0 && !covered;) {
      covered = std::equal(p, p + dim, kept.point(k), [](double a, double b) { return a <= b; });
    }
    if (!covered) kept.push_back(p);
  }
  return kept;
}

}  // namespace mofb::core
