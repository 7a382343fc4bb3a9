// Step i of extraction: the candidate latents (docs/extraction.md, "The steps").
#include <string>
#include <vector>

#include "core/extract/pipeline.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

bool uses_pool(const ExtractionConfig& config) {
  return config.strategy != CandidateStrategy::embedding_only;
}

bool uses_embedding(const ExtractionConfig& config) {
  return config.strategy == CandidateStrategy::pool_plus_embedding ||
         config.strategy == CandidateStrategy::embedding_only;
}

// The reward-free pool, its goal latents, the waypoint composites and the Gaussian latents.
void collect_pool_candidates(PhaseContext& ctx, CandidateCache& cache) {
  const ExtractionConfig& config = ctx.config;
  ctx.report(JobPhase::pool, 0, config.pool.episodes, ctx.steps);
  PoolData pool = collect_pool(ctx.policies, ctx.env, config.pool);
  ctx.steps += pool.env_steps;
  cache.count_env_steps(pool.env_steps);
  std::vector<double> embeddings;
  if (uses_embedding(config)) embeddings = embed_transitions(ctx.policies, pool);
  cache.set_pool(std::move(pool), std::move(embeddings));
  if (uses_pool(config)) {
    cache.add(pool_latents(ctx.policies, cache.pool(), config.pool));
    cache.mark_pool_candidates();
    if (config.waypoints.max_hop > 0) add_waypoint_candidates(ctx, cache);
  }
  if (config.strategy == CandidateStrategy::pool_plus_gaussian ||
      config.strategy == CandidateStrategy::adaptive) {
    cache.add(gaussian_latents(config.gaussian_count, ctx.policies.z_dim(), config.seed));
  }
  ctx.report(JobPhase::pool, config.pool.episodes, config.pool.episodes, ctx.steps);
}

// Each weight's reward embedding z_r, made once per (objectives, weight); kNoCandidate where
// the weighted reward is zero on every pool transition.
std::vector<std::size_t> embedding_candidates(CandidateCache& cache, const Preferences& prefs) {
  const std::size_t d = cache.z_dim();
  const PointSet& weights = prefs.weights;
  std::vector<std::size_t> per_weight(weights.size(), CandidateCache::kNoCandidate);
  std::vector<double> z(d);
  for (std::size_t w = 0; w < weights.size(); ++w) {
    // Keyed by the objective indices and the weight, which decide z_r.
    std::vector<double> key(prefs.objectives.begin(), prefs.objectives.end());
    key.insert(key.end(), weights.point(w), weights.point(w) + weights.dim);
    per_weight[w] = cache.embedding_candidate(key);
    if (per_weight[w] != CandidateCache::kNoCandidate) continue;
    if (!reward_embedding(cache.pool(), cache.pool_embeddings(), d, prefs.objectives,
                          weights.point(w), z.data()))
      continue;
    per_weight[w] = cache.add_embedding_candidate(std::move(key), z);
  }
  return per_weight;
}

}  // namespace

std::vector<std::size_t> build_candidates(PhaseContext& ctx, CandidateCache& cache,
                                          const Preferences& prefs) {
  if (!cache.has_pool()) {
    try {
      collect_pool_candidates(ctx, cache);
    } catch (...) {
      cache.forget_pool();  // a cancelled first build starts again from nothing
      throw;
    }
  }
  std::vector<std::size_t> embedding_of(prefs.weights.size(), CandidateCache::kNoCandidate);
  if (uses_embedding(ctx.config)) embedding_of = embedding_candidates(cache, prefs);
  for (std::size_t w = 0; w < prefs.weights.size(); ++w) {
    require(uses_pool(ctx.config) || embedding_of[w] != CandidateCache::kNoCandidate,
            ErrorKind::bad_state,
            "weight " + std::to_string(w) +
                " has no candidate: its weighted reward is zero on "
                "every pool transition, so its reward embedding is undefined");
  }
  require(cache.size() > 0, ErrorKind::bad_state, "the candidate pool is empty");
  return embedding_of;
}

}  // namespace mofb::core
