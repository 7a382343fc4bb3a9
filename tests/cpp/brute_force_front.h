// The Pareto front of a deterministic environment by brute force: the non-dominated returns
// of every action sequence of `horizon` steps (episodes that end earlier count once each time
// a sequence reaches their end). Exponential in the horizon (num_actions^horizon episodes),
// so only for small worlds: the independent check of the exact solvers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/env/environment.h"
#include "core/pareto/dominance.h"
#include "core/pareto/point_set.h"

namespace mofb::test {

inline core::PointSet brute_force_front(core::Environment& env, double gamma, int horizon) {
  const core::EnvSpec& spec = env.spec();
  const std::size_t actions = spec.num_actions;
  std::uint64_t sequences = 1;
  for (int i = 0; i < horizon; ++i) sequences *= actions;
  core::PointSet returns(spec.reward_dim);
  std::vector<double> obs(spec.obs_dim), reward(spec.reward_dim), total(spec.reward_dim);
  for (std::uint64_t sequence = 0; sequence < sequences; ++sequence) {
    env.reset(0, obs.data());
    std::fill(total.begin(), total.end(), 0.0);
    std::uint64_t code = sequence;
    double discount = 1.0;
    for (int t = 0; t < horizon; ++t) {
      const auto outcome =
          env.step(static_cast<std::int64_t>(code % actions), obs.data(), reward.data());
      code /= actions;
      for (std::size_t j = 0; j < spec.reward_dim; ++j) total[j] += discount * reward[j];
      discount *= gamma;
      if (outcome.terminated || outcome.truncated) break;
    }
    returns.push_back(total.data());
  }
  return core::nondominated_sorted(returns);
}

// Whether two fronts hold the same points up to `tolerance` in every coordinate.
inline bool same_front(const core::PointSet& a, const core::PointSet& b, double tolerance) {
  if (a.size() != b.size() || a.dim != b.dim) return false;
  std::vector<bool> used(b.size(), false);
  for (std::size_t i = 0; i < a.size(); ++i) {
    bool matched = false;
    for (std::size_t k = 0; k < b.size() && !matched; ++k) {
      if (used[k]) continue;
      matched = std::equal(a.point(i), a.point(i) + a.dim, b.point(k),
                           [&](double x, double y) { return std::abs(x - y) <= tolerance; });
      if (matched) used[k] = true;
    }
    if (!matched) return false;
  }
  return true;
}

}  // namespace mofb::test
