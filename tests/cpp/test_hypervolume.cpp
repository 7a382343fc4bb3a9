#include "core/pareto/hypervolume.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/util/error.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

// Inclusion-exclusion over every non-empty subset T of the points that strictly dominate ref:
// HV = sum_T (-1)^(|T|+1) vol([ref, min T]). Exponential, but independent of WFG; long double
// keeps its cancellations well below the tolerance of the comparisons.
double brute_force_hypervolume(const PointSet& points, const std::vector<double>& ref) {
  const std::size_t dim = points.dim;
  std::vector<const double*> useful;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double* p = points.point(i);
    bool strictly = true;
    for (std::size_t j = 0; j < dim; ++j) strictly = strictly && p[j] > ref[j];
    if (strictly) useful.push_back(p);
  }
  const std::size_t n = useful.size();
  long double total = 0.0L;
  std::vector<long double> corner(dim);
  for (std::uint64_t mask = 1; mask < (std::uint64_t{1} << n); ++mask) {
    std::fill(corner.begin(), corner.end(), HUGE_VALL);
    int members = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(mask & (std::uint64_t{1} << i))) continue;
      ++members;
      for (std::size_t j = 0; j < dim; ++j)
        corner[j] = std::min(corner[j], (long double)useful[i][j]);
    }
    long double volume = 1.0L;
    for (std::size_t j = 0; j < dim; ++j) volume *= corner[j] - ref[j];
    total += (members % 2 == 1) ? volume : -volume;
  }
  return static_cast<double>(total);
}

void expect_relatively_near(double actual, double expected, double tolerance) {
  if (expected == 0.0) {
    EXPECT_EQ(actual, 0.0);
  } else {
    EXPECT_NEAR(actual, expected, tolerance * std::fabs(expected));
  }
}

// Uniform points in [0, 1]^dim: many are dominated in low dimensions.
PointSet uniform_points(RandomStream& stream, std::size_t n, std::size_t dim) {
  PointSet points(dim);
  for (std::size_t i = 0; i < n * dim; ++i) points.values.push_back(stream.uniform());
  return points;
}

// Points on the positive part of the unit sphere: all mutually non-dominated.
PointSet sphere_points(RandomStream& stream, std::size_t n, std::size_t dim) {
  PointSet points(dim);
  std::vector<double> p(dim);
  for (std::size_t i = 0; i < n; ++i) {
    double norm = 0.0;
    for (double& x : p) {
      x = std::fabs(stream.normal()) + 1e-3;
      norm += x * x;
    }
    for (double& x : p) x /= std::sqrt(norm);
    points.push_back(p.data());
  }
  return points;
}

// Integer coordinates in 1..levels: many ties and duplicates.
PointSet grid_points(RandomStream& stream, std::size_t n, std::size_t dim, std::uint64_t levels) {
  PointSet points(dim);
  for (std::size_t i = 0; i < n * dim; ++i) {
    points.values.push_back(static_cast<double>(1 + stream.below(levels)));
  }
  return points;
}

TEST(Hypervolume, OneObjectiveIsBestMinusRef) {
  EXPECT_DOUBLE_EQ(hypervolume(PointSet(1, {3.0, 5.0, 1.0}), {2.0}), 3.0);
  EXPECT_EQ(hypervolume(PointSet(1, {1.0, 2.0}), {2.0}), 0.0);
}

TEST(Hypervolume, TwoObjectiveStaircase) {
  const PointSet points(2, {1.0, 3.0, 2.0, 2.0, 3.0, 1.0});
  EXPECT_DOUBLE_EQ(hypervolume(points, {0.0, 0.0}), 6.0);
  // Shifting the reference point: boxes (2x4), (3x3), (4x2) with ref (-1, -1).
  EXPECT_DOUBLE_EQ(hypervolume(points, {-1.0, -1.0}), 2 * 4 + 1 * 3 + 1 * 2);
}

TEST(Hypervolume, ThreeObjectivesHandComputed) {
  EXPECT_DOUBLE_EQ(hypervolume(PointSet(3, {1.0, 2.0, 3.0}), {0.0, 0.0, 0.0}), 6.0);
  // Three boxes of volume 2 overlapping pairwise and all together in the unit cube: 6 - 3 + 1.
  const PointSet corners(3, {2.0, 1.0, 1.0, 1.0, 2.0, 1.0, 1.0, 1.0, 2.0});
  EXPECT_DOUBLE_EQ(hypervolume(corners, {0.0, 0.0, 0.0}), 4.0);
  // 6 + 6 - vol(min) = 12 - 1 * 2 * 1.
  const PointSet pair(3, {3.0, 2.0, 1.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(hypervolume(pair, {0.0, 0.0, 0.0}), 10.0);
}

TEST(Hypervolume, EmptySetIsZero) { EXPECT_EQ(hypervolume(PointSet(3), {0.0, 0.0, 0.0}), 0.0); }

TEST(Hypervolume, PointsNotStrictlyDominatingRefAreIgnored) {
  const PointSet alone(2, {2.0, 3.0});
  const double expected = hypervolume(alone, {0.0, 0.0});
  EXPECT_DOUBLE_EQ(expected, 6.0);
  // (5, 0) equals ref in one coordinate and (9, -1) is below it there: neither counts.
  EXPECT_DOUBLE_EQ(hypervolume(PointSet(2, {2.0, 3.0, 5.0, 0.0}), {0.0, 0.0}), expected);
  EXPECT_DOUBLE_EQ(hypervolume(PointSet(2, {2.0, 3.0, 9.0, -1.0}), {0.0, 0.0}), expected);
  EXPECT_EQ(hypervolume(PointSet(2, {5.0, 0.0, 0.0, 5.0}), {0.0, 0.0}), 0.0);
  // In three objectives: points beyond ref in two objectives and on or below it in the third.
  EXPECT_DOUBLE_EQ(
      hypervolume(PointSet(3, {1.0, 2.0, 3.0, 4.0, 4.0, 0.0, 4.0, 4.0, -2.0}), {0.0, 0.0, 0.0}),
      6.0);
}

TEST(Hypervolume, DuplicatesAndDominatedPointsDoNotChangeIt) {
  const std::vector<double> ref = {0.0, 0.0, 0.0};
  const PointSet front(3, {3.0, 1.0, 2.0, 1.0, 3.0, 1.0, 2.0, 2.0, 2.0});
  const double expected = hypervolume(front, ref);
  PointSet padded = front;
  padded.push_back(front.point(2));
  padded.push_back(front.point(0));
  const double dominated[] = {1.0, 1.0, 1.0};
  const double weakly_dominated[] = {3.0, 1.0, 1.5};
  padded.push_back(dominated);
  padded.push_back(weakly_dominated);
  EXPECT_DOUBLE_EQ(hypervolume(padded, ref), expected);
  EXPECT_NEAR(expected, brute_force_hypervolume(front, ref), 1e-12);
}

TEST(Hypervolume, PermutationInvariant) {
  RandomStream stream(7, 0);
  for (std::size_t dim = 2; dim <= 6; ++dim) {
    PointSet points = sphere_points(stream, 40, dim);
    const std::vector<double> ref(dim, 0.0);
    const double expected = hypervolume(points, ref);
    for (int shuffle = 0; shuffle < 3; ++shuffle) {
      const std::size_t n = points.size();
      for (std::size_t i = n - 1; i > 0; --i) {
        const std::size_t j = stream.below(i + 1);
        std::swap_ranges(points.point(i), points.point(i) + dim, points.point(j));
      }
      expect_relatively_near(hypervolume(points, ref), expected, 1e-12);
    }
  }
}

TEST(Hypervolume, MatchesInclusionExclusionOnRandomSets) {
  for (std::size_t dim = 2; dim <= 6; ++dim) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      RandomStream stream(seed, dim);
      for (std::size_t n = 1; n <= 12; ++n) {
        SCOPED_TRACE(testing::Message() << "dim " << dim << ", seed " << seed << ", n " << n);
        const PointSet uniform = uniform_points(stream, n, dim);
        const std::vector<double> low_ref(dim, 0.0);
        const std::vector<double> mid_ref(dim, 0.2);  // some points fail to dominate it
        expect_relatively_near(hypervolume(uniform, low_ref),
                               brute_force_hypervolume(uniform, low_ref), 1e-9);
        expect_relatively_near(hypervolume(uniform, mid_ref),
                               brute_force_hypervolume(uniform, mid_ref), 1e-9);
        const PointSet sphere = sphere_points(stream, n, dim);
        expect_relatively_near(hypervolume(sphere, low_ref),
                               brute_force_hypervolume(sphere, low_ref), 1e-9);
      }
    }
  }
}

TEST(Hypervolume, MatchesInclusionExclusionInOneAndSevenToEightObjectives) {
  for (std::size_t dim : {std::size_t{1}, std::size_t{7}, std::size_t{8}}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      RandomStream stream(seed, 100 + dim);
      for (std::size_t n = 1; n <= 10; ++n) {
        SCOPED_TRACE(testing::Message() << "dim " << dim << ", seed " << seed << ", n " << n);
        const std::vector<double> ref(dim, 0.0);
        const PointSet sphere = sphere_points(stream, n, dim);
        expect_relatively_near(hypervolume(sphere, ref), brute_force_hypervolume(sphere, ref),
                               1e-9);
      }
    }
  }
}

TEST(Hypervolume, MatchesInclusionExclusionOnIntegerGrids) {
  for (std::size_t dim = 3; dim <= 5; ++dim) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      RandomStream stream(seed, 200 + dim);
      for (std::size_t n = 2; n <= 12; ++n) {
        SCOPED_TRACE(testing::Message() << "dim " << dim << ", seed " << seed << ", n " << n);
        const PointSet points = grid_points(stream, n, dim, 4);
        // ref 1 in the first objective drops every point with a 1 there.
        std::vector<double> ref(dim, 0.0);
        ref[0] = 1.0;
        // Integer volumes: both sides are exact.
        EXPECT_EQ(hypervolume(points, ref), brute_force_hypervolume(points, ref));
        const std::vector<double> origin(dim, 0.0);
        EXPECT_EQ(hypervolume(points, origin), brute_force_hypervolume(points, origin));
      }
    }
  }
}

TEST(Hypervolume, LargeSphereFrontIsBoundedByTheEnclosingVolumes) {
  // 200 non-dominated points on the unit sphere in 6 objectives: the union lies inside the unit
  // cube and contains the box of every point.
  RandomStream stream(3, 300);
  const PointSet points = sphere_points(stream, 200, 6);
  const double hv = hypervolume(points, std::vector<double>(6, 0.0));
  double largest_box = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    double box = 1.0;
    for (std::size_t j = 0; j < 6; ++j) box *= points.point(i)[j];
    largest_box = std::max(largest_box, box);
  }
  EXPECT_GT(hv, largest_box);
  EXPECT_LT(hv, 1.0);
}

TEST(Hypervolume, AddingAPointNeverDecreasesIt) {
  RandomStream stream(11, 400);
  for (std::size_t dim = 3; dim <= 5; ++dim) {
    const PointSet all = sphere_points(stream, 30, dim);
    const std::vector<double> ref(dim, 0.0);
    PointSet growing(dim);
    double previous = 0.0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      growing.push_back(all.point(i));
      const double hv = hypervolume(growing, ref);
      EXPECT_GE(hv, previous * (1.0 - 1e-12));
      previous = hv;
    }
  }
}

TEST(Hypervolume, ReferencePointOfTheWrongSizeThrows) {
  const PointSet points(2, {1.0, 2.0});
  try {
    hypervolume(points, {0.0, 0.0, 0.0});
    FAIL() << "expected an Error";
  } catch (const Error& error) {
    EXPECT_EQ(error.kind(), ErrorKind::out_of_range);
  }
  EXPECT_THROW(hypervolume(points, {0.0}), Error);
  EXPECT_THROW(hypervolume(PointSet(2), {0.0}), Error);
}

}  // namespace
}  // namespace mofb::core
