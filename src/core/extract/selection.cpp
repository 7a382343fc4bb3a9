#include "core/extract/selection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/pareto/dominance.h"
#include "core/util/random.h"

namespace mofb::core {

CandidateLists candidate_lists(const Preferences& prefs, const ExtractionConfig& config,
                               std::size_t base, const std::vector<std::size_t>& embedding_of) {
  constexpr std::size_t kNone = CandidateCache::kNoCandidate;
  const bool uses_pool = config.strategy != CandidateStrategy::embedding_only;
  CandidateLists out;
  std::vector<std::size_t> all;
  if (uses_pool) {
    all.resize(base);
    for (std::size_t i = 0; i < base; ++i) all[i] = i;
  }
  const bool per_weight_embedding = std::any_of(embedding_of.begin(), embedding_of.end(),
                                                [](std::size_t i) { return i != kNone; });
  if (!per_weight_embedding && (config.subset_size == 0 || all.size() <= config.subset_size)) {
    out.shared = true;
    out.lists.push_back(std::move(all));
    return out;
  }
  out.lists.resize(prefs.weights.size());
  for (std::size_t w = 0; w < prefs.weights.size(); ++w) {
    std::vector<std::size_t>& c = out.lists[w];
    c = all;
    if (embedding_of[w] != kNone) c.push_back(embedding_of[w]);
    if (config.subset_size == 0 || c.size() <= config.subset_size) continue;
    // A partial Fisher-Yates shuffle: the first subset_size entries become a uniform subset.
    RandomStream stream(config.seed, kPurposeSelectionSubset, w);
    for (std::size_t k = 0; k < config.subset_size; ++k) {
      std::swap(c[k], c[k + stream.below(c.size() - k)]);
    }
    c.resize(config.subset_size);
    std::sort(c.begin(), c.end());
  }
  return out;
}

Scorer::Scorer(const Preferences& prefs, Utility resolved)
    : prefs_(prefs), resolved_(std::move(resolved)) {}

double Scorer::operator()(const std::vector<double>& returns, std::size_t weight) const {
  const std::vector<std::size_t>& objectives = prefs_.objectives;
  double projected[64];
  std::vector<double> heap;
  double* p = projected;
  if (objectives.size() > 64) {
    heap.resize(objectives.size());
    p = heap.data();
  }
  for (std::size_t k = 0; k < objectives.size(); ++k) p[k] = returns[objectives[k]];
  return resolved_(p, prefs_.weights.point(weight), objectives.size());
}

Scorer resolve_scorer(const CandidateCache& cache, const Preferences& prefs,
                      ChebyshevNormalisation normalisation,
                      const std::vector<std::vector<std::size_t>>& choose_from, bool prescores) {
  const std::size_t dim = prefs.objectives.size();
  // Every weight usually chooses from the same pool: each candidate counts once.
  std::vector<char> chosen(cache.size(), 0);
  for (const auto& c : choose_from) {
    for (std::size_t i : c) chosen[i] = 1;
  }
  PointSet returns(dim);
  std::vector<double> p(dim);
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    if (!chosen[i]) continue;
    const std::vector<double>& r =
        prescores ? cache.estimate(i).prescore : cache.selection_returns(i);
    for (std::size_t k = 0; k < dim; ++k) p[k] = r[prefs.objectives[k]];
    returns.push_back(p.data());
  }
  std::vector<double> best, worst;
  normalisation_bounds(returns, normalisation, best, worst);
  return Scorer(prefs, prefs.utility.resolved(best, worst));
}

namespace {

// Whether no estimated candidate dominates candidate i over the objectives; the archive's
// front is built on the first question, since most weights have no tie to break.
class NondominatedTest {
 public:
  NondominatedTest(const CandidateCache& cache, const std::vector<std::size_t>& objectives)
      : cache_(cache), objectives_(objectives), front_(objectives.size()) {}

  bool operator()(std::size_t i) {
    const std::size_t dim = objectives_.size();
    if (!have_front_) {
      PointSet all(dim);
      for (std::size_t c = 0; c < cache_.size(); ++c) {
        if (cache_.estimate(c).full)
          all.push_back(project(cache_.selection_returns(c), objectives_).data());
      }
      front_ = nondominated(all);
      have_front_ = true;
    }
    const std::vector<double> p = project(cache_.selection_returns(i), objectives_);
    for (std::size_t f = 0; f < front_.size(); ++f) {
      if (dominates(front_.point(f), p.data(), dim)) return false;
    }
    return true;
  }

 private:
  const CandidateCache& cache_;
  const std::vector<std::size_t>& objectives_;
  bool have_front_ = false;
  PointSet front_;
};

}  // namespace

std::vector<std::size_t> select(const CandidateCache& cache, const Preferences& prefs,
                                const Scorer& score, const CandidateLists& choose_from) {
  // Near ties: utilities within this fraction of the best (or of 1, if the best is smaller)
  // are ties, so that rounding in a utility's arithmetic does not pick a dominated candidate.
  constexpr double kTieTolerance = 1e-9;
  constexpr std::size_t kNone = CandidateCache::kNoCandidate;
  NondominatedTest nondominated_candidate(cache, prefs.objectives);
  std::vector<std::size_t> selected;
  std::vector<double> value;
  for (std::size_t w = 0; w < prefs.weights.size(); ++w) {
    const std::vector<std::size_t>& c = choose_from.of(w);
    value.resize(c.size());
    double best_value = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < c.size(); ++k) {
      value[k] = score(cache.selection_returns(c[k]), w);
      best_value = std::max(best_value, value[k]);
    }
    const double tie = best_value - kTieTolerance * std::max(1.0, std::abs(best_value));
    std::size_t best = kNone, ties = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (value[k] < tie) continue;
      if (best == kNone) best = c[k];
      ++ties;
    }
    if (ties > 1) {
      for (std::size_t k = 0; k < c.size(); ++k) {
        if (value[k] >= tie && nondominated_candidate(c[k])) {
          best = c[k];
          break;
        }
      }
    }
    selected.push_back(best);
  }
  return selected;
}

CandidateLists top_k_by_prescore(const CandidateCache& cache, const Preferences& prefs,
                                 const ExtractionConfig& config, const CandidateLists& lists) {
  std::vector<std::size_t> all(cache.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const Scorer score = resolve_scorer(cache, prefs, config.normalisation, {all}, true);
  CandidateLists top;
  top.lists.resize(prefs.weights.size());
  for (std::size_t w = 0; w < prefs.weights.size(); ++w) {
    const std::vector<std::size_t>& c = lists.of(w);
    std::vector<double> value(c.size());
    for (std::size_t k = 0; k < c.size(); ++k) value[k] = score(cache.estimate(c[k]).prescore, w);
    std::vector<std::size_t> order(c.size());
    for (std::size_t k = 0; k < c.size(); ++k) order[k] = k;
    const std::size_t keep = std::min(config.top_k, c.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end(),
                      [&](std::size_t a, std::size_t b) {
                        return value[a] > value[b] || (value[a] == value[b] && c[a] < c[b]);
                      });
    for (std::size_t k = 0; k < keep; ++k) top.lists[w].push_back(c[order[k]]);
    std::sort(top.lists[w].begin(), top.lists[w].end());
  }
  return top;
}

}  // namespace mofb::core
