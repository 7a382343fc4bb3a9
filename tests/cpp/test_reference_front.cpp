// Projection of reference fronts onto objective subsets, filtering, and the discount rule.
#include <gtest/gtest.h>

#include <cmath>

#include "core/env/reference_front.h"
#include "core/env/registry.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

TEST(ReferenceFront, FruitTreeDepth6ProjectedOnFatsAndVitamins) {
  auto env = make_builtin("ftn-6", {});
  const PointSet all = reference_front(*env, 1.0, {2, 3}, false);
  EXPECT_EQ(all.size(), 64u);
  EXPECT_EQ(all.dim, 2u);
  const PointSet filtered = reference_front(*env, 1.0, {2, 3}, true);
  EXPECT_EQ(filtered.size(), 10u);
  // The projection keeps the column order asked for.
  const PointSet swapped = reference_front(*env, 1.0, {3, 2}, true);
  ASSERT_EQ(swapped.size(), 10u);
  EXPECT_EQ(swapped.point(0)[0], filtered.point(0)[1]);
}

TEST(ReferenceFront, EmptySelectionMeansAllObjectives) {
  auto env = make_builtin("dst-convex", {});
  EXPECT_EQ(reference_front(*env, 0.99, {}, false).values, env->reference_front(0.99).values);
}

TEST(ReferenceFront, BadSelectionsAreRefused) {
  auto env = make_builtin("dst-convex", {});
  EXPECT_THROW(reference_front(*env, 1.0, {2}, false), Error);
  EXPECT_THROW(reference_front(*env, 1.0, {0, 0}, false), Error);
}

TEST(ReferenceFront, DiscountMustBeInUnitInterval) {
  auto env = make_builtin("ftn-5", {});
  EXPECT_THROW(env->reference_front(0.0), Error);
  EXPECT_THROW(env->reference_front(1.5), Error);
  EXPECT_THROW(env->reference_front(std::nan("")), Error);
  EXPECT_NO_THROW(env->reference_front(1e-3));
}

TEST(ReferenceFront, DiscountedStepCount) {
  EXPECT_DOUBLE_EQ(discounted_step_count(0.5, 3), 1.75);
  EXPECT_DOUBLE_EQ(discounted_step_count(1.0, 19), 19.0);
  EXPECT_DOUBLE_EQ(discount_power(0.5, 0), 1.0);
}

}  // namespace
}  // namespace mofb::core
