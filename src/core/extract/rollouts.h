// Batched rollouts of many frozen policies pi_z at once: the hot path of extraction.
//
// Candidates are cut into fixed chunks of kCandidatesPerChunk. A chunk steps one environment
// copy per candidate in lockstep and asks the agent for all of its greedy actions in one
// batched forward pass. Chunks run on the job's threads (util/parallel.h); their composition
// depends only on the candidate list, so the returns are bit-identical for any thread count.
// Every candidate's episode e starts from the same reset seed (common random numbers), which
// makes comparisons between candidates less noisy on stochastic environments.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/env/environment.h"
#include "core/fb/fb_agent.h"

namespace mofb::core {

constexpr std::size_t kCandidatesPerChunk = 32;

struct RolloutSpec {
  std::size_t episodes = 1;     // per candidate; 1 suffices on a deterministic environment
  std::uint64_t horizon = 0;    // step limit per episode (>= 1)
  double gamma = 1.0;           // discount of `discounted`
  std::uint64_t seed = 0;
  std::uint64_t seed_purpose_index = 0;  // separates estimation, evaluation and prescoring seeds
};

// Mean returns over a candidate's episodes, over every objective of the environment.
struct RolloutReturns {
  std::size_t reward_dim = 0;
  std::vector<double> undiscounted;  // candidates x reward_dim, row-major
  std::vector<double> discounted;
  std::uint64_t env_steps = 0;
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
  RolloutEngine(const FbAgent& agent, Environment& prototype, int threads,
                const std::atomic<bool>* cancel);

  // Runs the greedy policy of each latent (z: count x d, row-major).
  RolloutReturns evaluate(const double* z, std::size_t count, const RolloutSpec& spec,
                          const RolloutProgressFn& progress) const;

  bool clonable() const { return clonable_; }

 private:
  const FbAgent& agent_;
  Environment& prototype_;
  int threads_;
  const std::atomic<bool>* cancel_;
  bool clonable_ = true;

  void run_chunk(const double* z, std::size_t first, std::size_t count, const RolloutSpec& spec,
                 const std::vector<std::uint64_t>& episode_seeds, RolloutReturns& out,
                 std::uint64_t& steps) const;
};

}  // namespace mofb::core
