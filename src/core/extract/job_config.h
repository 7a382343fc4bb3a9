// What an extraction job is asked to do (ExtractionConfig) and every rule of what its values
// may mean (validate): the one place those rules live, so that a job made from C++ directly
// refuses what the C API refuses. The C layer checks only what is its own: NULL pointers,
// lengths, enum values and resource limits.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/extract/candidates.h"
#include "core/extract/utility.h"
#include "core/extract/waypoints.h"

namespace mofb::core {

// The adaptive strategy's search (docs/extraction.md): after the pool and Gaussian candidates
// are estimated, generations of new latents are drawn around each weight's best candidates so
// far and rolled out, until the run has taken `budget` environment steps. Each weight's
// parents are its `parents` best candidates with distinct returns; each parent gets
// `children` perturbed latents (perturbed_latent) at its own step size, which starts at
// `initial_step`, grows by `grow` after a generation in which one of its children improved
// the utility of a weight it was a parent for, and shrinks by `shrink` otherwise; a parent
// whose step falls below `min_step` has converged and is passed over.
struct AdaptiveSearchSpec {
  std::uint64_t budget = 100000;  // environment steps of the first run, pool included
  std::size_t parents = 2;
  std::size_t children = 8;
  double initial_step = 1.0;
  double min_step = 0.02;
  double grow = 1.5;
  double shrink = 0.6;
  std::size_t max_generations = 200;
};

struct ExtractionConfig {
  CandidateStrategy strategy = CandidateStrategy::pool_plus_gaussian;
  PoolSpec pool;  // its horizon and seed are taken from below
  std::size_t gaussian_count = 256;
  std::size_t episodes_per_candidate = 1;
  std::uint64_t horizon = 0;           // 0 = the environment's max_steps (1000 if it has none)
  std::uint64_t prescore_horizon = 0;  // > 0: two-stage, a short prescore then top-k refinement
  std::size_t top_k = 8;
  std::size_t eval_episodes = 1;
  std::uint64_t seed = 0;
  int threads = 1;
  double gamma = 0.99;      // discount of the returns whose hypervolume is reported
  double tolerance = 1e-4;  // per-coordinate match of a recovered reference point
  // What the automatic Chebyshev utility is normalised over (Utility::resolved): the ideal and
  // nadir of the non-dominated candidate estimates (default), or the best and worst value of
  // every candidate's estimate (1.0's behaviour), which dominated candidates, such as policies
  // that never reach a treasure, stretch.
  ChebyshevNormalisation normalisation = ChebyshevNormalisation::archive;
  // Select, search and normalise on the gamma-discounted estimates instead of the undiscounted
  // ones (MOFB_JOB_SELECT_DISCOUNTED).
  bool select_discounted = false;
  // > 0: each weight chooses from its own seeded random subset of this many candidates (all of
  // them if there are fewer), drawn from (seed, weight index): the paper's protocol, with a
  // subset of 96 and the linear utility. Only candidates in some subset are rolled out.
  // 0 = every weight chooses from every candidate.
  std::size_t subset_size = 0;
  AdaptiveSearchSpec search;  // the adaptive strategy's search (ignored by the others)
  // Accept an agent that took no gradient update: the untrained-network control, which every
  // quality figure is compared with. Without it such an agent is refused (Error bad_state),
  // since extracting before pretraining is usually a mistake.
  bool allow_untrained = false;
  // Composite candidates through waypoints (waypoints.h), built from the pool's candidates
  // (ignored by embedding_only); max_hop 0 = none.
  WaypointSpec waypoints;
};

// Throws Error naming the first option whose value has no meaning: out_of_range for a count
// that must be positive (pool_size when the strategy uses a pool, pool_episodes,
// episodes_per_candidate, eval_episodes, top_k with two-stage prescoring, the search's
// parents and children), invalid_argument for a real value outside its domain (pool_epsilon,
// gamma, match_tolerance, the search's steps and factors, waypoint_max_hop, waypoint_radius,
// pool_restart_ratio) or options that do not combine (the adaptive strategy with subsets or
// two-stage estimation).
void validate(const ExtractionConfig& config);

}  // namespace mofb::core
