#include "core/pareto/indicators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/util/error.h"

namespace mofb::core {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

TEST(Igd, HandComputed) {
  const PointSet reference(2, {0.0, 1.0, 1.0, 0.0});
  EXPECT_DOUBLE_EQ(igd(PointSet(2, {0.0, 0.0}), reference), 1.0);
  EXPECT_DOUBLE_EQ(igd(PointSet(2, {0.0, 1.0}), reference), std::sqrt(2.0) / 2.0);
  EXPECT_EQ(igd(reference, reference), 0.0);
}

TEST(Igd, UsesTheNearestFrontPointForEachReferencePoint) {
  // (0, 2) is nearest (0, 3) at 1; (2, 0) is nearest (1, 1) at sqrt(2).
  const PointSet reference(2, {0.0, 2.0, 2.0, 0.0});
  const PointSet front(2, {1.0, 1.0, 0.0, 3.0});
  EXPECT_DOUBLE_EQ(igd(front, reference), (1.0 + std::sqrt(2.0)) / 2.0);
}

TEST(IgdPlus, CountsOnlyTheShortfall) {
  // (0, 2): (0, 3) falls short nowhere. (2, 0): (1, 1) falls short by 1 in the first objective.
  const PointSet reference(2, {0.0, 2.0, 2.0, 0.0});
  const PointSet front(2, {1.0, 1.0, 0.0, 3.0});
  EXPECT_DOUBLE_EQ(igd_plus(front, reference), 0.5);
}

TEST(IgdPlus, IsZeroWhenAFrontPointDominatesTheReferencePoint) {
  const PointSet reference(2, {1.0, 1.0});
  const PointSet front(2, {2.0, 3.0});
  EXPECT_DOUBLE_EQ(igd(front, reference), std::sqrt(5.0));
  EXPECT_EQ(igd_plus(front, reference), 0.0);
}

TEST(IgdPlus, IncomparablePointCountsOnlyItsWorseObjective) {
  const PointSet reference(2, {2.0, 2.0});
  const PointSet front(2, {1.0, 3.0});
  EXPECT_DOUBLE_EQ(igd(front, reference), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(igd_plus(front, reference), 1.0);
}

TEST(IgdPlus, ThreeObjectives) {
  const PointSet reference(3, {3.0, 3.0, 3.0});
  const PointSet front(3, {1.0, 5.0, 1.0});
  EXPECT_DOUBLE_EQ(igd_plus(front, reference), std::sqrt(8.0));
  EXPECT_DOUBLE_EQ(igd(front, reference), std::sqrt(12.0));
}

TEST(Igd, EmptyFrontIsInfinite) {
  const PointSet reference(2, {1.0, 1.0});
  EXPECT_EQ(igd(PointSet(2), reference), kInfinity);
  EXPECT_EQ(igd_plus(PointSet(2), reference), kInfinity);
}

TEST(Igd, MismatchedDimensionsThrow) {
  EXPECT_THROW(igd(PointSet(2, {1.0, 1.0}), PointSet(3, {1.0, 1.0, 1.0})), Error);
  EXPECT_THROW(igd_plus(PointSet(2, {1.0, 1.0}), PointSet(2)), Error);
}

TEST(ExpectedUtility, HandComputed) {
  const PointSet front(2, {1.0, 0.0, 0.0, 1.0, 0.6, 0.6});
  const PointSet weights(2, {1.0, 0.0, 0.5, 0.5, 0.0, 1.0});
  // Best utilities: 1, 0.6 (the middle point), 1.
  EXPECT_DOUBLE_EQ(expected_utility(front, weights), 2.6 / 3.0);
}

TEST(ExpectedUtility, SinglePointIsTheMeanWeightedValue) {
  const PointSet front(3, {1.0, 2.0, 3.0});
  const PointSet weights(3, {1.0, 0.0, 0.0, 0.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(expected_utility(front, weights), 2.0);
}

TEST(MaximumUtilityLoss, HandComputed) {
  const PointSet reference(2, {1.0, 0.0, 0.0, 1.0, 0.6, 0.6});
  const PointSet front(2, {1.0, 0.0, 0.0, 1.0});
  const PointSet weights(2, {1.0, 0.0, 0.5, 0.5, 0.0, 1.0});
  // Losses per weight: 0, 0.6 - 0.5, 0.
  EXPECT_NEAR(maximum_utility_loss(front, reference, weights), 0.1, 1e-15);
}

TEST(MaximumUtilityLoss, ZeroWhenTheFrontIsTheReference) {
  const PointSet reference(3, {1.0, 2.0, 0.5, 0.2, 0.1, 3.0, 2.0, 2.0, 2.0});
  const PointSet weights(3, {0.2, 0.3, 0.5, 1.0, 0.0, 0.0, 0.1, 0.8, 0.1});
  EXPECT_EQ(maximum_utility_loss(reference, reference, weights), 0.0);
}

TEST(MaximumUtilityLoss, EmptyFrontIsInfinite) {
  const PointSet reference(2, {1.0, 1.0});
  const PointSet weights(2, {0.5, 0.5});
  EXPECT_EQ(maximum_utility_loss(PointSet(2), reference, weights), kInfinity);
}

TEST(Sparsity, KnownValue) {
  // Each objective's sorted values are 0, 1, 3: gaps 1 and 2, squares 1 + 4. (5 + 5) / (3 - 1).
  const PointSet points(2, {0.0, 3.0, 1.0, 1.0, 3.0, 0.0});
  EXPECT_DOUBLE_EQ(sparsity(points), 5.0);
}

TEST(Sparsity, SortsEachObjectiveSeparately) {
  // Objective 0: 0, 2, 2 (gaps 2, 0); objective 1: 1, 4, 5 (gaps 3, 1). (4 + 9 + 1) / 2.
  const PointSet points(2, {2.0, 1.0, 0.0, 5.0, 2.0, 4.0});
  EXPECT_DOUBLE_EQ(sparsity(points), 7.0);
}

TEST(Sparsity, ZeroForFewerThanTwoPoints) {
  EXPECT_EQ(sparsity(PointSet(2, {4.0, 7.0})), 0.0);
  EXPECT_EQ(sparsity(PointSet(2)), 0.0);
}

TEST(Cardinality, CountsDistinctNondominatedPoints) {
  const PointSet points(2, {1.0, 2.0, 2.0, 1.0, 1.0, 2.0, 0.0, 0.0, 2.0, 1.0, 1.5, 1.5, 1.0, 1.0});
  EXPECT_EQ(cardinality(points), 3u);
  EXPECT_EQ(cardinality(PointSet(2)), 0u);
}

TEST(RecoveredCount, MatchesWithinToleranceInEveryCoordinate) {
  const PointSet reference(2, {1.0, 2.0, 3.0, 4.0, 5.0, 6.0});
  // The first point is off by 5e-5 in both objectives, the second by 2e-4 in one.
  const PointSet front(2, {1.00005, 1.99995, 3.0, 4.0002, 5.0, 6.0});
  EXPECT_EQ(recovered_count(front, reference, 1e-4), 2u);
  EXPECT_EQ(recovered_count(front, reference, 3e-4), 3u);
  EXPECT_EQ(recovered_count(front, reference, 0.0), 1u);
}

TEST(RecoveredCount, EachReferencePointCountsOnce) {
  const PointSet reference(2, {1.0, 1.0});
  const PointSet front(2, {1.0, 1.0, 1.0, 1.0, 1.00001, 1.0});
  EXPECT_EQ(recovered_count(front, reference, 1e-4), 1u);
  EXPECT_EQ(recovered_count(PointSet(2), reference, 1e-4), 0u);
}

TEST(RecoveredCount, CountsReferencePointsNotFrontPoints) {
  // One front point close to two reference points recovers both.
  const PointSet reference(1, {1.0, 1.00005, 2.0});
  const PointSet front(1, {1.00002});
  EXPECT_EQ(recovered_count(front, reference, 1e-4), 2u);
}

}  // namespace
}  // namespace mofb::core
