#include "core/pareto/dominance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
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

namespace mofb::core {
namespace {

// The sorted filter keeps the same set as the order-keeping one, on random sets with many
// duplicates and ties (coordinates drawn from a few values), in 1 to 5 dimensions.
TEST(NondominatedSorted, SameSetAsNondominatedInDecreasingOrder) {
  std::uint64_t state = 12345;
  const auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return state >> 33;
  };
  for (std::size_t dim = 1; dim <= 5; ++dim) {
    for (int trial = 0; trial < 20; ++trial) {
      PointSet points(dim);
      for (int i = 0; i < 200; ++i) {
        std::vector<double> p(dim);
        for (double& x : p) x = static_cast<double>(next() % 6) - 2.0;
        points.push_back(p.data());
      }
      const PointSet expected = nondominated(points);
      const PointSet got = nondominated_sorted(points);
      ASSERT_EQ(got.size(), expected.size()) << "dim " << dim << " trial " << trial;
      for (std::size_t i = 0; i < got.size(); ++i) {
        bool found = false;
        for (std::size_t j = 0; j < expected.size() && !found; ++j) {
          found = std::equal(got.point(i), got.point(i) + dim, expected.point(j));
        }
        EXPECT_TRUE(found);
        if (i > 0) {
          EXPECT_TRUE(std::lexicographical_compare(got.point(i), got.point(i) + dim,
                                                   got.point(i - 1), got.point(i - 1) + dim));
        }
      }
    }
  }
}

}  // namespace
}  // namespace mofb::core
