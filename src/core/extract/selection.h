// Step iii of extraction (docs/extraction.md): per weight, the candidate whose estimate the
// utility values most, among the candidates that weight chooses from. Reads the cache, never
// writes it.
#pragma once

#include <cstddef>
#include <vector>

#include "core/extract/candidate_cache.h"
#include "core/extract/job_config.h"
#include "core/extract/preferences.h"
#include "core/extract/utility.h"

namespace mofb::core {

// The candidates each weight chooses from: one list shared by every weight, or one per weight
// (subsets, reward embeddings, two-stage top k).
struct CandidateLists {
  bool shared = false;
  std::vector<std::vector<std::size_t>> lists;
  const std::vector<std::size_t>& of(std::size_t w) const { return lists[shared ? 0 : w]; }
};

// The lists for candidates 0 .. base-1 (none with the embedding_only strategy) plus each
// weight's reward embedding (embedding_of[w], CandidateCache::kNoCandidate for none), each cut
// to a seeded random subset of config.subset_size when it is longer.
CandidateLists candidate_lists(const Preferences& prefs, const ExtractionConfig& config,
                               std::size_t base, const std::vector<std::size_t>& embedding_of);

// The utility as a selection applies it: resolved over the candidates compared, and scoring a
// return over every objective of the environment under one of the preferences' weights.
class Scorer {
 public:
  Scorer(const Preferences& prefs, Utility resolved);
  double operator()(const std::vector<double>& returns, std::size_t weight) const;
  const Utility& utility() const { return resolved_; }

 private:
  const Preferences& prefs_;
  Utility resolved_;
};

// A Chebyshev utility without a reference point is normalised over the candidates the weights
// choose from (Utility::resolved): by default over the non-dominated ones among their distinct
// estimates, so that dominated candidates (a policy that never reaches a treasure, a long
// detour) do not stretch the scales and shift every weight's direction; with
// ChebyshevNormalisation::all_candidates over all of them. prescores: over the candidates'
// prescores instead of their selection returns.
Scorer resolve_scorer(const CandidateCache& cache, const Preferences& prefs,
                      ChebyshevNormalisation normalisation,
                      const std::vector<std::vector<std::size_t>>& choose_from, bool prescores);

// Per weight, the candidate of the best utility; exact and near ties (within 1e-9 of the best,
// relative) go to a candidate that no estimated candidate dominates over the objectives, then
// to the lower index.
std::vector<std::size_t> select(const CandidateCache& cache, const Preferences& prefs,
                                const Scorer& score, const CandidateLists& choose_from);

// Two-stage estimation: each weight's top_k candidates of `lists` by prescore utility (ties to
// the lower index), ascending.
CandidateLists top_k_by_prescore(const CandidateCache& cache, const Preferences& prefs,
                                 const ExtractionConfig& config, const CandidateLists& lists);

}  // namespace mofb::core
