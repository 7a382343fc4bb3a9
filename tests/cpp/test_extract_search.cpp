// Selection and search in extraction jobs: the paper's per-weight candidate subsets, ties
// broken toward non-dominated candidates, and the adaptive strategy's search (budget,
// determinism, late binding, refinement runs, misuse).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/pareto/dominance.h"
#include "core/pareto/weights.h"
#include "extract_fixture.h"

namespace mofb::core {
namespace {

// True when no point of `front` dominates `p` (over its first `dim` values).
bool on_front(const PointSet& front, const double* p) {
  for (std::size_t f = 0; f < front.size(); ++f) {
    if (dominates(front.point(f), p, front.dim)) return false;
  }
  return true;
}

ExtractionConfig adaptive_config(std::uint64_t budget, int threads = 1) {
  ExtractionConfig c = small_config(threads);
  c.strategy = CandidateStrategy::adaptive;
  c.search.budget = budget;
  return c;
}

TEST(PaperSubsets, EachWeightChoosesFromItsOwnSubset) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob whole(dst_agent(), *env, small_config());
  whole.set_weights(evenly_spaced_weights(21));
  whole.run(nullptr);

  ExtractionConfig c = small_config();
  c.subset_size = 8;
  ExtractionJob subsets(dst_agent(), *env, c);
  subsets.set_weights(evenly_spaced_weights(21));
  subsets.run(nullptr);
  const auto& r = subsets.results();
  // Only the candidates in some subset are rolled out: at most 21 x 8 of them.
  EXPECT_LT(r.env_steps, whole.results().env_steps);
  std::set<std::size_t> distinct(r.selected.begin(), r.selected.end());
  EXPECT_LE(distinct.size(), 21u);
  // No weight's choice beats the whole pool's choice for it under the linear utility.
  for (std::size_t w = 0; w < 21; ++w) {
    const double* weight = r.weights.point(w);
    const double subset_value = weight[0] * r.estimated[w * 2] + weight[1] * r.estimated[w * 2 + 1];
    const auto& best = whole.results().estimated;
    EXPECT_LE(subset_value, weight[0] * best[w * 2] + weight[1] * best[w * 2 + 1] + 1e-9);
  }
  // The subsets depend on the seed and the weight index only: the same run repeats exactly,
  // on any thread count; another seed draws other subsets.
  c.threads = 2;
  ExtractionJob again(dst_agent(), *env, c);
  again.set_weights(evenly_spaced_weights(21));
  again.run(nullptr);
  EXPECT_EQ(again.results().selected, r.selected);
  c.seed = 12;
  ExtractionJob other(dst_agent(), *env, c);
  other.set_weights(evenly_spaced_weights(21));
  other.run(nullptr);
  EXPECT_NE(other.results().selected, r.selected);
}

TEST(PaperSubsets, ASubsetAsLargeAsThePoolIsTheWholePool) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob whole(dst_agent(), *env, small_config());
  whole.run(nullptr);
  ExtractionConfig c = small_config();
  c.subset_size = 1u << 20;
  ExtractionJob subsets(dst_agent(), *env, c);
  subsets.run(nullptr);
  EXPECT_EQ(subsets.results().selected, whole.results().selected);
  EXPECT_EQ(subsets.results().env_steps, whole.results().env_steps);
}

TEST(Selection, TiesGoToNonDominatedCandidates) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob job(dst_agent(), *env, small_config());
  // Every candidate ties under a constant utility; so does every candidate that reaches the
  // same treasure under the weight (1, 0), whatever its detour.
  job.set_utility(Utility::callback([](const double*, const double*, std::size_t) { return 0.0; }));
  job.set_weights(PointSet(2, {1.0, 0.0, 0.0, 1.0, 0.5, 0.5}));
  job.run(nullptr);
  const auto& r = job.results();
  for (std::size_t w = 0; w < 3; ++w) {
    EXPECT_TRUE(on_front(r.archive_front, r.estimated.data() + w * 2)) << "weight " << w;
  }
  job.set_utility(Utility::linear());
  job.run(nullptr);
  for (std::size_t w = 0; w < 3; ++w) {
    EXPECT_TRUE(on_front(job.results().archive_front, job.results().estimated.data() + w * 2))
        << "weight " << w;
  }
}

TEST(AdaptiveSearch, SpendsItsBudgetAndOnlyAddsToTheArchive) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob none(dst_agent(), *env, adaptive_config(0));
  none.set_weights(evenly_spaced_weights(21));
  none.run(nullptr);
  EXPECT_EQ(none.search_generations(), 0u);

  const std::uint64_t budget = 30000;
  ExtractionJob job(dst_agent(), *env, adaptive_config(budget));
  job.set_weights(evenly_spaced_weights(21));
  job.run(nullptr);
  const auto& r = job.results();
  EXPECT_GT(job.search_generations(), 1u);
  EXPECT_GT(job.num_candidates(), none.num_candidates());
  // The last generation is fitted into the rest of the budget by the mean episode length so
  // far, so the run ends near the budget, never far past it.
  EXPECT_GE(r.env_steps, budget * 9 / 10);
  EXPECT_LE(r.env_steps, budget + 8 * 100);
  // The search keeps every candidate it rolled out: the archive can only improve.
  EXPECT_GE(r.archive_metrics.recovered, none.results().archive_metrics.recovered);
  EXPECT_GE(r.archive_metrics.hypervolume, none.results().archive_metrics.hypervolume - 1e-9);
}

TEST(AdaptiveSearch, SameResultsWithOneAndTwoThreads) {
  auto env = make_builtin("dst-concave", {});
  ExtractionJob one(dst_agent(), *env, adaptive_config(20000, 1));
  ExtractionJob two(dst_agent(), *env, adaptive_config(20000, 2));
  for (ExtractionJob* job : {&one, &two}) {
    job->set_utility(Utility::chebyshev({}));
    job->set_weights(evenly_spaced_weights(41));
    job->run(nullptr);
  }
  EXPECT_EQ(one.num_candidates(), two.num_candidates());
  EXPECT_EQ(one.search_generations(), two.search_generations());
  EXPECT_EQ(one.results().selected, two.results().selected);
  EXPECT_EQ(one.results().latents, two.results().latents);
  EXPECT_EQ(one.results().env_steps, two.results().env_steps);
}

TEST(AdaptiveSearch, NewPreferencesSelectFromTheCacheUntilARefinementRun) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob job(dst_agent(), *env, adaptive_config(20000));
  job.run(nullptr);
  EXPECT_EQ(job.search_budget(), 0u);  // spent by the first run
  const std::size_t candidates = job.num_candidates();
  job.set_weights(evenly_spaced_weights(101));
  job.set_utility(Utility::chebyshev({}));
  job.run(nullptr);
  EXPECT_EQ(job.results().env_steps, 0u);
  EXPECT_EQ(job.num_candidates(), candidates);
  // A refinement run searches around the new weights, within its own budget.
  const std::size_t generations = job.search_generations();
  job.set_search_budget(5000);
  job.run(nullptr);
  EXPECT_GT(job.results().env_steps, 0u);
  EXPECT_LE(job.results().env_steps, 5000u + 8 * 100);
  EXPECT_GT(job.num_candidates(), candidates);
  EXPECT_GT(job.search_generations(), generations);
}

TEST(AdaptiveSearch, MisuseIsRefused) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob plain(dst_agent(), *env, small_config());
  EXPECT_THROW(plain.set_search_budget(1000), Error);
  ExtractionConfig c = adaptive_config(1000);
  c.subset_size = 96;
  EXPECT_THROW(ExtractionJob(dst_agent(), *env, c), Error);
  c = adaptive_config(1000);
  c.prescore_horizon = 5;
  EXPECT_THROW(ExtractionJob(dst_agent(), *env, c), Error);
  c = adaptive_config(1000);
  c.search.min_step = 2.0;  // above initial_step
  EXPECT_THROW(ExtractionJob(dst_agent(), *env, c), Error);
  c = adaptive_config(1000);
  c.search.shrink = 1.0;
  EXPECT_THROW(ExtractionJob(dst_agent(), *env, c), Error);
  c = adaptive_config(1000);
  c.search.children = 0;
  EXPECT_THROW(ExtractionJob(dst_agent(), *env, c), Error);
}

}  // namespace
}  // namespace mofb::core
