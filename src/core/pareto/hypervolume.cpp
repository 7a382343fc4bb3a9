#include "core/pareto/hypervolume.h"

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "core/util/error.h"

namespace mofb::core {

namespace {

// Every point handled below has been translated by -ref, so the reference point is the origin
// and every coordinate is positive: the box [0, p] has volume prod_i p_i.
double box_volume(const double* p, std::size_t dim) {
  double volume = 1.0;
  for (std::size_t i = 0; i < dim; ++i) volume *= p[i];
  return volume;
}

enum class Relation { first_covers, second_dominates, neither };

// first_covers: a >= b everywhere (b adds nothing to a set holding a, duplicates included).
// second_dominates: b >= a everywhere and b != a.
Relation relate(const double* a, const double* b, std::size_t dim) {
  bool a_better = false;
  bool b_better = false;
  for (std::size_t i = 0; i < dim; ++i) {
    if (a[i] > b[i]) {
      a_better = true;
    } else if (a[i] < b[i]) {
      b_better = true;
    }
    if (a_better && b_better) return Relation::neither;
  }
  if (!b_better) return Relation::first_covers;
  return Relation::second_dominates;
}

void copy_row(double* to, const double* from, std::size_t dim) { std::copy(from, from + dim, to); }

// Keeps, in place, one copy of each non-dominated row among the first `count` rows and returns
// how many were kept. Their order is not preserved: every caller sorts afterwards.
std::size_t compact_nondominated(double* rows, std::size_t count, std::size_t dim) {
  std::size_t kept = 0;
  for (std::size_t c = 0; c < count; ++c) {
    const double* candidate = rows + c * dim;
    bool covered = false;
    std::size_t r = 0;
    while (r < kept) {
      double* incumbent = rows + r * dim;
      const Relation relation = relate(incumbent, candidate, dim);
      if (relation == Relation::first_covers) {
        covered = true;
        break;
      }
      if (relation == Relation::second_dominates) {
        // The kept rows are mutually non-dominated, so a candidate that beats one of them
        // cannot be covered by another: dropping the incumbent now is safe.
        --kept;
        if (r != kept) copy_row(incumbent, rows + kept * dim, dim);
        continue;
      }
      ++r;
    }
    if (covered) continue;
    if (kept != c) copy_row(rows + kept * dim, candidate, dim);
    ++kept;
  }
  return kept;
}

// The WFG recursion with one set of scratch buffers per number of objectives, allocated once:
// the sets seen at a level never hold more points than the input, so the recursion itself
// never allocates.
class WfgHypervolume {
 public:
  WfgHypervolume(std::size_t max_points, std::size_t dim) : levels_(dim + 1) {
    for (std::size_t d = 1; d <= dim; ++d) {
      levels_[d].rows.resize(max_points * d);
      levels_[d].sorted.resize(d >= 3 ? max_points * d : 0);
      levels_[d].order.resize(d >= 2 ? max_points : 0);
    }
  }

  // Where the caller writes the `dim`-objective input rows before calling volume(dim, n).
  double* input(std::size_t dim) { return levels_[dim].rows.data(); }

  // Hypervolume of the first n rows of input(dim), which must be positive and mutually
  // non-dominated.
  double volume(std::size_t dim, std::size_t n) {
    const double* rows = levels_[dim].rows.data();
    if (n == 0) return 0.0;
    if (dim == 1) return *std::max_element(rows, rows + n);
    if (n == 1) return box_volume(rows, dim);
    if (dim == 2) return sweep_two_objectives(n);
    return sum_of_slices(dim, n);
  }

 private:
  struct Level {
    std::vector<double> rows;    // the input set of this level
    std::vector<double> sorted;  // rows sorted ascending by the last objective
    std::vector<std::size_t> order;
  };

  // Sorted by the first objective in decreasing order, each point adds the strip between the
  // highest second objective seen so far and its own, with its own (smaller) width.
  double sweep_two_objectives(std::size_t n) {
    Level& level = levels_[2];
    const double* rows = level.rows.data();
    std::size_t* order = level.order.data();
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order, order + n,
              [rows](std::size_t a, std::size_t b) { return rows[2 * a] > rows[2 * b]; });
    double area = 0.0;
    double height = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double* p = rows + 2 * order[i];
      if (p[1] <= height) continue;
      area += p[0] * (p[1] - height);
      height = p[1];
    }
    return area;
  }

  void sort_by_last_objective(std::size_t dim, std::size_t n) {
    Level& level = levels_[dim];
    const double* rows = level.rows.data();
    std::size_t* order = level.order.data();
    const std::size_t last = dim - 1;
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order, order + n, [rows, dim, last](std::size_t a, std::size_t b) {
      return rows[a * dim + last] < rows[b * dim + last];
    });
    for (std::size_t i = 0; i < n; ++i) {
      copy_row(level.sorted.data() + i * dim, rows + order[i] * dim, dim);
    }
  }

  // Writes the projection onto the first dim - 1 objectives of the limit set
  // {min(p_k, p_j) : j > k} into the next level's input and returns its non-dominated size.
  std::size_t build_limit_set(std::size_t dim, std::size_t n, std::size_t k) {
    const double* sorted = levels_[dim].sorted.data();
    const double* p = sorted + k * dim;
    const std::size_t sub = dim - 1;
    double* out = levels_[sub].rows.data();
    std::size_t count = 0;
    for (std::size_t j = k + 1; j < n; ++j) {
      const double* q = sorted + j * dim;
      double* row = out + count * sub;
      for (std::size_t i = 0; i < sub; ++i) row[i] = std::min(p[i], q[i]);
      ++count;
    }
    return compact_nondominated(out, count, sub);
  }

  // With the points sorted ascending by the last objective, every limit-set point of p_k has
  // last coordinate p_k[last], so p_k's exclusive volume is a slab of that height:
  //   p_k[last] * (vol_{d-1}(p_k) - HV_{d-1}(projected limit set)).
  double sum_of_slices(std::size_t dim, std::size_t n) {
    sort_by_last_objective(dim, n);
    const std::size_t last = dim - 1;
    double total = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t limit_size = build_limit_set(dim, n, k);
      const double* p = levels_[dim].sorted.data() + k * dim;
      const double exclusive = box_volume(p, last) - volume(last, limit_size);
      total += p[last] * exclusive;
    }
    return total;
  }

  std::vector<Level> levels_;
};

bool strictly_dominates(const double* p, const double* ref, std::size_t dim) {
  for (std::size_t i = 0; i < dim; ++i) {
    if (!(p[i] > ref[i])) return false;
  }
  return true;
}

}  // namespace

double hypervolume(const PointSet& points, const std::vector<double>& ref) {
  const std::size_t dim = points.dim;
  require(ref.size() == dim, ErrorKind::out_of_range,
          "hypervolume: the reference point has " + std::to_string(ref.size()) +
              " coordinates but the points have " + std::to_string(dim));
  const std::size_t n = points.size();
  if (n == 0) return 0.0;

  WfgHypervolume wfg(n, dim);
  double* rows = wfg.input(dim);
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = points.point(i);
    if (!strictly_dominates(p, ref.data(), dim)) continue;
    double* row = rows + count * dim;
    for (std::size_t j = 0; j < dim; ++j) row[j] = p[j] - ref[j];
    ++count;
  }
  count = compact_nondominated(rows, count, dim);
  return wfg.volume(dim, count);
}

}  // namespace mofb::core
