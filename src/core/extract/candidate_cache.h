// The candidate cache of an extraction job: every candidate latent the job has made (the
// pool's goal latents, Gaussian latents, reward embeddings, waypoint composites, the adaptive
// search's children), its route, and what rollouts measured of it, kept across runs so that
// new preferences select from it without stepping the environment.
//
// The cache is the only writer of candidates and estimates: the pipeline's phases
// (pipeline.h) and the job's sharding store what they rolled out or imported through it.
// Its invariants, in one place: candidates are only appended (an index names one candidate
// for the job's life); each kind of estimate (prescore, full, evaluation) is stored once and
// then never changes; a stored estimate has reward_dim values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "core/extract/candidates.h"
#include "core/extract/waypoints.h"

namespace mofb::core {

// What rollouts measured of one candidate.
struct CandidateEstimate {
  bool full = false, prescored = false, evaluated = false;
  std::vector<double> undiscounted, discounted;  // reward_dim, full horizon
  std::vector<double> prescore;                  // reward_dim, prescore horizon (undiscounted)
  std::vector<double> eval, eval_discounted;     // reward_dim
  std::uint64_t steps = 0, prescore_steps = 0;   // of the full / prescore rollouts
};

class CandidateCache {
 public:
  // select_discounted: the estimate selections compare (selection_returns) is the discounted
  // one (ExtractionConfig::select_discounted).
  CandidateCache(std::size_t z_dim, std::size_t reward_dim, bool select_discounted);

  std::size_t z_dim() const { return z_dim_; }
  std::size_t reward_dim() const { return reward_dim_; }
  std::size_t size() const { return estimates_.size(); }

  // --- Candidates ---
  const double* latent(std::size_t i) const { return latents_.data() + i * z_dim_; }
  const CandidateRoute& route(std::size_t i) const { return routes_[i]; }
  // Appends candidates (z: rows of z_dim), with one route per row or none (plain candidates);
  // returns the index of the first.
  std::size_t add(const std::vector<double>& z, std::vector<CandidateRoute> routes = {});
  // The latents (which.size() x z_dim) and routes (nullptr for a plain candidate) of `which`;
  // returns whether any has a route.
  bool gather(const std::vector<std::size_t>& which, std::vector<double>& z,
              std::vector<const CandidateRoute*>& routes) const;

  // --- The reward-free pool (collected once, on the first run or plan) ---
  bool has_pool() const { return has_pool_; }
  const PoolData& pool() const { return pool_; }
  // B(s') of the pool's transitions, for reward embeddings (empty if no strategy needs them).
  const std::vector<double>& pool_embeddings() const { return pool_embeddings_; }
  void set_pool(PoolData pool, std::vector<double> embeddings);
  // Forgets the pool and every candidate (not the env steps they took): what a first build
  // that failed part-way leaves, so that the next one starts from an empty cache.
  void forget_pool();
  // Candidates 0 .. num_pool_candidates() - 1 are the pool's goal latents.
  std::size_t num_pool_candidates() const { return num_pool_candidates_; }
  void mark_pool_candidates() { num_pool_candidates_ = size(); }
  // Composite candidates through waypoints.
  std::size_t num_route_candidates() const { return num_route_candidates_; }
  void add_route_candidates(const std::vector<double>& z, std::vector<CandidateRoute> routes);

  // --- Reward embeddings, one candidate per (objectives, weight) ---
  // The candidate of `key` (the objective indices then the weight's values), or kNoCandidate.
  static constexpr std::size_t kNoCandidate = static_cast<std::size_t>(-1);
  std::size_t embedding_candidate(const std::vector<double>& key) const;
  std::size_t add_embedding_candidate(std::vector<double> key, const std::vector<double>& z);
  std::size_t num_embedding_candidates() const { return embedding_candidate_.size(); }

  // --- Estimates ---
  const CandidateEstimate& estimate(std::size_t i) const { return estimates_[i]; }
  // The estimate selections compare: undiscounted, or discounted with select_discounted;
  // empty until the candidate has a full estimate.
  const std::vector<double>& selection_returns(std::size_t i) const {
    return select_discounted_ ? estimates_[i].discounted : estimates_[i].undiscounted;
  }
  // Stores a full-horizon estimate (prescore false) or a prescore (discounted ignored) of
  // candidate i, reward_dim values each; a candidate that has one keeps it.
  void store_estimate(std::size_t i, bool prescore, const double* undiscounted,
                      const double* discounted, std::uint64_t steps);
  // Stores candidate i's evaluation with fresh episodes (kept if it has one).
  void store_evaluation(std::size_t i, const double* undiscounted, const double* discounted);
  // On a deterministic environment a fresh episode of a greedy policy repeats the estimate:
  // candidate i's full estimate becomes its evaluation.
  void reuse_estimate_as_evaluation(std::size_t i);

  // The lowest-index candidate of each distinct pair of estimated returns (undiscounted and
  // discounted, over `objectives`) among the candidates 0 .. n-1 with a full estimate,
  // ascending; cached, so that re-weighting a large cache costs in proportion to its distinct
  // returns.
  const std::vector<std::size_t>& distinct_candidates(const std::vector<std::size_t>& objectives,
                                                      std::size_t n);

  // --- Environment steps over the cache's life ---
  std::uint64_t total_env_steps() const { return total_env_steps_; }
  void count_env_steps(std::uint64_t steps) { total_env_steps_ += steps; }

 private:
  std::size_t z_dim_, reward_dim_;
  bool select_discounted_;
  std::vector<double> latents_;         // size() x z_dim
  std::vector<CandidateRoute> routes_;  // per candidate: its hops before pi_z (mostly none)
  std::vector<CandidateEstimate> estimates_;
  bool has_pool_ = false;
  PoolData pool_;
  std::vector<double> pool_embeddings_;
  std::size_t num_pool_candidates_ = 0, num_route_candidates_ = 0;
  std::map<std::vector<double>, std::size_t> embedding_candidate_;
  std::uint64_t total_env_steps_ = 0;
  struct DistinctCache {
    std::vector<std::size_t> objectives;
    std::size_t candidates = 0;
    std::vector<std::size_t> representatives;
  } distinct_;
};

}  // namespace mofb::core
