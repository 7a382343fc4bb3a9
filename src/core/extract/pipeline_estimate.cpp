// Step ii of extraction: estimates of the candidates the weights choose from.
#include <vector>

#include "core/extract/pipeline.h"

namespace mofb::core {

CandidateLists initial_lists(const CandidateCache& cache, const Preferences& prefs,
                             const ExtractionConfig& config,
                             const std::vector<std::size_t>& embedding_of) {
  const bool uses_pool = config.strategy != CandidateStrategy::embedding_only;
  // The reward embeddings come after every other candidate and join the lists per weight.
  const std::size_t base = uses_pool ? cache.size() - cache.num_embedding_candidates() : 0;
  return candidate_lists(prefs, config, base, embedding_of);
}

bool two_stage(const ExtractionConfig& config, std::uint64_t horizon) {
  return config.prescore_horizon > 0 && config.prescore_horizon < horizon;
}

std::vector<std::size_t> first_stage(const CandidateCache& cache, const CandidateLists& lists,
                                     bool two_stage, bool& prescore) {
  prescore = two_stage;
  std::vector<bool> wanted(cache.size(), prescore);
  if (!prescore) {
    for (const auto& c : lists.lists) {
      for (std::size_t i : c) wanted[i] = true;
    }
  }
  std::vector<std::size_t> need;
  for (std::size_t i = 0; i < cache.size(); ++i) {
    const CandidateEstimate& e = cache.estimate(i);
    if (wanted[i] && !(prescore ? e.prescored : e.full)) need.push_back(i);
  }
  return need;
}

CandidateLists estimate_candidates(PhaseContext& ctx, CandidateCache& cache,
                                   const Preferences& prefs,
                                   const std::vector<std::size_t>& embedding_of,
                                   std::uint64_t search_budget, SearchState& search) {
  const ExtractionConfig& config = ctx.config;
  CandidateLists choose_from = initial_lists(cache, prefs, config, embedding_of);
  bool prescore = false;
  std::vector<std::size_t> need =
      first_stage(cache, choose_from, two_stage(config, ctx.horizon), prescore);
  if (prescore) {
    estimate(ctx, cache, need, config.prescore_horizon, true, JobPhase::prescore);
    choose_from = top_k_by_prescore(cache, prefs, config, choose_from);
    std::vector<bool> wanted(cache.size(), false);
    for (const auto& c : choose_from.lists) {
      for (std::size_t i : c) wanted[i] = true;
    }
    need.clear();
    for (std::size_t i = 0; i < cache.size(); ++i) {
      if (wanted[i] && !cache.estimate(i).full) need.push_back(i);
    }
  }
  estimate(ctx, cache, need, ctx.horizon, false, JobPhase::estimate);
  // The adaptive search adds candidates around the weights' best; every weight then chooses
  // from all of them.
  if (config.strategy == CandidateStrategy::adaptive && search_budget > ctx.steps) {
    adaptive_search(ctx, cache, prefs, search_budget, search);
    choose_from = candidate_lists(prefs, config, cache.size(), embedding_of);
  }
  return choose_from;
}

}  // namespace mofb::core
