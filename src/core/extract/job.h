// An extraction job (docs/extraction.md, "The steps", i-iv): from one frozen FB agent and an
// environment with the agent's spaces, a Pareto-front approximation for a set of preferences,
// with no learning.
//
// Late binding. A candidate's rollouts give its return over *every* objective of the
// environment, and the job keeps them. Preferences (weights, the objective subset, the
// utility, the hypervolume reference point) can change between runs: a new run selects from
// the cached returns and performs no environment step, unless it needs candidates or
// evaluations it has not seen (the reward embeddings of new weights under the embedding
// strategies, the top-k refinement of new weights under two-stage prescoring, or fresh
// evaluation episodes on a stochastic environment).
//
// Threads. run() blocks; start() runs it on a background thread, and wait(), progress() and
// cancel() may then be called from any thread. Everything else must not overlap a run.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/actor/actor_agent.h"
#include "core/env/environment.h"
#include "core/extract/candidate_cache.h"
#include "core/extract/job_config.h"
#include "core/extract/latent_policies.h"
#include "core/extract/pipeline.h"
#include "core/extract/preferences.h"
#include "core/extract/results.h"
#include "core/extract/rollouts.h"
#include "core/extract/utility.h"
#include "core/fb/fb_agent.h"
#include "core/pareto/point_set.h"
#include "core/util/error.h"

namespace mofb::core {

struct JobProgress {
  JobPhase phase = JobPhase::idle;
  std::size_t done = 0, total = 0;  // candidates (or weights) of the current phase
  std::uint64_t env_steps = 0;      // of this run so far
  double elapsed_seconds = 0.0;
};

enum class JobState { idle, running, succeeded, failed, canceled };

// The job holds what lasts between runs — the options, the preferences, the candidate cache
// (candidate_cache.h) and the adaptive search's state — and is the runner: run, start, wait,
// cancel, state and errors, the only code of an extraction that touches threads. A run is the
// pipeline of pipeline.h over the cache; sharding (job_shard.cpp) runs its first stage apart.
class ExtractionJob {
 public:
  // Error(invalid_argument) if env's spaces differ from the agent's. The agent must outlive
  // the job and must not be trained while it runs; env is cloned when it can be (so the
  // caller's environment stays untouched), otherwise used in place and must outlive the job.
  ExtractionJob(const FbAgent& agent, Environment& env, const ExtractionConfig& config);
  // The same for an agent with continuous actions (its policies act with the actor's mean and
  // its candidates are B of pool transitions' outcomes); waypoint candidates and pool
  // restarts, which need discrete actions, fail with Error(not_supported).
  ExtractionJob(const ActorFbAgent& agent, Environment& env, const ExtractionConfig& config);
  ~ExtractionJob();  // cancels and joins a background run
  ExtractionJob(const ExtractionJob&) = delete;
  ExtractionJob& operator=(const ExtractionJob&) = delete;

  const ExtractionConfig& config() const { return config_; }
  std::size_t reward_dim() const { return reward_dim_; }
  const EnvSpec& environment_spec() const { return env_->spec(); }
  // True when the environment could not be cloned and the caller's is used in place.
  bool uses_env_in_place() const { return owned_env_ == nullptr; }
  std::size_t z_dim() const { return policies_->z_dim(); }
  // The environment's picture and randomness (for reports).
  EnvLayout environment_layout() const { return env_->layout(); }
  bool environment_deterministic() const { return env_->deterministic(); }

  // --- Preferences (late-bound; Error(bad_state) while running) ---
  // Objective indices (< reward_dim, no repeats); empty = all. Resets the weights to the
  // default for the new count unless they match it.
  void set_objectives(std::vector<std::size_t> objectives);
  const std::vector<std::size_t>& objectives() const { return prefs_.objectives; }
  std::size_t num_objectives() const { return prefs_.objectives.size(); }
  // weights.dim must be num_objectives(); every value finite and >= 0, rows not all zero.
  void set_weights(PointSet weights);
  const PointSet& weights() const { return prefs_.weights; }
  void set_utility(Utility utility);
  // num_objectives() values, or empty for the default (the environment's, else the
  // coordinate-wise minimum of all evaluated returns minus 1). Every value must be finite
  // (Error invalid_argument naming ref[i]).
  void set_hv_reference(std::vector<double> ref);
  // The adaptive strategy: the environment steps the next run may take, counted from the
  // run's start (pool included), searching around its weights. The first run's budget is
  // config().search.budget; every successful run resets it to 0, so that a later run with new
  // preferences selects from the cache with no environment step unless a budget is set
  // again (a refinement run). Error(invalid_argument) for the other strategies.
  void set_search_budget(std::uint64_t env_steps);
  std::uint64_t search_budget() const { return search_budget_; }

  // --- Running ---
  // progress (optional) is called on the running thread; returning false cancels.
  using ProgressFn = std::function<bool(const JobProgress&)>;
  void run(const ProgressFn& progress);
  void start(ProgressFn progress);
  // Blocks until a background run ends; rethrows its error (no-op if none is running).
  void wait();
  void cancel();  // idempotent; a run ends with Error(canceled)
  JobState state() const { return state_.load(); }
  JobProgress progress() const;
  // The last run's failure (kind and message), if it failed or was cancelled.
  ErrorKind error_kind() const;
  std::string error_message() const;

  // --- Results of the last successful run (Error(bad_state) otherwise) ---
  using Results = ExtractionResults;
  const Results& results() const;

  // --- Sharding (docs/scaling.md; Error(bad_state) while running) ---
  // The first estimation stage of the next run, prepared so that processes can share it: on
  // every process with the same agent, environment, options and preferences it lists the same
  // candidates in the same order. Preparing it builds what the run would build first (the
  // pool's rollouts on the first call, the Gaussian candidates, the reward embeddings of the
  // weights); the stage is the full-horizon estimation of the candidates the weights choose
  // from that have none yet, or under two-stage estimation the prescoring of every candidate
  // without a prescore. Rollouts of a range of it (evaluate_planned) or returns imported from
  // elsewhere (import_planned) fill the cache; a run then finds them there and gives the
  // result a run that rolled them out itself gives (same fronts, selections, metrics, env
  // steps), the later stages (two-stage refinement, the adaptive search, fresh evaluations on
  // a stochastic environment) running in that process.
  struct ShardPlan {
    bool prescore = false;                // the stage is two-stage's prescoring
    std::uint64_t horizon = 0;            // of the stage's rollouts
    std::size_t chunk_size = 1;           // candidates that step in lockstep (a range's unit)
    std::vector<std::size_t> candidates;  // job candidate indices, in the stage's order
  };
  const ShardPlan& plan(const ProgressFn& progress);
  // Whether plan() was called and neither the preferences nor a run have changed it since.
  bool has_plan() const { return plan_valid_; }
  std::size_t plan_size() const { return plan_valid_ ? plan_.candidates.size() : 0; }
  // Shard `shard` of `num_shards` (>= 1): a range of whole chunks, the ranges in shard order
  // covering the plan, their sizes within one chunk of each other. Returns {first, count}.
  std::pair<std::size_t, std::size_t> shard_range(std::size_t shard, std::size_t num_shards) const;
  // Rolls out the plan's candidates [first, first + count): first on a chunk boundary, and
  // count whole chunks or up to the plan's end (Error out_of_range otherwise, since another
  // grouping could round the batched products differently).
  void evaluate_planned(std::size_t first, std::size_t count, const ProgressFn& progress);
  // The latents of the plan's candidates [first, first + count), into count * z_dim() doubles.
  void planned_latents(std::size_t first, std::size_t count, double* out) const;
  // Per planned candidate: its reward_dim undiscounted returns, reward_dim discounted returns
  // (zeros for a prescoring stage) and the env steps its rollouts took.
  std::size_t values_per_candidate() const { return 2 * reward_dim_ + 1; }
  // The values of the plan's candidates [first, first + count), which must have them (rolled
  // out or imported here), into count * values_per_candidate() doubles.
  void export_planned(std::size_t first, std::size_t count, double* out) const;
  // Stores exported values (count * values_per_candidate(), checked: finite, steps a whole
  // number) for the plan's candidates [first, first + count). A candidate that already has
  // values must be given the same ones (Error invalid_argument otherwise: the processes
  // disagree). The steps count as this job's, in the next run's total.
  void import_planned(std::size_t first, std::size_t count, const double* values);
  // Env steps taken by plan(), evaluate_planned() and import_planned() since the last run;
  // the next successful run counts them, and the seconds plan() and evaluate_planned() took.
  std::uint64_t pending_env_steps() const { return pending_steps_; }

  // --- The candidate cache, read-only (the front explorer, core/extract/explorer.h) ---
  // The estimate selections compare for candidate i (reward_dim values: undiscounted, or
  // discounted with config().select_discounted); empty until it has a full estimate.
  const std::vector<double>& candidate_selection_returns(std::size_t i) const {
    return cache_.selection_returns(i);
  }
  // Its undiscounted evaluation, or nullptr if no selection has evaluated it.
  const std::vector<double>* candidate_evaluation(std::size_t i) const {
    return cache_.estimate(i).evaluated ? &cache_.estimate(i).eval : nullptr;
  }
  // The utility as set, and as the last run applied it (an automatic reference resolved).
  const Utility& utility() const { return prefs_.utility; }
  const Utility& resolved_utility() const { return active_utility_; }
  const LatentPolicies& policies() const { return *policies_; }
  // The first evaluation episode of each candidate in `which`, step by step, on a clone of
  // the environment (the job's own and its caches are untouched; the env steps go to
  // `steps`, not to the job's counters). Error(not_supported) when the environment cannot be
  // cloned, bad_state while running.
  std::vector<EpisodeTrace> trace_candidates(const std::vector<std::size_t>& which,
                                             std::uint64_t& steps) const;

  // Lifetime counters.
  std::size_t num_candidates() const { return cache_.size(); }
  // Distinct observations the pool rollouts visited, and how many of them are candidates.
  std::size_t num_pool_observations() const {
    const PoolData& pool = cache_.pool();
    return pool.obs_dim == 0 ? 0 : pool.distinct_obs.size() / pool.obs_dim;
  }
  std::size_t num_pool_candidates() const { return cache_.num_pool_candidates(); }
  // Composite candidates through waypoints (config().waypoints).
  std::size_t num_route_candidates() const { return cache_.num_route_candidates(); }
  std::uint64_t total_env_steps() const { return cache_.total_env_steps(); }
  // Adaptive search generations over the job's life.
  std::size_t search_generations() const { return search_.generations; }

 private:
  // The constructors' shared part, once policies_ is set.
  ExtractionJob(std::unique_ptr<LatentPolicies> policies, Environment& env,
                const ExtractionConfig& config);

  std::unique_ptr<LatentPolicies> policies_;  // a view of the agent, which outlives the job
  std::unique_ptr<Environment> owned_env_;
  Environment* env_;
  ExtractionConfig config_;  // with the pool's horizon and seed, and the episodes, resolved
  std::size_t reward_dim_;
  std::uint64_t horizon_;

  Preferences prefs_;
  Utility active_utility_;  // prefs_.utility as the last run applied it
  CandidateCache cache_;
  SearchState search_;
  std::uint64_t search_budget_ = 0;
  // Sharding.
  ShardPlan plan_;
  bool plan_valid_ = false;
  std::uint64_t pending_steps_ = 0;
  double pending_seconds_ = 0.0;  // spent in plan() and evaluate_planned() since the last run

  // Run state.
  std::atomic<JobState> state_{JobState::idle};
  std::atomic<bool> cancel_{false};
  // Guards progress_, error_kind_, error_message_ and worker_ (state_ and cancel_ are atomic):
  // progress() and the error getters read them from other threads during a background run.
  mutable std::mutex mutex_;
  JobProgress progress_;
  ErrorKind error_kind_ = ErrorKind::internal;
  std::string error_message_;
  std::thread worker_;
  bool has_results_ = false;
  Results results_;

  void require_not_running(const char* what) const;
  // The runner: one run of the pipeline with its failure recorded (kind and message).
  void execute(const ProgressFn& progress);
  void record_failure(ErrorKind kind, const std::string& message);
  // The phases' context for a run (or a shard stage) that started at `start`: the job's
  // policies, environment and options, and a report that publishes progress and honours
  // cancellation.
  PhaseContext context(const ProgressFn& progress, double start);
  void report(const ProgressFn& progress, JobPhase phase, std::size_t done, std::size_t total,
              std::uint64_t steps, double start);
  void require_plan(std::size_t first, std::size_t count, const char* what) const;
};

}  // namespace mofb::core
