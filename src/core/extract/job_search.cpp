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

#include "core/extract/job.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

// A child improves a weight when its utility exceeds the weight's best by more than this
// (relative to the best, or to 1 if the best is smaller): rounding is not progress.
constexpr double kImprovement = 1e-9;

double improvement_threshold(double best) {
  return best + kImprovement * std::max(1.0, std::abs(best));
}

}  // namespace

void ExtractionJob::search(std::uint64_t& steps, const ProgressFn& progress, double start) {
  const AdaptiveSearchSpec& spec = config_.search;
  const std::size_t d = agent_.z_dim();
  const std::size_t num_weights = weights_.size();
  search_step_.resize(num_candidates(), 0.0);
  for (double& s : search_step_) {
    if (s == 0.0) s = spec.initial_step;
  }
  // Groups of candidates with equal returns over the objectives, in order of first member.
  std::map<std::vector<double>, std::size_t> group_of_return;
  std::vector<std::vector<std::size_t>> groups;
  auto add_to_groups = [&](std::size_t i) {
    std::vector<double> key = project(estimates_[i].undiscounted, objectives_);
    const auto it = group_of_return.find(key);
    if (it != group_of_return.end()) {
      groups[it->second].push_back(i);
      return;
    }
    group_of_return.emplace(std::move(key), groups.size());
    groups.push_back({i});
  };
  std::vector<std::size_t> estimated;
  for (std::size_t i = 0; i < num_candidates(); ++i) {
    if (!estimates_[i].full) continue;
    estimated.push_back(i);
    add_to_groups(i);
  }
  if (groups.empty()) return;  // nothing estimated to search around
  // Mean episode length so far, for fitting the last generation into the budget: over the
  // job's life, since a refinement run starts with no step of its own (at least 1 step).
  double steps_per_rollout =
      std::max(1.0, static_cast<double>(total_env_steps_) / static_cast<double>(estimated.size()));

  std::vector<double> group_utility, best_value(num_weights);
  std::vector<std::size_t> order;
  for (std::size_t generation = 0; generation < spec.max_generations && steps < search_budget_;
       ++generation) {
    resolve_utility({estimated}, /*prescores=*/false);
    // Parents: each weight's `parents` best groups that still have an unconverged member, in
    // order of rank (every weight's best first), without repeats; served[p] lists the weights
    // parent p searches for.
    std::vector<std::size_t> parents;
    std::vector<std::vector<std::size_t>> served;
    std::map<std::size_t, std::size_t> parent_slot;
    std::vector<std::vector<std::size_t>> ranked(num_weights);
    group_utility.resize(groups.size());
    for (std::size_t w = 0; w < num_weights; ++w) {
      for (std::size_t g = 0; g < groups.size(); ++g) {
        group_utility[g] = utility_of(estimates_[groups[g][0]].undiscounted, w);
      }
      order.resize(groups.size());
      for (std::size_t g = 0; g < groups.size(); ++g) order[g] = g;
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return group_utility[a] > group_utility[b];
      });
      best_value[w] = group_utility[order[0]];
      for (std::size_t g : order) {
        if (ranked[w].size() == spec.parents) break;
        for (std::size_t i : groups[g]) {
          if (search_step_[i] >= spec.min_step) {
            ranked[w].push_back(i);
            break;
          }
        }
      }
    }
    for (std::size_t rank = 0; rank < spec.parents; ++rank) {
      for (std::size_t w = 0; w < num_weights; ++w) {
        if (rank >= ranked[w].size()) continue;
        const std::size_t p = ranked[w][rank];
        auto [it, added] = parent_slot.emplace(p, parents.size());
        if (added) {
          parents.push_back(p);
          served.emplace_back();
        }
        served[it->second].push_back(w);
      }
    }
    if (parents.empty()) break;  // every good group has converged

    // Children, fitted into the rest of the budget by the mean episode length so far.
    const double remaining = static_cast<double>(search_budget_ - steps);
    const auto affordable =
        static_cast<std::size_t>(std::max(1.0, std::floor(remaining / steps_per_rollout)));
    std::size_t per_parent = spec.children;
    if (parents.size() * per_parent > affordable) {
      per_parent = std::max<std::size_t>(1, affordable / parents.size());
      if (parents.size() > affordable) {
        parents.resize(affordable);
        served.resize(affordable);
      }
    }
    RandomStream stream(config_.seed, kPurposeAdaptiveSearch, search_generations_);
    std::vector<double> z(parents.size() * per_parent * d);
    for (std::size_t p = 0; p < parents.size(); ++p) {
      for (std::size_t c = 0; c < per_parent; ++c) {
        perturbed_latent(candidates_.data() + parents[p] * d, d, search_step_[parents[p]], stream,
                         z.data() + (p * per_parent + c) * d);
      }
    }
    const std::size_t first = add_candidates(z);
    std::vector<std::size_t> children(num_candidates() - first);
    for (std::size_t k = 0; k < children.size(); ++k) children[k] = first + k;
    const std::uint64_t before = steps;
    estimate(children, horizon_, false, steps, progress, JobPhase::search, start);
    ++search_generations_;
    steps_per_rollout =
        std::max(1.0, static_cast<double>(steps - before) / static_cast<double>(children.size()));

    // Step sizes: a parent whose children improved one of its weights grows its step, and
    // passes it on; otherwise it shrinks. Children join the groups of their returns.
    search_step_.resize(num_candidates(), 0.0);
    for (std::size_t p = 0; p < parents.size(); ++p) {
      bool improved = false;
      for (std::size_t c = 0; c < per_parent && !improved; ++c) {
        const std::vector<double>& child = estimates_[first + p * per_parent + c].undiscounted;
        for (std::size_t w : served[p]) {
          if (utility_of(child, w) > improvement_threshold(best_value[w])) {
            improved = true;
            break;
          }
        }
      }
      double& step = search_step_[parents[p]];
      step *= improved ? spec.grow : spec.shrink;
      for (std::size_t c = 0; c < per_parent; ++c) search_step_[first + p * per_parent + c] = step;
    }
    for (std::size_t i : children) {
      estimated.push_back(i);
      add_to_groups(i);
    }
  }
}

}  // namespace mofb::core
