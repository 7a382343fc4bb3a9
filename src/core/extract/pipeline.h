// The phases of an extraction run (docs/extraction.md, "The steps"), as functions of the
// candidate cache, the preferences and the options: candidates (i), estimates and the
// adaptive search (ii), selection (iii, selection.h), evaluation and the fronts with their
// metrics (iv). ExtractionJob keeps the preferences and the cache between runs and runs these
// on its thread; nothing here starts or joins a thread of its own beyond the rollout engine's
// workers.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/env/environment.h"
#include "core/extract/candidate_cache.h"
#include "core/extract/job_config.h"
#include "core/extract/latent_policies.h"
#include "core/extract/preferences.h"
#include "core/extract/results.h"
#include "core/extract/rollouts.h"
#include "core/extract/selection.h"

namespace mofb::core {

// The values are those of the C API's mofb_job_phase (search was added after done).
enum class JobPhase { idle, pool, prescore, estimate, evaluate, done, search };

// Reset-seed streams of the four kinds of rollouts (RolloutSpec::seed_purpose_index).
constexpr std::uint64_t kEstimationSeeds = 0, kEvaluationSeeds = 1, kPrescoreSeeds = 2,
                        kWaypointCheckSeeds = 3;

// What every phase reads and the steps they take.
struct PhaseContext {
  const LatentPolicies& policies;
  Environment& env;
  const ExtractionConfig& config;   // with the pool's horizon and seed filled in
  std::uint64_t horizon;            // of estimation and evaluation episodes
  const std::atomic<bool>* cancel;  // polled by the rollouts
  // Reports a phase's progress (candidates or weights done of total, env steps of the run so
  // far); throws Error(canceled) to end the run.
  std::function<void(JobPhase, std::size_t done, std::size_t total, std::uint64_t steps)> report;
  std::uint64_t steps = 0;  // env steps of this run (or this shard stage) so far
};

// The rollout options of the context's estimation-like rollouts.
RolloutSpec rollout_spec(const PhaseContext& ctx, std::size_t episodes, std::uint64_t horizon,
                         std::uint64_t seeds);
// Rolls out the candidates `which` (chunk_size 0: the engine's choice) and counts their env
// steps in ctx.steps and the cache.
RolloutReturns roll_out(PhaseContext& ctx, CandidateCache& cache,
                        const std::vector<std::size_t>& which, std::size_t episodes,
                        std::uint64_t horizon, std::uint64_t seeds,
                        const RolloutProgressFn& progress, std::size_t chunk_size = 0);
// Rolls out and stores the full estimates (or prescores) of `which`, reporting `phase`.
void estimate(PhaseContext& ctx, CandidateCache& cache, const std::vector<std::size_t>& which,
              std::uint64_t horizon, bool prescore, JobPhase phase, std::size_t chunk_size = 0);

// (i) Candidates: the pool's, the Gaussians and the waypoint composites on the first call;
// the reward embeddings of new weights on every call. Returns each weight's embedding
// candidate (CandidateCache::kNoCandidate without one).
std::vector<std::size_t> build_candidates(PhaseContext& ctx, CandidateCache& cache,
                                          const Preferences& prefs);
// The composite candidates through waypoints toward the pool's observations
// (waypoint_candidates.cpp; their checking rollouts count in ctx.steps).
void add_waypoint_candidates(PhaseContext& ctx, CandidateCache& cache);

// (ii) The lists the weights choose from before any estimation stage.
CandidateLists initial_lists(const CandidateCache& cache, const Preferences& prefs,
                             const ExtractionConfig& config,
                             const std::vector<std::size_t>& embedding_of);
// Whether estimation is two-stage (a prescore shorter than the horizon, then top-k).
bool two_stage(const ExtractionConfig& config, std::uint64_t horizon);
// The candidates the first estimation stage rolls out, for those lists: every candidate
// without a prescore (two-stage; prescore set true), else those the lists hold without a full
// estimate.
std::vector<std::size_t> first_stage(const CandidateCache& cache, const CandidateLists& lists,
                                     bool two_stage, bool& prescore);

// The adaptive search's state over a job's life: each candidate's step size as a parent.
struct SearchState {
  std::vector<double> step;
  std::size_t generations = 0;
};
// Adds and estimates generations of candidates around the weights' best until ctx.steps
// reaches `budget` (adaptive_search.cpp).
void adaptive_search(PhaseContext& ctx, CandidateCache& cache, const Preferences& prefs,
                     std::uint64_t budget, SearchState& state);

// (ii) Estimates of the candidates the weights choose from (optionally two-stage), then the
// adaptive search while ctx.steps is below search_budget. Returns the lists selection
// chooses from.
CandidateLists estimate_candidates(PhaseContext& ctx, CandidateCache& cache,
                                   const Preferences& prefs,
                                   const std::vector<std::size_t>& embedding_of,
                                   std::uint64_t search_budget, SearchState& search);

// (iv) Evaluation of the selected candidates with fresh episodes (the estimate reused on a
// deterministic environment).
void evaluate_selected(PhaseContext& ctx, CandidateCache& cache,
                       const std::vector<std::size_t>& selected);
// The fronts and metrics: the selected candidates' evaluations, the archive of every
// estimated candidate, the hypervolume reference and the environment's reference front.
ExtractionResults assemble_results(const PhaseContext& ctx, const CandidateCache& cache,
                                   const Preferences& prefs, const CandidateLists& choose_from,
                                   std::vector<std::size_t> selected);

// One run: candidates -> estimates -> selection -> evaluation -> fronts and metrics. The
// results' env_steps and seconds are left for the caller.
struct PipelineOutcome {
  ExtractionResults results;
  Utility resolved_utility;  // the utility the selection applied
};
PipelineOutcome run_pipeline(PhaseContext& ctx, CandidateCache& cache, const Preferences& prefs,
                             std::uint64_t search_budget, SearchState& search);

}  // namespace mofb::core
