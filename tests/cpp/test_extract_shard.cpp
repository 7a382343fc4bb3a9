// Sharded extraction (ExtractionJob::plan / evaluate_planned / export_planned /
// import_planned): jobs that split the first estimation stage and merge the returns give the
// results of one job that ran alone, bit for bit, for every strategy and on a stochastic
// environment; bad ranges, values and call orders are refused before anything changes.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <memory>
#include <vector>

#include "core/env/registry.h"
#include "core/extract/job.h"
#include "core/util/random.h"
#include "core_errors.h"
#include "env_architecture.h"
#include "extract_fixture.h"

namespace mofb::core {
namespace {

// A chain of 6 cells whose moves slip (go the other way) with probability 0.25, drawn from the
// reset seed: rollouts depend on their seeds, so on common random numbers across processes.
class SlipperyChain final : public Environment {
 public:
  SlipperyChain() : Environment(make_spec()) {}
  static EnvSpec make_spec() {
    EnvSpec s;
    s.name = "slippery-chain";
    s.obs_dim = 1;
    s.num_actions = 2;
    s.reward_dim = 2;
    s.max_steps = 12;
    s.obs_low = {0};
    s.obs_high = {5};
    complete_spec(s);
    return s;
  }
  std::unique_ptr<Environment> clone() const override { return std::make_unique<SlipperyChain>(); }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override {
    stream_ = RandomStream(seed, 99);
    obs[0] = cell_ = 0;
  }
  StepOutcome do_step(int action, double* obs, double* reward) override {
    const bool slip = stream_.uniform() < 0.25;
    const int move = (action == 1) != slip ? 1 : -1;
    cell_ = std::max(0, std::min(5, cell_ + move));
    obs[0] = cell_;
    reward[0] = cell_ == 5 ? 10.0 : 0.0;  // the far end
    reward[1] = cell_ == 0 ? 0.5 : -0.1;  // staying home
    return {cell_ == 5, false};
  }

 private:
  RandomStream stream_{0, 99};
  int cell_ = 0;
};

const FbAgent& chain_agent() {
  static const std::unique_ptr<FbAgent> agent = [] {
    SlipperyChain env;
    FbHyperparameters hp;
    hp.batch_size = 32;
    hp.random_steps = 300;
    auto a = std::make_unique<FbAgent>(architecture_for(env, 16, 32, 5), hp, 2);
    a->train_online(env, 1500, nullptr, 0);
    return a;
  }();
  return *agent;
}

void expect_same_results(const ExtractionJob::Results& a, const ExtractionJob::Results& b) {
  EXPECT_EQ(a.selected, b.selected);
  EXPECT_EQ(a.latents, b.latents);
  EXPECT_EQ(a.estimated, b.estimated);
  EXPECT_EQ(a.evaluated, b.evaluated);
  EXPECT_EQ(a.evaluated_discounted, b.evaluated_discounted);
  EXPECT_EQ(a.selected_front.values, b.selected_front.values);
  EXPECT_EQ(a.archive_front.values, b.archive_front.values);
  EXPECT_EQ(a.hv_reference, b.hv_reference);
  EXPECT_EQ(a.selected_metrics.hypervolume, b.selected_metrics.hypervolume);
  EXPECT_EQ(a.archive_metrics.hypervolume, b.archive_metrics.hypervolume);
  EXPECT_EQ(a.archive_metrics.recovered, b.archive_metrics.recovered);
  EXPECT_EQ(a.env_steps, b.env_steps);
}

struct Extraction {
  const FbAgent* agent;
  std::function<std::unique_ptr<Environment>()> make_env;
  ExtractionConfig config;
};

// One job alone, and `shards` jobs ("processes") that split the plan: shard 0 runs after
// importing every other shard's export. Returns both results.
std::pair<ExtractionJob::Results, ExtractionJob::Results> alone_and_sharded(const Extraction& s,
                                                                            std::size_t shards) {
  auto env = s.make_env();
  ExtractionJob alone(*s.agent, *env, s.config);
  alone.run(nullptr);
  std::vector<std::unique_ptr<Environment>> envs;
  std::vector<std::unique_ptr<ExtractionJob>> jobs;
  std::vector<std::size_t> planned;
  for (std::size_t r = 0; r < shards; ++r) {
    envs.push_back(s.make_env());
    jobs.push_back(std::make_unique<ExtractionJob>(*s.agent, *envs.back(), s.config));
    const ExtractionJob::ShardPlan& plan = jobs.back()->plan(nullptr);
    if (r == 0) planned = plan.candidates;
    EXPECT_EQ(plan.candidates, planned) << "every process lists the same candidates";
    const auto [first, count] = jobs.back()->shard_range(r, shards);
    jobs.back()->evaluate_planned(first, count, nullptr);
  }
  ExtractionJob& root = *jobs.front();
  const std::size_t stride = root.values_per_candidate();
  for (std::size_t r = 1; r < shards; ++r) {
    const auto [first, count] = jobs[r]->shard_range(r, shards);
    std::vector<double> values(count * stride);
    jobs[r]->export_planned(first, count, values.data());
    root.import_planned(first, count, values.data());
  }
  // Nothing of the stage is left for the run to roll out: the merge filled the cache.
  const std::uint64_t pending = root.pending_env_steps();
  EXPECT_TRUE(root.plan(nullptr).candidates.empty());
  EXPECT_EQ(root.pending_env_steps(), pending);
  root.run(nullptr);
  return {alone.results(), root.results()};
}

Extraction dst_setup() {
  ExtractionConfig c = small_config();
  c.gaussian_count = 700;
  return {&dst_agent(), [] { return make_builtin("dst-convex", {}); }, c};
}

TEST(ExtractShard, TwoAndFourShardsGiveTheResultsOfOneJob) {
  for (std::size_t shards : {1u, 2u, 4u}) {
    const auto [alone, sharded] = alone_and_sharded(dst_setup(), shards);
    expect_same_results(alone, sharded);
  }
}

TEST(ExtractShard, OnAStochasticEnvironmentWithEpisodesAndEvaluations) {
  ExtractionConfig c = small_config(2);
  c.gaussian_count = 300;
  c.episodes_per_candidate = 3;
  c.eval_episodes = 5;
  const Extraction s{&chain_agent(), [] { return std::make_unique<SlipperyChain>(); }, c};
  const auto [alone, sharded] = alone_and_sharded(s, 3);
  expect_same_results(alone, sharded);
  // The estimates are means over 3 slippery episodes: not all whole numbers.
  bool fractional = false;
  for (double v : alone.estimated) fractional = fractional || v != std::floor(v);
  EXPECT_TRUE(fractional);
}

TEST(ExtractShard, WaypointCandidatesMergeToo) {
  Extraction waypoints = dst_setup();
  waypoints.config.pool.restart_ratio = 0.5;
  waypoints.config.waypoints.max_hop = 3.0;
  Extraction adaptive = waypoints;
  adaptive.config.strategy = CandidateStrategy::adaptive;
  adaptive.config.search.budget = 60000;
  for (const Extraction* s : {&waypoints, &adaptive}) {
    const auto [alone, sharded] = alone_and_sharded(*s, 3);
    expect_same_results(alone, sharded);
    std::size_t composites = 0;
    for (const CandidateRoute& r : alone.routes) composites += !r.empty();
    for (std::size_t w = 0; w < alone.routes.size(); ++w)
      EXPECT_EQ(alone.routes[w].waypoints, sharded.routes[w].waypoints);
    std::cout << "[ shards ] " << composites << " of " << alone.routes.size()
              << " selections are composite\n";
  }
}

TEST(ExtractShard, TwoStageAdaptiveAndEmbeddingStrategiesMergeToo) {
  Extraction two_stage = dst_setup();
  two_stage.config.prescore_horizon = 8;
  two_stage.config.top_k = 4;
  Extraction adaptive = dst_setup();
  adaptive.config.strategy = CandidateStrategy::adaptive;
  adaptive.config.search.budget = 60000;
  Extraction embedding = dst_setup();
  embedding.config.strategy = CandidateStrategy::pool_plus_embedding;
  embedding.config.subset_size = 96;
  for (const Extraction* s : {&two_stage, &adaptive, &embedding}) {
    const auto [alone, sharded] = alone_and_sharded(*s, 2);
    expect_same_results(alone, sharded);
  }
}

TEST(ExtractShard, ShardRangesAreWholeChunksCoveringThePlan) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob job(dst_agent(), *env, dst_setup().config);
  const ExtractionJob::ShardPlan& plan = job.plan(nullptr);
  ASSERT_GT(plan.candidates.size(), 3 * plan.chunk_size);
  for (std::size_t shards : {1u, 2u, 3u, 7u, 64u}) {
    std::size_t next = 0;
    for (std::size_t r = 0; r < shards; ++r) {
      const auto [first, count] = job.shard_range(r, shards);
      EXPECT_EQ(first, next);
      // A range starts at a chunk boundary, or is an empty one past the last candidate (more
      // shards than chunks; the plan's size need not be a whole number of chunks).
      EXPECT_TRUE(first % plan.chunk_size == 0 || (count == 0 && first == plan.candidates.size()))
          << "shard " << r << " of " << shards << " starts at " << first;
      next = first + count;
    }
    EXPECT_EQ(next, plan.candidates.size()) << shards;
  }
  expect_error(ErrorKind::out_of_range, [&] { job.shard_range(2, 2); });
  expect_error(ErrorKind::invalid_argument, [&] { job.shard_range(0, 0); });
}

TEST(ExtractShard, BadRangesValuesAndOrdersAreRefusedAndChangeNothing) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob job(dst_agent(), *env, dst_setup().config);
  std::vector<double> values(job.values_per_candidate());
  expect_error(ErrorKind::bad_state, [&] { job.evaluate_planned(0, 1, nullptr); });  // no plan
  const ExtractionJob::ShardPlan& plan = job.plan(nullptr);
  const std::size_t n = plan.candidates.size(), size = plan.chunk_size;
  const std::string unaligned =
      error_message(ErrorKind::out_of_range, [&] { job.evaluate_planned(1, size, nullptr); });
  EXPECT_NE(unaligned.find("whole chunks"), std::string::npos) << unaligned;
  expect_error(ErrorKind::out_of_range, [&] { job.evaluate_planned(0, n + 1, nullptr); });
  expect_error(ErrorKind::bad_state, [&] { job.export_planned(0, 1, values.data()); });
  job.evaluate_planned(0, size, nullptr);
  job.export_planned(0, 1, values.data());
  EXPECT_EQ(values.back(), std::floor(values.back()));
  EXPECT_GT(values.back(), 0.0);  // the candidate's env steps
  // Importing what this job has: the same values pass, others are a disagreement.
  job.import_planned(0, 1, values.data());
  std::vector<double> other = values;
  other[0] += 1.0;
  const std::string disagree =
      error_message(ErrorKind::invalid_argument, [&] { job.import_planned(0, 1, other.data()); });
  EXPECT_NE(disagree.find("differ"), std::string::npos) << disagree;
  other = values;
  other[1] = std::nan("");
  const std::uint64_t pending = job.pending_env_steps();
  const std::string nan = error_message(ErrorKind::invalid_argument,
                                        [&] { job.import_planned(size, 1, other.data()); });
  EXPECT_NE(nan.find("values[1]"), std::string::npos) << nan;
  other[1] = 0.0;
  other.back() = 2.5;
  expect_error(ErrorKind::invalid_argument, [&] { job.import_planned(size, 1, other.data()); });
  EXPECT_EQ(job.pending_env_steps(), pending);
  // New preferences make the plan stale.
  job.set_weights(job.weights());
  expect_error(ErrorKind::bad_state, [&] { job.export_planned(0, 1, values.data()); });
}

}  // namespace
}  // namespace mofb::core
