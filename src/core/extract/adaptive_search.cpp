// The adaptive strategy's search (AdaptiveSearchSpec): a (mu, lambda)-style evolution strategy
// on the sphere of radius sqrt(d), run for all weights at once.
//
// Candidates with the same return over the objectives are interchangeable for every weight,
// so the search works on groups of equal returns: a weight ranks the groups by utility, and
// a group's parent is its lowest-index member that has not converged. Weights that rank the
// same groups first share their parents, so nearby weights search as one cluster and the cost
// of a generation grows with the number of distinct good returns, not with the weights.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/extract/pipeline.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

// A child improves a weight when its utility exceeds the weight's best by more than this
// (relative to the best, or to 1 if the best is smaller): rounding is not progress.
constexpr double kImprovement = 1e-9;

double improvement_threshold(double best) {
  return best + kImprovement * std::max(1.0, std::abs(best));
}

// Candidates grouped by their return over the objectives, groups in order of first member.
struct ReturnGroups {
  std::map<std::vector<double>, std::size_t> index_of_return;
  std::vector<std::vector<std::size_t>> members;

  void add(std::vector<double> key, std::size_t candidate) {
    const auto it = index_of_return.find(key);
    if (it != index_of_return.end()) {
      members[it->second].push_back(candidate);
      return;
    }
    index_of_return.emplace(std::move(key), members.size());
    members.push_back({candidate});
  }
};

// A generation's parents: candidate indices, the weights each one searches for, and each
// weight's best group utility (what a child must beat to improve it).
struct Parents {
  std::vector<std::size_t> candidates;
  std::vector<std::vector<std::size_t>> served;
  std::vector<double> best_value;
};

// Each weight's `spec.parents` best groups that still have an unconverged member (step >=
// min_step), in order of rank (every weight's best first), without repeats.
// utility_of(candidate, weight) scores a candidate's estimate.
template <typename UtilityOf>
Parents choose_parents(const ReturnGroups& groups, std::size_t num_weights,
                       const AdaptiveSearchSpec& spec, const std::vector<double>& step,
                       const UtilityOf& utility_of) {
  Parents out;
  out.best_value.resize(num_weights);
  std::vector<std::vector<std::size_t>> ranked(num_weights);
  std::vector<double> group_utility(groups.members.size());
  std::vector<std::size_t> order(groups.members.size());
  for (std::size_t w = 0; w < num_weights; ++w) {
    for (std::size_t g = 0; g < groups.members.size(); ++g) {
      group_utility[g] = utility_of(groups.members[g][0], w);
      order[g] = g;
    }
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return group_utility[a] > group_utility[b];
    });
    out.best_value[w] = group_utility[order[0]];
    for (std::size_t g : order) {
      if (ranked[w].size() == spec.parents) break;
      for (std::size_t i : groups.members[g]) {
        if (step[i] >= spec.min_step) {
          ranked[w].push_back(i);
          break;
        }
      }
    }
  }
  std::map<std::size_t, std::size_t> slot_of_parent;
  for (std::size_t rank = 0; rank < spec.parents; ++rank) {
    for (std::size_t w = 0; w < num_weights; ++w) {
      if (rank >= ranked[w].size()) continue;
      const std::size_t p = ranked[w][rank];
      auto [it, added] = slot_of_parent.emplace(p, out.candidates.size());
      if (added) {
        out.candidates.push_back(p);
        out.served.emplace_back();
      }
      out.served[it->second].push_back(w);
    }
  }
  return out;
}

// Children per parent, fitted into the `remaining` steps of the budget by the mean episode
// length so far: fewer children per parent, then fewer parents (the last ones dropped).
std::size_t fit_children(Parents& parents, std::size_t children, double remaining,
                         double steps_per_rollout) {
  const auto affordable =
      static_cast<std::size_t>(std::max(1.0, std::floor(remaining / steps_per_rollout)));
  const std::size_t n = parents.candidates.size();
  if (n * children <= affordable) return children;
  if (n > affordable) {
    parents.candidates.resize(affordable);
    parents.served.resize(affordable);
  }
  return std::max<std::size_t>(1, affordable / n);
}

// Step sizes: a parent whose children improved one of its weights grows its step and passes
// it on to its children; otherwise it shrinks.
void update_steps(const CandidateCache& cache, const AdaptiveSearchSpec& spec, const Scorer& score,
                  const Parents& parents, std::size_t first_child, std::size_t per_parent,
                  std::vector<double>& step) {
  step.resize(cache.size(), 0.0);
  for (std::size_t p = 0; p < parents.candidates.size(); ++p) {
    bool improved = false;
    for (std::size_t c = 0; c < per_parent && !improved; ++c) {
      const std::vector<double>& child = cache.selection_returns(first_child + p * per_parent + c);
      for (std::size_t w : parents.served[p]) {
        if (score(child, w) > improvement_threshold(parents.best_value[w])) {
          improved = true;
          break;
        }
      }
    }
    double& own = step[parents.candidates[p]];
    own *= improved ? spec.grow : spec.shrink;
    for (std::size_t c = 0; c < per_parent; ++c) step[first_child + p * per_parent + c] = own;
  }
}

// One generation's children: per_parent perturbed latents of each parent at its step size; a
// composite parent's children keep its route and perturb its last hop's latent. Returns the
// index of the first child.
std::size_t add_children(CandidateCache& cache, const Parents& parents, std::size_t per_parent,
                         const std::vector<double>& step, RandomStream& stream) {
  const std::size_t d = cache.z_dim();
  std::vector<double> z(parents.candidates.size() * per_parent * d);
  std::vector<CandidateRoute> routes(z.size() / d);
  for (std::size_t p = 0; p < parents.candidates.size(); ++p) {
    const std::size_t parent = parents.candidates[p];
    for (std::size_t c = 0; c < per_parent; ++c) {
      perturbed_latent(cache.latent(parent), d, step[parent], stream,
                       z.data() + (p * per_parent + c) * d);
      routes[p * per_parent + c] = cache.route(parent);
    }
  }
  return cache.add(z, std::move(routes));
}

}  // namespace

void adaptive_search(PhaseContext& ctx, CandidateCache& cache, const Preferences& prefs,
                     std::uint64_t budget, SearchState& state) {
  const AdaptiveSearchSpec& spec = ctx.config.search;
  state.step.resize(cache.size(), 0.0);
  for (double& s : state.step) {
    if (s == 0.0) s = spec.initial_step;
  }
  ReturnGroups groups;
  std::vector<std::size_t> estimated;
  for (std::size_t i = 0; i < cache.size(); ++i) {
    if (!cache.estimate(i).full) continue;
    estimated.push_back(i);
    groups.add(project(cache.selection_returns(i), prefs.objectives), i);
  }
  if (groups.members.empty()) return;  // nothing estimated to search around
  // Mean episode length so far, for fitting the last generation into the budget: over the
  // job's life, since a refinement run starts with no step of its own (at least 1 step).
  double steps_per_rollout = std::max(
      1.0, static_cast<double>(cache.total_env_steps()) / static_cast<double>(estimated.size()));
  for (std::size_t generation = 0; generation < spec.max_generations && ctx.steps < budget;
       ++generation) {
    const Scorer score = resolve_scorer(cache, prefs, ctx.config.normalisation, {estimated}, false);
    const auto utility_of_candidate = [&](std::size_t i, std::size_t w) {
      return score(cache.selection_returns(i), w);
    };
    Parents parents =
        choose_parents(groups, prefs.weights.size(), spec, state.step, utility_of_candidate);
    if (parents.candidates.empty()) break;  // every good group has converged
    const std::size_t per_parent = fit_children(
        parents, spec.children, static_cast<double>(budget - ctx.steps), steps_per_rollout);
    RandomStream stream(ctx.config.seed, kPurposeAdaptiveSearch, state.generations);
    const std::size_t first = add_children(cache, parents, per_parent, state.step, stream);
    std::vector<std::size_t> children(cache.size() - first);
    for (std::size_t k = 0; k < children.size(); ++k) children[k] = first + k;
    const std::uint64_t before = ctx.steps;
    estimate(ctx, cache, children, ctx.horizon, false, JobPhase::search);
    ++state.generations;
    steps_per_rollout = std::max(
        1.0, static_cast<double>(ctx.steps - before) / static_cast<double>(children.size()));
    update_steps(cache, spec, score, parents, first, per_parent, state.step);
    for (std::size_t i : children) {
      estimated.push_back(i);
      groups.add(project(cache.selection_returns(i), prefs.objectives), i);
    }
  }
}

}  // namespace mofb::core
