#include "core/pareto/weights.h"

#include <algorithm>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/util/error.h"
#include "core/util/random.h"

namespace mofb::core {

namespace {

double sequential_sum(const double* values, std::size_t count) {
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) sum += values[i];
  return sum;
}

// Index of the last positive coordinate; dim when there is none.
std::size_t last_positive(const double* weight, std::size_t dim) {
  for (std::size_t i = dim; i > 0; --i) {
    if (weight[i - 1] > 0.0) return i - 1;
  }
  return dim;
}

std::size_t largest(const double* weight, std::size_t dim) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < dim; ++i) {
    if (weight[i] > weight[best]) best = i;
  }
  return best;
}

// Fallback for rows whose last positive coordinate is below the rounding error of the sum of
// the others. Nudging the largest coordinate by one ulp at a time changes the sequential sum
// monotonically and by at most one ulp of the sum (every partial sum is at least as large as
// that coordinate), so the walk cannot step over 1.0. It takes a handful of steps.
void walk_largest_until_sum_is_one(double* weight, std::size_t dim) {
  constexpr int kMaxSteps = 1 << 12;
  const std::size_t i = largest(weight, dim);
  for (int step = 0; step < kMaxSteps; ++step) {
    const double sum = sequential_sum(weight, dim);
    if (sum == 1.0) return;
    weight[i] = std::nextafter(weight[i], sum < 1.0 ? 2.0 : 0.0);
  }
  throw Error(ErrorKind::internal, "close_sum_to_one: the row is too far from the simplex");
}

// Number of weights times dim must be addressable; kMaxWeights bounds the first factor only.
void require_storable(std::size_t num_weights, std::size_t dim, const char* what) {
  require(num_weights <= kMaxWeights, ErrorKind::out_of_range,
          std::string(what) + ": more than " + std::to_string(kMaxWeights) + " weights");
  require(num_weights == 0 || dim <= std::numeric_limits<std::size_t>::max() / num_weights,
          ErrorKind::out_of_range, std::string(what) + ": too many coordinates");
}

// Advances k to the next composition of its sum in lexicographic order; false after the last
// one, (H, 0, ..., 0). The successor moves one unit from the last non-zero part k_j (j >= 1)
// to k_{j-1} and puts what remains of k_j into the last part.
bool next_composition(std::vector<std::uint32_t>& k) {
  std::size_t j = k.size() - 1;
  while (j > 0 && k[j] == 0) --j;
  if (j == 0) return false;
  const std::uint32_t tail = k[j];
  k[j] = 0;
  ++k[j - 1];
  k.back() = tail - 1;
  return true;
}

}  // namespace

void close_sum_to_one(double* weight, std::size_t dim) {
  const std::size_t last = last_positive(weight, dim);
  require(last < dim, ErrorKind::internal, "close_sum_to_one: the row has no positive value");
  // Zeros after `last` do not change the sum, so the row sums to fl(prefix + weight[last]).
  // With 0 <= prefix < 1, weight[last] = fl(1 - prefix) makes that exactly 1: for
  // prefix >= 0.5 the subtraction is exact (Sterbenz), and otherwise its rounding error is at
  // most 2^-54, which the final addition rounds away (to 1.0, the even neighbour on a tie).
  const double prefix = sequential_sum(weight, last);
  if (prefix < 1.0) {
    weight[last] = 1.0 - prefix;
    return;
  }
  walk_largest_until_sum_is_one(weight, dim);
}

PointSet evenly_spaced_weights(std::size_t num_weights) {
  require(num_weights >= 2, ErrorKind::invalid_argument,
          "evenly_spaced_weights: need at least 2 weights");
  require(num_weights <= kMaxWeights, ErrorKind::out_of_range,
          "evenly_spaced_weights: more than " + std::to_string(kMaxWeights) + " weights");
  // The lattice's row i is (i / (n-1), fl(1 - i / (n-1))): close_sum_to_one rewrites the last
  // coordinate as 1 minus the first.
  return simplex_lattice(2, static_cast<std::uint32_t>(num_weights - 1));
}

std::size_t simplex_lattice_count(std::size_t dim, std::uint32_t divisions) {
  require(dim >= 1, ErrorKind::invalid_argument, "simplex_lattice: dim must be >= 1");
  require(divisions > 0 || dim == 1, ErrorKind::invalid_argument,
          "simplex_lattice: divisions must be >= 1 for more than one objective");
  if (divisions == 0) return 1;
  // count = C(divisions + i, i) after step i. It grows with i (by at least (i+1)/i), so the
  // loop stops after at most kMaxWeights steps, and every product stays below
  // kMaxWeights * (2^32 + kMaxWeights) < 2^64.
  std::size_t count = 1;
  for (std::size_t i = 1; i < dim; ++i) {
    count = count * (static_cast<std::size_t>(divisions) + i) / i;
    require(count <= kMaxWeights, ErrorKind::out_of_range,
            "simplex_lattice: more than " + std::to_string(kMaxWeights) + " weights");
  }
  return count;
}

PointSet simplex_lattice(std::size_t dim, std::uint32_t divisions) {
  const std::size_t count = simplex_lattice_count(dim, divisions);
  require_storable(count, dim, "simplex_lattice");
  PointSet weights(dim);
  weights.values.reserve(count * dim);
  if (dim == 1) {
    const double one = 1.0;
    weights.push_back(&one);
    return weights;
  }
  std::vector<std::uint32_t> k(dim, 0);
  k.back() = divisions;
  std::vector<double> row(dim);
  const double h = static_cast<double>(divisions);
  do {
    for (std::size_t i = 0; i < dim; ++i) row[i] = static_cast<double>(k[i]) / h;
    close_sum_to_one(row.data(), dim);
    weights.push_back(row.data());
  } while (next_composition(k));
  return weights;
}

PointSet random_weights(std::size_t num_weights, std::size_t dim, std::uint64_t seed) {
  require(dim >= 1, ErrorKind::invalid_argument, "random_weights: dim must be >= 1");
  require_storable(num_weights, dim, "random_weights");
  RandomStream stream(seed, kPurposeWeights);
  PointSet weights(dim);
  weights.values.reserve(num_weights * dim);
  std::vector<double> cuts(dim + 1);
  std::vector<double> row(dim);
  for (std::size_t n = 0; n < num_weights; ++n) {
    // Dirichlet(1, ..., 1) is the law of the gaps between dim - 1 sorted uniform cuts of
    // [0, 1]. Unlike normalised exponentials this needs no logarithm, so the weights are
    // bit-identical on every platform, whatever its libm.
    cuts[0] = 0.0;
    cuts[dim] = 1.0;
    for (std::size_t i = 1; i < dim; ++i) cuts[i] = stream.uniform();
    std::sort(cuts.begin() + 1, cuts.begin() + dim);
    for (std::size_t i = 0; i < dim; ++i) row[i] = cuts[i + 1] - cuts[i];
    close_sum_to_one(row.data(), dim);
    weights.push_back(row.data());
  }
  return weights;
}

PointSet generate_weights(WeightScheme scheme, std::size_t dim, std::size_t count,
                          std::uint64_t seed) {
  switch (scheme) {
    case WeightScheme::evenly_spaced:
      require(dim == 2, ErrorKind::invalid_argument,
              "evenly spaced weights need 2 objectives, the job has " + std::to_string(dim));
      require(count >= 2, ErrorKind::out_of_range,
              "count is " + std::to_string(count) + ", expected >= 2");
      return evenly_spaced_weights(count);
    case WeightScheme::simplex_lattice:
      require(count > 0 || dim <= 1, ErrorKind::out_of_range, "count (divisions) is 0");
      require(count <= std::numeric_limits<std::uint32_t>::max(), ErrorKind::out_of_range,
              "count (divisions) is " + std::to_string(count) + ", above 2^32 - 1");
      return simplex_lattice(dim, static_cast<std::uint32_t>(count));
    case WeightScheme::random:
      require(count > 0, ErrorKind::out_of_range, "count is 0");
      return random_weights(count, dim, seed);
  }
  throw Error(ErrorKind::internal, "generate_weights: unknown scheme");
}

}  // namespace mofb::core
