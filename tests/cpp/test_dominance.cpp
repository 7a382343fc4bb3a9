#include "core/pareto/dominance.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

namespace mofb::core {
namespace {

TEST(Dominates, StrictlyBetterEverywhere) {
  const double a[] = {2.0, 3.0};
  const double b[] = {1.0, 2.0};
  EXPECT_TRUE(dominates(a, b, 2));
  EXPECT_FALSE(dominates(b, a, 2));
}

TEST(Dominates, EqualInAllButOneObjective) {
  const double a[] = {1.0, 5.0, 3.0};
  const double b[] = {1.0, 4.0, 3.0};
  EXPECT_TRUE(dominates(a, b, 3));
  EXPECT_FALSE(dominates(b, a, 3));
}

TEST(Dominates, EqualPointsDoNotDominate) {
  const double a[] = {1.0, 2.0, 3.0};
  EXPECT_FALSE(dominates(a, a, 3));
}

TEST(Dominates, IncomparablePoints) {
  const double a[] = {1.0, 3.0};
  const double b[] = {2.0, 2.0};
  EXPECT_FALSE(dominates(a, b, 2));
  EXPECT_FALSE(dominates(b, a, 2));
}

TEST(Dominates, NegativeValuesAreMaximisedToo) {
  const double a[] = {-1.0, -2.0};
  const double b[] = {-1.5, -2.0};
  EXPECT_TRUE(dominates(a, b, 2));
  EXPECT_FALSE(dominates(b, a, 2));
}

TEST(Dominates, SingleObjective) {
  const double a[] = {2.0};
  const double b[] = {1.0};
  EXPECT_TRUE(dominates(a, b, 1));
  EXPECT_FALSE(dominates(b, a, 1));
}

TEST(NondominatedIndices, HandCase) {
  // (3,1) and (1,3) and (2,2) are mutually incomparable; (1,1) and (2,1) are dominated.
  const PointSet points(2, {1.0, 1.0, 3.0, 1.0, 2.0, 1.0, 1.0, 3.0, 2.0, 2.0});
  EXPECT_EQ(nondominated_indices(points), (std::vector<std::size_t>{1, 3, 4}));
}

TEST(NondominatedIndices, KeepsFirstOccurrenceOfDuplicates) {
  const PointSet points(2, {1.0, 3.0, 3.0, 1.0, 1.0, 3.0, 3.0, 1.0, 1.0, 3.0});
  EXPECT_EQ(nondominated_indices(points), (std::vector<std::size_t>{0, 1}));
}

TEST(NondominatedIndices, DuplicatesOfADominatedPointAreAllDropped) {
  const PointSet points(2, {1.0, 1.0, 1.0, 1.0, 2.0, 2.0});
  EXPECT_EQ(nondominated_indices(points), (std::vector<std::size_t>{2}));
}

TEST(NondominatedIndices, PointEqualInAllButOneObjectiveIsDominated) {
  const PointSet points(3, {1.0, 2.0, 3.0, 1.0, 2.0, 3.5, 0.0, 9.0, 0.0});
  EXPECT_EQ(nondominated_indices(points), (std::vector<std::size_t>{1, 2}));
}

TEST(NondominatedIndices, EmptyAndSingleton) {
  EXPECT_TRUE(nondominated_indices(PointSet(3)).empty());
  EXPECT_EQ(nondominated_indices(PointSet(3, {1.0, 2.0, 3.0})), (std::vector<std::size_t>{0}));
}

TEST(NondominatedIndices, SingleObjectiveKeepsFirstMaximum) {
  const PointSet points(1, {1.0, 4.0, 2.0, 4.0});
  EXPECT_EQ(nondominated_indices(points), (std::vector<std::size_t>{1}));
}

TEST(Nondominated, KeepsInputOrderAndRemovesDuplicates) {
  const PointSet points(2, {0.0, 5.0, 1.0, 1.0, 5.0, 0.0, 3.0, 3.0, 0.0, 5.0, 2.0, 2.0});
  const PointSet front = nondominated(points);
  EXPECT_EQ(front.dim, 2u);
  EXPECT_EQ(front.values, (std::vector<double>{0.0, 5.0, 5.0, 0.0, 3.0, 3.0}));
}

TEST(Nondominated, AllMutuallyIncomparableAreKept) {
  const PointSet points(3, {3.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 3.0, 1.0, 1.0, 1.0});
  const PointSet front = nondominated(points);
  EXPECT_EQ(front.values, points.values);
}

}  // namespace
}  // namespace mofb::core
