// The candidate cache (core/extract/candidate_cache.h): candidates are only appended, each
// kind of estimate is stored once, distinct returns are grouped to their lowest index, and a
// first build that fails part-way starts again from an empty cache.
#include <gtest/gtest.h>

#include <vector>

#include "core/env/registry.h"
#include "core/extract/candidate_cache.h"
#include "core/extract/job.h"
#include "core/pareto/weights.h"
#include "core/util/error.h"
#include "extract_fixture.h"

namespace mofb::core {
namespace {

TEST(CandidateCache, AppendsCandidatesWithTheirRoutes) {
  CandidateCache cache(2, 2, false);
  EXPECT_EQ(cache.add({1, 2, 3, 4}), 0u);
  CandidateRoute route;
  route.waypoints = {0.5, 0.5};
  route.budgets = {3};
  EXPECT_EQ(cache.add({5, 6}, {route}), 2u);
  ASSERT_EQ(cache.size(), 3u);
  EXPECT_EQ(cache.latent(1)[0], 3.0);
  EXPECT_TRUE(cache.route(0).empty());
  EXPECT_FALSE(cache.route(2).empty());
  std::vector<double> z;
  std::vector<const CandidateRoute*> routes;
  EXPECT_FALSE(cache.gather({1, 0}, z, routes));
  EXPECT_EQ(z, (std::vector<double>{3, 4, 1, 2}));
  EXPECT_TRUE(cache.gather({2}, z, routes));
  EXPECT_EQ(routes[0], &cache.route(2));
  // One route per added row, or none.
  EXPECT_THROW(cache.add({1, 2, 3, 4}, {route}), Error);
  EXPECT_EQ(cache.size(), 3u);
}

TEST(CandidateCache, StoresEachEstimateOnce) {
  CandidateCache cache(1, 2, /*select_discounted=*/true);
  cache.add({0, 0});
  const double u1[] = {1, 2}, d1[] = {0.5, 1}, u2[] = {9, 9}, d2[] = {8, 8};
  EXPECT_TRUE(cache.selection_returns(0).empty());
  cache.store_estimate(0, false, u1, d1, 7);
  cache.store_estimate(0, false, u2, d2, 9);  // kept: the first estimate stands
  EXPECT_EQ(cache.estimate(0).undiscounted, (std::vector<double>{1, 2}));
  EXPECT_EQ(cache.estimate(0).steps, 7u);
  EXPECT_EQ(cache.selection_returns(0), (std::vector<double>{0.5, 1}));
  cache.store_estimate(0, true, u2, nullptr, 3);
  EXPECT_TRUE(cache.estimate(0).prescored);
  EXPECT_EQ(cache.estimate(0).prescore, (std::vector<double>{9, 9}));
  // An evaluation: fresh, or the estimate reused; a candidate with no estimate has none to
  // reuse.
  EXPECT_THROW(cache.reuse_estimate_as_evaluation(1), Error);
  cache.reuse_estimate_as_evaluation(0);
  EXPECT_EQ(cache.estimate(0).eval, (std::vector<double>{1, 2}));
  cache.store_evaluation(0, u2, d2);
  EXPECT_EQ(cache.estimate(0).eval_discounted, (std::vector<double>{0.5, 1}));
  EXPECT_FALSE(cache.estimate(1).full);
}

TEST(CandidateCache, GroupsDistinctReturnsToTheirLowestIndex) {
  CandidateCache cache(1, 2, false);
  cache.add({0, 0, 0, 0, 0});
  const double a[] = {1, 2}, b[] = {2, 1};
  cache.store_estimate(0, false, b, b, 1);
  cache.store_estimate(1, false, a, a, 1);
  cache.store_estimate(2, false, b, b, 1);
  cache.store_estimate(4, false, a, a, 1);  // candidate 3 has no estimate
  EXPECT_EQ(cache.distinct_candidates({0, 1}, 5), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(cache.distinct_candidates({0, 1}, 3), (std::vector<std::size_t>{0, 1}));
  // Over objective 1 alone, a and b still differ; over a one-candidate prefix, one group.
  EXPECT_EQ(cache.distinct_candidates({1}, 5), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(cache.distinct_candidates({1}, 1), (std::vector<std::size_t>{0}));
}

TEST(CandidateCache, ForgettingThePoolKeepsTheStepsTaken) {
  CandidateCache cache(1, 1, false);
  cache.set_pool(PoolData{}, {});
  cache.add({1, 2});
  cache.count_env_steps(40);
  EXPECT_THROW(cache.set_pool(PoolData{}, {}), Error);  // collected once
  cache.forget_pool();
  EXPECT_FALSE(cache.has_pool());
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.total_env_steps(), 40u);
}

// A run cancelled at the end of the first pool phase, then run again, builds the candidates a
// run that was never cancelled builds: the cancelled build leaves no half-made cache behind.
TEST(CandidateCache, ACancelledFirstBuildStartsAgainFromNothing) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob fresh(dst_agent(), *env, small_config());
  fresh.set_weights(evenly_spaced_weights(11));
  fresh.run(nullptr);
  ExtractionJob job(dst_agent(), *env, small_config());
  job.set_weights(evenly_spaced_weights(11));
  EXPECT_THROW(job.run([](const JobProgress& p) {
    return !(p.phase == JobPhase::pool && p.done == p.total);
  }),
               Error);
  EXPECT_EQ(job.num_candidates(), 0u);
  job.run(nullptr);
  EXPECT_EQ(job.num_candidates(), fresh.num_candidates());
  EXPECT_EQ(job.results().selected, fresh.results().selected);
  EXPECT_EQ(job.results().evaluated, fresh.results().evaluated);
}

}  // namespace
}  // namespace mofb::core
