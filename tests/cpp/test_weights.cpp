#include "core/pareto/weights.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/util/error.h"

namespace mofb::core {
namespace {

double sum_left_to_right(const double* w, std::size_t dim) {
  double sum = 0.0;
  for (std::size_t i = 0; i < dim; ++i) sum += w[i];
  return sum;
}

void expect_error(ErrorKind kind, void (*call)()) {
  try {
    call();
    ADD_FAILURE() << "expected an Error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), kind);
  }
}

TEST(SimplexLatticeCount, KnownCounts) {
  EXPECT_EQ(simplex_lattice_count(6, 10), 3003u);
  EXPECT_EQ(simplex_lattice_count(2, 120), 121u);
  EXPECT_EQ(simplex_lattice_count(3, 12), 91u);
  EXPECT_EQ(simplex_lattice_count(4, 1), 4u);
  EXPECT_EQ(simplex_lattice_count(1, 17), 1u);
  EXPECT_EQ(simplex_lattice_count(1, 0), 1u);
  EXPECT_EQ(simplex_lattice_count(2, 99999999), kMaxWeights);
}

TEST(SimplexLatticeCount, RejectsBadArguments) {
  expect_error(ErrorKind::invalid_argument, [] { simplex_lattice_count(0, 5); });
  expect_error(ErrorKind::invalid_argument, [] { simplex_lattice_count(3, 0); });
  expect_error(ErrorKind::out_of_range, [] { simplex_lattice_count(2, 100000000); });
  expect_error(ErrorKind::out_of_range, [] { simplex_lattice_count(20, 30); });
  // Would overflow 64 bits if computed naively.
  expect_error(ErrorKind::out_of_range, [] { simplex_lattice_count(1000, 4000000000u); });
  expect_error(ErrorKind::invalid_argument, [] { simplex_lattice(3, 0); });
  expect_error(ErrorKind::out_of_range, [] { simplex_lattice(10, 100); });
}

// Reconstructs the composition k from a lattice row (exact up to the few-ulp closing fix).
std::vector<std::uint32_t> composition_of(const double* w, std::size_t dim, std::uint32_t h) {
  std::vector<std::uint32_t> k(dim);
  for (std::size_t i = 0; i < dim; ++i) k[i] = static_cast<std::uint32_t>(std::lround(w[i] * h));
  return k;
}

TEST(SimplexLattice, ExhaustivelyOnTheSimplexInLexicographicOrder) {
  for (std::size_t dim = 1; dim <= 6; ++dim) {
    for (std::uint32_t h = 1; h <= 30; ++h) {
      SCOPED_TRACE(testing::Message() << "dim " << dim << ", divisions " << h);
      const PointSet lattice = simplex_lattice(dim, h);
      ASSERT_EQ(lattice.dim, dim);
      ASSERT_EQ(lattice.size(), simplex_lattice_count(dim, h));
      std::vector<std::uint32_t> previous;
      for (std::size_t r = 0; r < lattice.size(); ++r) {
        const double* w = lattice.point(r);
        ASSERT_EQ(sum_left_to_right(w, dim), 1.0) << "row " << r;
        const std::vector<std::uint32_t> k = composition_of(w, dim, h);
        std::uint32_t total = 0;
        for (std::size_t i = 0; i < dim; ++i) {
          total += k[i];
          ASSERT_GE(w[i], 0.0);
          // Zeros are exact; the rest stay within a few ulps of 1 of k_i / h.
          if (k[i] == 0) {
            ASSERT_EQ(w[i], 0.0) << "row " << r;
          }
          ASSERT_NEAR(w[i], static_cast<double>(k[i]) / h, 4 * 0x1.0p-53) << "row " << r;
        }
        ASSERT_EQ(total, h) << "row " << r;
        // Strictly increasing compositions: the order is lexicographic and rows are distinct.
        if (r > 0) {
          ASSERT_LT(previous, k) << "row " << r;
        }
        previous = k;
      }
      // First (0, ..., 0, 1), last (1, 0, ..., 0).
      for (std::size_t i = 0; i < dim; ++i) {
        EXPECT_EQ(lattice.point(0)[i], i + 1 == dim ? 1.0 : 0.0);
        EXPECT_EQ(lattice.point(lattice.size() - 1)[i], i == 0 ? 1.0 : 0.0);
      }
    }
  }
}

TEST(SimplexLattice, SmallCaseInOrder) {
  const PointSet lattice = simplex_lattice(3, 2);
  const std::vector<double> expected = {0.0, 0.0, 1.0, 0.0, 0.5, 0.5, 0.0, 1.0, 0.0,
                                        0.5, 0.0, 0.5, 0.5, 0.5, 0.0, 1.0, 0.0, 0.0};
  EXPECT_EQ(lattice.values, expected);
}

TEST(SimplexLattice, OneObjectiveIsTheSingleWeightOne) {
  EXPECT_EQ(simplex_lattice(1, 0).values, std::vector<double>{1.0});
  EXPECT_EQ(simplex_lattice(1, 9).values, std::vector<double>{1.0});
}

TEST(SimplexLattice, TenthsInSixObjectivesAllSumToOne) {
  // The PD-MORL grid: a naive k / 10 sum misses 1.0 for hundreds of these rows.
  const PointSet lattice = simplex_lattice(6, 10);
  ASSERT_EQ(lattice.size(), 3003u);
  for (std::size_t r = 0; r < lattice.size(); ++r) {
    EXPECT_EQ(sum_left_to_right(lattice.point(r), 6), 1.0);
  }
}

TEST(EvenlySpacedWeights, EqualsTheTwoObjectiveLattice) {
  for (std::size_t n = 2; n <= 200; ++n) {
    SCOPED_TRACE(testing::Message() << "n " << n);
    const PointSet weights = evenly_spaced_weights(n);
    ASSERT_EQ(weights.size(), n);
    EXPECT_EQ(weights.values, simplex_lattice(2, static_cast<std::uint32_t>(n - 1)).values);
    for (std::size_t i = 0; i < n; ++i) {
      const double* w = weights.point(i);
      EXPECT_EQ(w[0], static_cast<double>(i) / static_cast<double>(n - 1));
      EXPECT_EQ(w[1], 1.0 - w[0]);
      EXPECT_EQ(w[0] + w[1], 1.0);
    }
  }
}

TEST(EvenlySpacedWeights, NeedsTwoWeights) {
  expect_error(ErrorKind::invalid_argument, [] { evenly_spaced_weights(1); });
  expect_error(ErrorKind::invalid_argument, [] { evenly_spaced_weights(0); });
  expect_error(ErrorKind::out_of_range, [] { evenly_spaced_weights(kMaxWeights + 1); });
}

TEST(CloseSumToOne, LastZeroStaysZero) {
  // (1, 4, 1, 0) / 6 sums to 1 - 2^-53 in doubles; the fix must land on the third value, not
  // on the trailing zero.
  double w[] = {1.0 / 6, 4.0 / 6, 1.0 / 6, 0.0};
  ASSERT_NE(sum_left_to_right(w, 4), 1.0);
  close_sum_to_one(w, 4);
  EXPECT_EQ(sum_left_to_right(w, 4), 1.0);
  EXPECT_EQ(w[0], 1.0 / 6);
  EXPECT_EQ(w[1], 4.0 / 6);
  EXPECT_NE(w[2], 1.0 / 6);
  EXPECT_NEAR(w[2], 1.0 / 6, 0x1.0p-52);
  EXPECT_EQ(w[3], 0.0);
}

TEST(CloseSumToOne, TinyLastCoordinateIsKeptAndTheLargestAdjusted) {
  // The first two already sum past 1, so the last positive value cannot absorb the fix.
  double w[] = {0.5, 0.5 + 0x1.0p-52, 1e-20, 0.0};
  close_sum_to_one(w, 4);
  EXPECT_EQ(sum_left_to_right(w, 4), 1.0);
  EXPECT_EQ(w[0], 0.5);
  EXPECT_NEAR(w[1], 0.5, 0x1.0p-52);
  EXPECT_EQ(w[2], 1e-20);
  EXPECT_EQ(w[3], 0.0);
}

TEST(CloseSumToOne, RejectsARowWithoutPositiveValues) {
  expect_error(ErrorKind::internal, [] {
    double w[] = {0.0, 0.0};
    close_sum_to_one(w, 2);
  });
}

TEST(RandomWeights, DeterministicForASeed) {
  const PointSet a = random_weights(100, 4, 42);
  const PointSet b = random_weights(100, 4, 42);
  EXPECT_EQ(a.dim, 4u);
  EXPECT_EQ(a.size(), 100u);
  EXPECT_EQ(a.values, b.values);
  // A prefix of a longer request is the same draw.
  const PointSet longer = random_weights(150, 4, 42);
  EXPECT_TRUE(std::equal(a.values.begin(), a.values.end(), longer.values.begin()));
}

TEST(RandomWeights, DifferentSeedsDiffer) {
  const PointSet a = random_weights(10, 3, 1);
  const PointSet b = random_weights(10, 3, 2);
  for (std::size_t r = 0; r < a.size(); ++r) {
    EXPECT_NE(a.point(r)[0], b.point(r)[0]) << "row " << r;
  }
}

TEST(RandomWeights, RowsAreOnTheSimplexAndDistinct) {
  for (std::size_t dim = 1; dim <= 8; ++dim) {
    const PointSet weights = random_weights(2000, dim, 7 + dim);
    for (std::size_t r = 0; r < weights.size(); ++r) {
      const double* w = weights.point(r);
      for (std::size_t i = 0; i < dim; ++i) ASSERT_GE(w[i], 0.0);
      ASSERT_EQ(sum_left_to_right(w, dim), 1.0) << "dim " << dim << ", row " << r;
      if (dim > 1 && r > 0) {
        ASSERT_NE(w[0], weights.point(r - 1)[0]);
      }
    }
  }
}

TEST(RandomWeights, RoughlyUniformOnTheSimplex) {
  // Under Dirichlet(1, ..., 1): E[w_i] = 1/d and E[w_i^2] = 2 / (d (d + 1)). With 20000 draws
  // the standard errors are below 0.002, so 0.01 is a loose but meaningful tolerance.
  constexpr std::size_t kDraws = 20000;
  for (std::size_t dim : {std::size_t{2}, std::size_t{3}, std::size_t{6}}) {
    const PointSet weights = random_weights(kDraws, dim, 2024);
    for (std::size_t i = 0; i < dim; ++i) {
      double mean = 0.0;
      double second_moment = 0.0;
      for (std::size_t r = 0; r < kDraws; ++r) {
        const double x = weights.point(r)[i];
        mean += x;
        second_moment += x * x;
      }
      const double d = static_cast<double>(dim);
      mean /= static_cast<double>(kDraws);
      second_moment /= static_cast<double>(kDraws);
      EXPECT_NEAR(mean, 1.0 / d, 0.01) << "dim " << dim << ", coordinate " << i;
      EXPECT_NEAR(second_moment, 2.0 / (d * (d + 1.0)), 0.01)
          << "dim " << dim << ", coordinate " << i;
    }
  }
}

TEST(RandomWeights, EdgeCases) {
  EXPECT_TRUE(random_weights(0, 3, 1).empty());
  const PointSet single = random_weights(5, 1, 1);
  EXPECT_EQ(single.values, std::vector<double>(5, 1.0));
  expect_error(ErrorKind::invalid_argument, [] { random_weights(3, 0, 1); });
  expect_error(ErrorKind::out_of_range, [] { random_weights(kMaxWeights + 1, 2, 1); });
}

}  // namespace
}  // namespace mofb::core
