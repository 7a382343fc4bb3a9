// Extraction jobs in the core: late binding (no environment steps for new preferences),
// determinism across thread counts, two-stage prescoring, the strategies, cancellation and
// misuse.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <new>

#include "core/env/registry.h"
#include "core/extract/job.h"
#include "core/extract/protocols.h"
#include "core/pareto/weights.h"
#include "extract_fixture.h"

namespace mofb::core {
namespace {

TEST(ExtractionJob, RunsAndReportsFrontsAndMetrics) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob job(dst_agent(), *env, small_config());
  job.set_weights(evenly_spaced_weights(21));
  job.run(nullptr);
  const auto& r = job.results();
  EXPECT_EQ(r.selected.size(), 21u);
  EXPECT_EQ(r.latents.size(), 21u * 32);
  EXPECT_EQ(r.evaluated.size(), 21u * 2);
  EXPECT_GT(r.env_steps, 0u);
  EXPECT_GE(r.selected_front.size(), 1u);
  EXPECT_GE(r.archive_front.size(), r.selected_front.size());
  EXPECT_TRUE(r.archive_metrics.has_reference);
  EXPECT_EQ(r.archive_metrics.reference_size, 10u);
  EXPECT_GE(r.archive_metrics.recovered, r.selected_metrics.recovered);
  EXPECT_EQ(r.hv_reference, (std::vector<double>{0.0, -25.0}));
  // Every distinct visited observation up to the pool size, plus the Gaussian latents.
  EXPECT_EQ(job.num_pool_candidates(), std::min<std::size_t>(64, job.num_pool_observations()));
  EXPECT_GT(job.num_pool_candidates(), 10u);
  EXPECT_EQ(job.num_candidates(), job.num_pool_candidates() + 64u);
  // A deterministic environment: the evaluation repeats the estimate.
  EXPECT_EQ(r.estimated, r.evaluated);
  // Every selected return is a candidate's return that the archive front weakly dominates.
  EXPECT_EQ(job.state(), JobState::succeeded);
}

TEST(ExtractionJob, NewPreferencesCostNoEnvironmentSteps) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob job(dst_agent(), *env, small_config());
  job.run(nullptr);
  const std::uint64_t first = job.total_env_steps();
  ASSERT_GT(first, 0u);
  job.set_weights(evenly_spaced_weights(1001));
  job.run(nullptr);
  EXPECT_EQ(job.results().env_steps, 0u);
  job.set_objectives({1});
  job.run(nullptr);
  EXPECT_EQ(job.results().env_steps, 0u);
  EXPECT_EQ(job.results().selected_front.dim, 1u);
  job.set_objectives({});
  job.set_utility(Utility::chebyshev({124.0, 0.0}));
  job.run(nullptr);
  EXPECT_EQ(job.results().env_steps, 0u);
  EXPECT_EQ(job.total_env_steps(), first);
}

TEST(ExtractionJob, SameResultsWithOneAndTwoThreads) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob one(dst_agent(), *env, small_config(1));
  ExtractionJob two(dst_agent(), *env, small_config(2));
  one.run(nullptr);
  two.run(nullptr);
  EXPECT_EQ(one.results().selected, two.results().selected);
  EXPECT_EQ(one.results().estimated, two.results().estimated);
  EXPECT_EQ(one.results().archive_front.values, two.results().archive_front.values);
  EXPECT_EQ(one.results().env_steps, two.results().env_steps);
}

TEST(ExtractionJob, StrategiesBuildTheirCandidates) {
  auto env = make_builtin("dst-convex", {});
  ExtractionConfig c = small_config();
  c.strategy = CandidateStrategy::embedding_only;
  ExtractionJob embedding(dst_agent(), *env, c);
  embedding.set_weights(evenly_spaced_weights(5));
  embedding.run(nullptr);
  EXPECT_EQ(embedding.num_candidates(), 5u);  // one z_r per weight
  c.strategy = CandidateStrategy::pool_plus_embedding;
  ExtractionJob plus(dst_agent(), *env, c);
  plus.set_weights(evenly_spaced_weights(5));
  plus.run(nullptr);
  EXPECT_EQ(plus.num_candidates(), plus.num_pool_candidates() + 5u);
  c.strategy = CandidateStrategy::pool_only;
  ExtractionJob pool(dst_agent(), *env, c);
  pool.run(nullptr);
  EXPECT_EQ(pool.num_candidates(), pool.num_pool_candidates());
  // A pool smaller than the distinct observations: a seeded subset of that size.
  c.pool.pool_size = 8;
  ExtractionJob subset(dst_agent(), *env, c);
  subset.run(nullptr);
  EXPECT_EQ(subset.num_pool_candidates(), 8u);
  EXPECT_GT(subset.num_pool_observations(), 8u);
}

TEST(ExtractionJob, TwoStagePrescoringRefinesTopK) {
  auto env = make_builtin("dst-convex", {});
  ExtractionConfig c = small_config();
  c.prescore_horizon = 5;
  c.top_k = 4;
  ExtractionJob job(dst_agent(), *env, c);
  job.run(nullptr);
  EXPECT_EQ(job.results().selected.size(), 11u);
}

TEST(ExtractionJob, CancelFromProgressAndFromAnotherThread) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob job(dst_agent(), *env, small_config());
  EXPECT_THROW(job.run([](const JobProgress&) { return false; }), Error);
  EXPECT_EQ(job.state(), JobState::canceled);
  EXPECT_EQ(job.error_kind(), ErrorKind::canceled);
  EXPECT_THROW(job.results(), Error);
  job.start(nullptr);
  job.cancel();
  job.cancel();
  try {
    job.wait();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::canceled);
  }
  // Runs again after a cancellation.
  job.run(nullptr);
  EXPECT_EQ(job.state(), JobState::succeeded);
}

// An allocation failure inside a run is the same error, out_of_memory, whether the run is
// run() or start() + wait() (the C API maps it to MOFB_ENOMEM on both paths); the job then
// runs again. The failure is injected by a progress callback that throws std::bad_alloc.
TEST(ExtractionJob, OutOfMemoryIsOneErrorKindOnBothPaths) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob job(dst_agent(), *env, small_config());
  const auto fail_allocation = [](const JobProgress&) -> bool { throw std::bad_alloc(); };
  try {
    job.run(fail_allocation);
    FAIL() << "run() did not report the allocation failure";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::out_of_memory);
  }
  EXPECT_EQ(job.state(), JobState::failed);
  EXPECT_EQ(job.error_kind(), ErrorKind::out_of_memory);
  job.start(fail_allocation);
  try {
    job.wait();
    FAIL() << "wait() did not report the allocation failure";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::out_of_memory);
    EXPECT_STREQ(e.what(), "out of memory");
  }
  EXPECT_EQ(job.error_kind(), ErrorKind::out_of_memory);
  job.run(nullptr);
  EXPECT_EQ(job.state(), JobState::succeeded);
}

// The automatic Chebyshev utility's bounds: by default those of the non-dominated returns, so
// that a dominated candidate (here one that reaches no treasure and wanders for 100 steps)
// does not stretch the scales; over every return as in 1.0 on request.
TEST(ChebyshevNormalisation, ArchiveBoundsIgnoreDominatedCandidates) {
  const PointSet returns(2, {1.0, -1.0, 124.0, -19.0, 0.0, -100.0, 1.0, -1.0, 50.0, -30.0});
  std::vector<double> best, worst;
  normalisation_bounds(returns, ChebyshevNormalisation::archive, best, worst);
  EXPECT_EQ(best, (std::vector<double>{124.0, -1.0}));
  EXPECT_EQ(worst, (std::vector<double>{1.0, -19.0}));  // (0, -100) and (50, -30) are dominated
  normalisation_bounds(returns, ChebyshevNormalisation::all_candidates, best, worst);
  EXPECT_EQ(best, (std::vector<double>{124.0, -1.0}));
  EXPECT_EQ(worst, (std::vector<double>{0.0, -100.0}));
  // The utility resolved from archive bounds scales time by 18, not 99: a weight's direction
  // among the non-dominated points no longer depends on how bad the worst candidate is.
  const Utility u = Utility::chebyshev({}).resolved({124.0, -1.0}, {1.0, -19.0});
  ASSERT_EQ(u.reference().size(), 2u);
  EXPECT_DOUBLE_EQ(u.reference()[1], -1.0 + 0.01 * 18.0);
}

TEST(ExtractionJob, BadPreferencesAreRefused) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob job(dst_agent(), *env, small_config());
  EXPECT_THROW(job.set_objectives({2}), Error);
  EXPECT_THROW(job.set_objectives({0, 0}), Error);
  EXPECT_THROW(job.set_weights(PointSet(2, {0.5, NAN})), Error);
  EXPECT_THROW(job.set_weights(PointSet(2, {-0.5, 1.5})), Error);
  EXPECT_THROW(job.set_weights(PointSet(2, {0.0, 0.0})), Error);
  EXPECT_THROW(job.set_weights(PointSet(3, {0.2, 0.3, 0.5})), Error);
  job.set_utility(Utility::chebyshev({1.0}));
  EXPECT_THROW(job.run(nullptr), Error);
  auto other = make_builtin("ftn-5", {});
  EXPECT_THROW(ExtractionJob(dst_agent(), *other, small_config()), Error);
}

// Every rule of meaning is the core's (core/extract/job_config.h): a job made from C++
// directly refuses what the C API refuses, naming the option.
TEST(ExtractionJob, AJobMadeDirectlyRefusesOptionsWithoutMeaning) {
  auto env = make_builtin("dst-convex", {});
  const auto refused = [&](const char* option, ErrorKind kind, auto change) {
    ExtractionConfig c = small_config();
    change(c);
    try {
      ExtractionJob job(dst_agent(), *env, c);
      ADD_FAILURE() << option << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), kind) << option;
      EXPECT_NE(std::string(e.what()).find(option), std::string::npos) << e.what();
    }
  };
  refused("gamma", ErrorKind::invalid_argument, [](ExtractionConfig& c) { c.gamma = 2.0; });
  refused("pool_epsilon", ErrorKind::invalid_argument,
          [](ExtractionConfig& c) { c.pool.epsilon = std::nan(""); });
  refused("match_tolerance", ErrorKind::invalid_argument,
          [](ExtractionConfig& c) { c.tolerance = -1.0; });
  refused("top_k", ErrorKind::out_of_range, [](ExtractionConfig& c) {
    c.prescore_horizon = 5;
    c.top_k = 0;
  });
  refused("pool_size", ErrorKind::out_of_range, [](ExtractionConfig& c) { c.pool.pool_size = 0; });
  refused("eval_episodes", ErrorKind::out_of_range,
          [](ExtractionConfig& c) { c.eval_episodes = 0; });
  // The embedding-only strategy needs no pool candidates.
  ExtractionConfig embeddings = small_config();
  embeddings.strategy = CandidateStrategy::embedding_only;
  embeddings.pool.pool_size = 0;
  EXPECT_NO_THROW(ExtractionJob(dst_agent(), *env, embeddings));
}

// An agent that took no gradient update is refused unless the untrained control is asked for,
// by a job made in C++ as by the C API.
TEST(ExtractionJob, AnUntrainedAgentNeedsAllowUntrained) {
  auto env = make_builtin("dst-convex", {});
  const FbAgent untrained(architecture_for(*env, 32, 64, /*seed=*/3), FbHyperparameters{},
                          env->spec().reward_dim);
  try {
    ExtractionJob job(untrained, *env, small_config());
    ADD_FAILURE() << "an untrained agent was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_state);
    EXPECT_NE(std::string(e.what()).find("allow_untrained"), std::string::npos) << e.what();
  }
  ExtractionConfig control = small_config();
  control.allow_untrained = true;
  EXPECT_NO_THROW(ExtractionJob(untrained, *env, control));
}

// The protocol presets set the options the protocol fixes and leave the others.
TEST(SelectionProtocol, PaperSetsSubsetsAndEpisodesOnly) {
  ExtractionConfig c = small_config();
  apply_protocol(c, SelectionProtocol::paper);
  EXPECT_EQ(c.subset_size, 96u);
  EXPECT_EQ(c.episodes_per_candidate, 3u);
  EXPECT_EQ(c.eval_episodes, 20u);
  EXPECT_EQ(c.gaussian_count, small_config().gaussian_count);
  apply_protocol(c, SelectionProtocol::whole_pool);
  EXPECT_EQ(c.subset_size, 0u);
  EXPECT_EQ(c.episodes_per_candidate, 1u);
  EXPECT_EQ(c.eval_episodes, 1u);
}

}  // namespace
}  // namespace mofb::core
