// Batched rollouts of many frozen policies pi_z at once: the hot path of extraction.
//
// Candidates are cut into chunks. A chunk steps one environment copy per candidate in lockstep
// and asks the agent for all of its actions (greedy discrete ones, or the actor's mean) in one
// batched forward pass. Chunks run on
// the job's threads (util/parallel.h); their size and composition depend only on the
// candidate list, so the returns are bit-identical for any thread count.
// Every candidate's episode e starts from the same reset seed (common random numbers), which
// makes comparisons between candidates less noisy on stochastic environments.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/env/environment.h"
#include "core/extract/latent_policies.h"
#include "core/extract/waypoints.h"

namespace mofb::core {

// The chunk size for `count` candidates: ceil(count / 8) within [32, 256]. Larger chunks keep
// the batched products large as episodes end (on DST with the default architecture, 1 thread:
// 107k env steps/s at 32, 160k at 256, 165k at 512; bench/rollouts.cpp), and at least 8 chunks,
// when there are 256 candidates or more, keep up to 8 threads busy.
std::size_t chunk_size_for(std::size_t count);

struct RolloutSpec {
  std::size_t episodes = 1;   // per candidate; 1 suffices on a deterministic environment
  std::uint64_t horizon = 0;  // step limit per episode (>= 1)
  double gamma = 1.0;         // discount of `discounted`
  std::uint64_t seed = 0;
  std::uint64_t seed_purpose_index = 0;  // separates estimation, evaluation and prescoring seeds
  double waypoint_radius = 0.0;  // when a composite candidate enters a waypoint (waypoints.h)
  bool record = false;           // keep each candidate's first episode (RolloutReturns::traces)
};

// One candidate's first episode, step by step.
struct EpisodeTrace {
  std::vector<double> rewards;  // steps x reward_dim
  // (steps + 1) x 2: (row, col) on the environment's layout after the reset and each step;
  // empty when it has none (Environment::layout_position).
  std::vector<int> positions;
};

// Mean returns over a candidate's episodes, over every objective of the environment.
struct RolloutReturns {
  std::size_t reward_dim = 0;
  std::vector<double> undiscounted;  // candidates x reward_dim, row-major
  std::vector<double> discounted;
  std::vector<std::uint64_t> candidate_steps;  // env steps of each candidate's episodes
  std::uint64_t env_steps = 0;
  // With routes: per candidate, the first hop of its first episode that did not enter its
  // waypoint (its budget ran out or the episode ended first), or its route's hops() if every
  // hop did (0 for a plain candidate).
  std::vector<std::size_t> missed_hop;
  std::vector<EpisodeTrace> traces;  // per candidate, with RolloutSpec::record
};

// Called on the calling thread between waves of chunks with the candidates done and the
// environment steps taken so far; returning false cancels (the evaluation throws
// Error(canceled)).
using RolloutProgressFn = std::function<bool(std::size_t done, std::uint64_t env_steps)>;

class RolloutEngine {
 public:
  // `prototype` is cloned once per candidate of a chunk; if it cannot be cloned, candidates
  // run one after another on `prototype` itself (then on one thread). `cancel`, if given, is
  // polled between steps.
  // `chunk_size` candidates step in lockstep (one batched forward per step); 0 = by
  // chunk_size_for(count). Results can depend on it through the float rounding of the batched
  // products, never on the thread count.
  RolloutEngine(const LatentPolicies& policies, Environment& prototype, int threads,
                const std::atomic<bool>* cancel, std::size_t chunk_size = 0);

  // Runs the greedy policy of each latent (z: count x d, row-major). With `routes` (count
  // entries, nullptr or an empty route for a plain candidate), candidate i first follows the
  // hops of routes[i], then pi_{z_i}: each episode starts on the first hop.
  RolloutReturns evaluate(const double* z, std::size_t count, const RolloutSpec& spec,
                          const RolloutProgressFn& progress,
                          const std::vector<const CandidateRoute*>* routes = nullptr) const;

  bool clonable() const { return clonable_; }
  // The candidates that step in lockstep when `count` are evaluated at once: chunk k holds
  // candidates [k * size, (k + 1) * size). Evaluating a range that starts on a chunk boundary
  // with this size explicitly gives the returns the whole list gives (sharding).
  std::size_t chunk_size(std::size_t count) const;

 private:
  const LatentPolicies& policies_;
  Environment& prototype_;
  int threads_;
  const std::atomic<bool>* cancel_;
  std::size_t chunk_size_;
  bool clonable_ = true;
};

}  // namespace mofb::core
