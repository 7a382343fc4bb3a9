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
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/actor/actor_agent.h"
#include "core/env/environment.h"
#include "core/extract/candidates.h"
#include "core/extract/job_config.h"
#include "core/extract/latent_policies.h"
#include "core/extract/rollouts.h"
#include "core/extract/utility.h"
#include "core/extract/waypoints.h"
#include "core/fb/fb_agent.h"
#include "core/pareto/point_set.h"
#include "core/util/error.h"

namespace mofb::core {

// Quality of one front against the environment's reference front (undiscounted returns for
// recovery, IGD, EUM and MUL; gamma-discounted returns for the hypervolume).
struct FrontMetrics {
  std::size_t points = 0;
  bool has_reference = false;
  std::size_t reference_size = 0;
  std::size_t recovered = 0;
  double hypervolume = 0.0;
  double igd = 0.0, igd_plus = 0.0;  // against the reference front (NaN without one)
  double eum = 0.0;                  // mean over the job's weights of max_front w . R
  double mul = 0.0;                  // maximum utility loss against the reference (NaN without)
  double sparsity = 0.0;
};

// The values are those of the C API's mofb_job_phase (search was added after done).
enum class JobPhase { idle, pool, prescore, estimate, evaluate, done, search };

struct JobProgress {
  JobPhase phase = JobPhase::idle;
  std::size_t done = 0, total = 0;  // candidates (or weights) of the current phase
  std::uint64_t env_steps = 0;      // of this run so far
  double elapsed_seconds = 0.0;
};

enum class JobState { idle, running, succeeded, failed, canceled };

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
  const std::vector<std::size_t>& objectives() const { return objectives_; }
  std::size_t num_objectives() const { return objectives_.size(); }
  // weights.dim must be num_objectives(); every value finite and >= 0, rows not all zero.
  void set_weights(PointSet weights);
  const PointSet& weights() const { return weights_; }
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
  struct Results {
    PointSet weights;  // over objectives
    std::vector<std::size_t> objectives;
    std::vector<std::size_t> selected;   // candidate index per weight
    std::vector<double> latents;         // weights x d (a composite's: its last hop's)
    std::vector<CandidateRoute> routes;  // per weight: the hops before it (empty: pi_z alone)
    std::vector<double> estimated;       // weights x reward_dim, undiscounted estimates
    std::vector<double> evaluated;       // weights x reward_dim, undiscounted evaluations
    std::vector<double> evaluated_discounted;
    PointSet selected_front, archive_front;  // undiscounted, over objectives
    FrontMetrics selected_metrics, archive_metrics;
    std::vector<double> hv_reference;
    PointSet reference_front;     // the environment's (undiscounted), if it has one
    std::uint64_t env_steps = 0;  // of that run
    double seconds = 0.0;
    // When every weight chose from one list: its candidates, one per distinct estimate (the
    // lowest index), ascending; empty when each weight had its own list (per-weight reward
    // embeddings, subsets, two-stage top-k).
    std::vector<std::size_t> shared_choices;
  };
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
    return selection_returns(i);
  }
  // Its undiscounted evaluation, or nullptr if no selection has evaluated it.
  const std::vector<double>* candidate_evaluation(std::size_t i) const {
    return estimates_[i].evaluated ? &estimates_[i].eval : nullptr;
  }
  // The utility as set, and as the last run applied it (an automatic reference resolved).
  const Utility& utility() const { return utility_; }
  const Utility& resolved_utility() const { return active_utility_; }
  const LatentPolicies& policies() const { return *policies_; }
  // The first evaluation episode of each candidate in `which`, step by step, on a clone of
  // the environment (the job's own and its caches are untouched; the env steps go to
  // `steps`, not to the job's counters). Error(not_supported) when the environment cannot be
  // cloned, bad_state while running.
  std::vector<EpisodeTrace> trace_candidates(const std::vector<std::size_t>& which,
                                             std::uint64_t& steps) const;

  // Lifetime counters.
  std::size_t num_candidates() const { return candidates_.size() / policies_->z_dim(); }
  // Distinct observations the pool rollouts visited, and how many of them are candidates.
  std::size_t num_pool_observations() const {
    return pool_.obs_dim == 0 ? 0 : pool_.distinct_obs.size() / pool_.obs_dim;
  }
  std::size_t num_pool_candidates() const { return num_pool_candidates_; }
  // Composite candidates through waypoints (config().waypoints).
  std::size_t num_route_candidates() const { return num_route_candidates_; }
  std::uint64_t total_env_steps() const { return total_env_steps_; }
  // Adaptive search generations over the job's life.
  std::size_t search_generations() const { return search_generations_; }

 private:
  struct Estimate {
    bool full = false, prescored = false, evaluated = false;
    std::vector<double> undiscounted, discounted;  // reward_dim, full horizon
    std::vector<double> prescore;                  // reward_dim, prescore horizon (undiscounted)
    std::vector<double> eval, eval_discounted;     // reward_dim
    std::uint64_t steps = 0, prescore_steps = 0;   // of the full / prescore rollouts
  };

  // The constructors' shared part, once policies_ is set.
  ExtractionJob(std::unique_ptr<LatentPolicies> policies, Environment& env,
                const ExtractionConfig& config);

  std::unique_ptr<LatentPolicies> policies_;  // a view of the agent, which outlives the job
  std::unique_ptr<Environment> owned_env_;
  Environment* env_;
  ExtractionConfig config_;
  std::size_t reward_dim_;
  std::uint64_t horizon_;

  std::vector<std::size_t> objectives_;
  PointSet weights_;
  Utility utility_;
  Utility active_utility_;  // utility_ with an automatic reference point resolved
  std::vector<double> hv_reference_;

  // Candidate cache.
  bool pool_built_ = false;
  PoolData pool_;
  std::vector<double> pool_embeddings_;  // B(s') of pool transitions, for reward embeddings
  std::vector<double> candidates_;       // n x d
  std::vector<CandidateRoute> routes_;   // per candidate: its hops before pi_z (mostly none)
  std::size_t num_route_candidates_ = 0;
  std::vector<Estimate> estimates_;
  std::map<std::vector<double>, std::size_t> embedding_candidate_;  // (objectives, weight) -> index
  std::uint64_t total_env_steps_ = 0;
  std::size_t num_pool_candidates_ = 0;
  std::vector<double> search_step_;  // per candidate: its step size as a search parent
  struct DistinctCache {
    std::vector<std::size_t> objectives;
    std::size_t candidates = 0;
    std::vector<std::size_t> representatives;
  } distinct_cache_;
  std::uint64_t search_budget_ = 0;
  std::size_t search_generations_ = 0;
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
  // One run: the runner (execute: state, failures) around the pipeline's phases.
  struct RunContext {
    const ProgressFn& progress;
    double start;
    std::uint64_t steps = 0;  // env steps of this run so far
  };
  void execute(const ProgressFn& progress);
  void record_failure(ErrorKind kind, const std::string& message);
  void run_pipeline(RunContext& run);
  std::vector<std::size_t> build_candidates(RunContext& run);
  struct CandidateLists;
  CandidateLists estimate_candidates(RunContext& run, const std::vector<std::size_t>& embedding_of);
  // The lists the weights choose from before any estimation stage.
  CandidateLists initial_lists(const std::vector<std::size_t>& embedding_of) const;
  // The candidates the first estimation stage rolls out, for those lists: every candidate
  // without a prescore (two-stage), else those the lists hold without a full estimate.
  std::vector<std::size_t> first_stage(const CandidateLists& lists, bool& prescore) const;
  bool two_stage() const;
  void require_plan(std::size_t first, std::size_t count, const char* what) const;
  // Stores rolled-out or imported values of candidate i for the stage.
  // The estimate a selection compares for candidate i: undiscounted, or discounted with
  // config().select_discounted.
  const std::vector<double>& selection_returns(std::size_t i) const {
    return config_.select_discounted ? estimates_[i].discounted : estimates_[i].undiscounted;
  }
  void store_estimate(std::size_t i, bool prescore, const double* undiscounted,
                      const double* discounted, std::uint64_t steps);
  CandidateLists top_k_by_prescore(const CandidateLists& lists);
  void evaluate_selected(RunContext& run, const std::vector<std::size_t>& selected);
  Results assemble_results(const CandidateLists& choose_from,
                           std::vector<std::size_t> selected) const;
  std::vector<double> hv_reference_for(const PointSet& archive_discounted) const;
  void report(const ProgressFn& progress, JobPhase phase, std::size_t done, std::size_t total,
              std::uint64_t steps, double seconds);
  // Appends candidates (z: rows of d), with routes (one per row) or plain.
  std::size_t add_candidates(const std::vector<double>& z, std::vector<CandidateRoute> routes = {});
  // The composite candidates through waypoints toward the pool's observations (their checking
  // rollouts count in run.steps).
  void add_waypoint_candidates(RunContext& run);
  void ensure_embedding_candidates(std::vector<std::size_t>& per_weight);
  // The latents (which.size() x d) and routes (nullptr for a plain candidate) of `which`;
  // returns whether any has a route.
  bool gather_candidates(const std::vector<std::size_t>& which, std::vector<double>& z,
                         std::vector<const CandidateRoute*>& routes) const;
  RolloutSpec rollout_spec(std::size_t episodes, std::uint64_t horizon, std::uint64_t seeds) const;
  // Rolls out the candidates `which` and adds their env steps to `steps` and the lifetime count.
  // chunk_size 0: the engine's choice for which.size() candidates (RolloutEngine).
  RolloutReturns roll_out(const std::vector<std::size_t>& which, std::size_t episodes,
                          std::uint64_t horizon, std::uint64_t seeds,
                          const RolloutProgressFn& progress, std::uint64_t& steps,
                          std::size_t chunk_size = 0);
  void estimate(const std::vector<std::size_t>& which, std::uint64_t horizon, bool prescore,
                std::uint64_t& steps, const ProgressFn& progress, JobPhase phase, double start,
                std::size_t chunk_size = 0);
  // The adaptive search (job_search.cpp): adds and estimates candidates until the run has
  // taken search_budget_ steps.
  void search(std::uint64_t& steps, const ProgressFn& progress, double start);
  void update_search_steps(const std::vector<std::size_t>& parents,
                           const std::vector<std::vector<std::size_t>>& served,
                           const std::vector<double>& best_value, std::size_t first_child,
                           std::size_t per_parent);
  // The candidates each weight chooses from: one list shared by every weight (the candidates
  // 0 .. n-1), or one per weight (subsets, reward embeddings, two-stage top k).
  struct CandidateLists {
    bool shared = false;
    std::vector<std::vector<std::size_t>> lists;
    const std::vector<std::size_t>& of(std::size_t w) const { return lists[shared ? 0 : w]; }
  };
  CandidateLists candidate_lists(std::size_t base,
                                 const std::vector<std::size_t>& embedding_of) const;
  // The lowest-index candidate of each distinct pair of estimated returns (undiscounted and
  // discounted, over the objectives) among the candidates 0 .. n-1, ascending; cached between
  // runs, so that re-weighting a large cache costs in proportion to its distinct returns.
  const std::vector<std::size_t>& distinct_candidates(std::size_t n);
  // Per weight, the candidate of the best utility; exact and near ties (within kTieTolerance of
  // the best, relative) go to a candidate that no estimated candidate dominates over the
  // objectives, then to the lower index.
  std::vector<std::size_t> select(const CandidateLists& choose_from) const;
  void resolve_utility(const std::vector<std::vector<std::size_t>>& choose_from, bool prescores);
  double utility_of(const std::vector<double>& returns, std::size_t weight) const;
  // The metrics of a front against r's hypervolume reference and reference front.
  FrontMetrics metrics(const PointSet& front, const PointSet& discounted, const Results& r) const;
};

}  // namespace mofb::core
