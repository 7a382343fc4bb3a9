// Preference weight generators. Every weight is non-negative and its coordinates, summed left
// to right in double precision, give exactly 1.0.
#pragma once

#include <cstddef>
#include <cstdint>

#include "point_set.h"

namespace mofb::core {

// Upper bound on the number of weights a generator will produce (a guard against absurd
// requests that would exhaust memory).
constexpr std::size_t kMaxWeights = 100000000;

// num_weights >= 2 weights (i/(n-1), 1 - i/(n-1)) for two objectives, i = 0 .. n-1.
PointSet evenly_spaced_weights(std::size_t num_weights);

// C(divisions + dim - 1, dim - 1); throws Error(out_of_range) above kMaxWeights. dim >= 1, and
// divisions == 0 only for dim == 1 (Error(invalid_argument) otherwise, as simplex_lattice).
std::size_t simplex_lattice_count(std::size_t dim, std::uint32_t divisions);

// The Das-Dennis lattice {k / divisions : k integer, k >= 0, sum k = divisions}, enumerated in
// lexicographic order of k starting from (0, ..., 0, divisions). dim == 1 gives the one
// weight (1) for any divisions.
PointSet simplex_lattice(std::size_t dim, std::uint32_t divisions);

// num_weights Dirichlet(1) weights from the stream (seed, kPurposeWeights).
PointSet random_weights(std::size_t num_weights, std::size_t dim, std::uint64_t seed);

// The weight generators by name (the C API's mofb_weight_scheme, same values).
enum class WeightScheme { evenly_spaced, simplex_lattice, random };

// `count` weights (evenly_spaced: at least 2, for 2 objectives; random: at least 1) or, for
// simplex_lattice, divisions (0 only for one objective), over `dim` objectives; Error
// invalid_argument / out_of_range naming what is wrong. seed is used by random only.
PointSet generate_weights(WeightScheme scheme, std::size_t dim, std::size_t count,
                          std::uint64_t seed);

// Makes the left-to-right sum of a row of non-negative values that sum to 1 up to rounding
// (k_i / divisions, or normalised draws) exactly 1.0, by setting the last positive coordinate
// to 1 minus the sum of those before it. Zeros stay zero, and the coordinate moves by about
// the rounding error of that sum (a few ulps of 1). When that would not leave it positive (it
// is below the rounding error), the largest coordinate is nudged one ulp at a time instead.
// Throws Error(internal) for a row with no positive value. Exposed for tests.
void close_sum_to_one(double* weight, std::size_t dim);

}  // namespace mofb::core
