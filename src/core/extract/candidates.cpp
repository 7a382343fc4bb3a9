#include "core/extract/candidates.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include "core/fb/exploration_paths.h"
#include "core/util/error.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

void sphere_point(RandomStream& stream, double* z, std::size_t d) {
  double norm = 0.0;
  while (norm == 0.0) {
    norm = 0.0;
    for (std::size_t c = 0; c < d; ++c) {
      z[c] = stream.normal();
      norm += z[c] * z[c];
    }
    norm = std::sqrt(norm);
  }
  const double scale = std::sqrt(static_cast<double>(d)) / norm;
  for (std::size_t c = 0; c < d; ++c) z[c] *= scale;
}

}  // namespace

std::size_t pool_transitions(const PoolData& pool) {
  return pool.obs_dim == 0 ? 0 : pool.next_obs.size() / pool.obs_dim;
}

PoolData collect_pool(const LatentPolicies& policies, Environment& env, const PoolSpec& spec) {
  const EnvSpec& s = env.spec();
  require(spec.restart_ratio == 0 || !policies.continuous(), ErrorKind::not_supported,
          "pool restarts replay discrete action paths; agent with continuous actions cannot use "
          "them (pool_restart_ratio must be 0)");
  require(spec.restart_ratio == 0 || env.deterministic(), ErrorKind::not_supported,
          "pool restarts return to observations by replaying action paths, which needs a "
          "deterministic environment; '" +
              s.name + "' is not");
  PoolData pool;
  pool.obs_dim = s.obs_dim;
  pool.reward_dim = s.reward_dim;
  pool.action_dim = s.action_dim;
  pool.feature_dim = s.feature_dim;
  const std::size_t d = policies.z_dim();
  std::vector<double> obs(s.obs_dim), next(s.obs_dim), reward(s.reward_dim), z(d);
  std::vector<double> action_vector(s.action_dim), features(s.feature_dim);
  // Observations are compared exactly (bit for bit), as the replay buffer groups them. A hash
  // of their bits finds the candidates among those seen, so a step that revisits an
  // observation allocates nothing. Returns the observation's index in distinct_obs.
  std::unordered_multimap<std::uint64_t, std::size_t> seen;  // hash -> index in distinct_obs
  auto remember = [&](const double* o) -> std::size_t {
    if (s.obs_dim == 0) return 0;
    std::uint64_t hash = 0;
    for (std::size_t i = 0; i < s.obs_dim; ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, o + i, sizeof bits);
      hash = mix64(hash ^ bits);
    }
    const auto range = seen.equal_range(hash);
    for (auto it = range.first; it != range.second; ++it) {
      if (std::memcmp(pool.distinct_obs.data() + it->second * s.obs_dim, o,
                      s.obs_dim * sizeof(double)) == 0)
        return it->second;
    }
    const std::size_t index = pool.terminal.size();
    seen.emplace(hash, index);
    pool.distinct_obs.insert(pool.distinct_obs.end(), o, o + s.obs_dim);
    pool.terminal.push_back(0);
    return index;
  };
  const bool restarts = spec.restart_ratio > 0;
  ExplorationPaths paths(s.obs_dim);
  std::vector<int> replay;
  const std::unique_ptr<LatentPolicies::Workspace> work = policies.workspace();
  for (std::size_t e = 0; e < spec.episodes; ++e) {
    RandomStream stream(spec.seed, kPurposePoolRollout, e);
    std::uint64_t seed = stream.next_u64();
    replay.clear();
    if (restarts) {
      // Its own stream, so that the rollouts without restarts stay those of restart_ratio 0.
      RandomStream restart(spec.seed, kPurposePoolRestart, e);
      if (restart.uniform() < spec.restart_ratio) {
        const std::size_t target = paths.choose(restart);
        if (target != ExplorationPaths::kNone) seed = paths.path(target, replay);
      }
    }
    env.reset(seed, obs.data());
    remember(obs.data());
    if (e == 0) pool.start_obs = obs;
    std::size_t node = restarts ? paths.root(obs.data(), seed) : ExplorationPaths::kNone;
    sphere_point(stream, z.data(), d);
    for (std::uint64_t t = 0; t < spec.horizon; ++t) {
      if (spec.z_every != 0 && t != 0 && t % spec.z_every == 0) sphere_point(stream, z.data(), d);
      int action = 0;
      const double explore = stream.uniform();
      StepOutcome outcome;
      if (policies.continuous()) {
        // Uniform in the box with the rate epsilon, the actor's mean otherwise.
        for (std::size_t j = 0; j < s.action_dim; ++j) {
          const double u = stream.uniform();
          action_vector[j] = s.action_low[j] + u * (s.action_high[j] - s.action_low[j]);
        }
        if (explore >= spec.epsilon) {
          policies.act(obs.data(), z.data(), 1, nullptr, action_vector.data(), *work);
        }
        outcome = env.step_continuous(action_vector.data(), next.data(), reward.data());
        env.outcome_features(features.data());
        pool.actions.insert(pool.actions.end(), action_vector.begin(), action_vector.end());
        pool.features.insert(pool.features.end(), features.begin(), features.end());
      } else {
        const auto random_action = static_cast<int>(stream.below(s.num_actions));
        if (t < replay.size()) {
          action = replay[t];
        } else if (explore < spec.epsilon) {
          action = random_action;
        } else {
          policies.act(obs.data(), z.data(), 1, &action, nullptr, *work);
        }
        outcome = env.step(action, next.data(), reward.data());
      }
      ++pool.env_steps;
      const std::size_t entered = remember(next.data());
      if (outcome.terminated && s.obs_dim != 0) pool.terminal[entered] = 1;
      if (restarts) node = paths.step(node, action, next.data());
      pool.next_obs.insert(pool.next_obs.end(), next.begin(), next.end());
      pool.rewards.insert(pool.rewards.end(), reward.begin(), reward.end());
      obs.swap(next);
      if (outcome.terminated || outcome.truncated) break;
      // Arrived: explore from here with a latent of its own.
      if (!replay.empty() && t + 1 == replay.size()) sphere_point(stream, z.data(), d);
    }
  }
  return pool;
}

namespace {

// Up to spec.pool_size of 0 .. n - 1: all if fewer, otherwise a seeded subset, in order.
std::vector<std::size_t> seeded_subset(std::size_t distinct, const PoolSpec& spec) {
  std::vector<std::size_t> chosen(distinct);
  for (std::size_t i = 0; i < distinct; ++i) chosen[i] = i;
  if (distinct > spec.pool_size) {
    // A seeded partial Fisher-Yates shuffle, then back into order of first visit.
    RandomStream stream(spec.seed, kPurposePoolRollout, ~std::uint64_t{0});
    for (std::size_t i = 0; i < spec.pool_size; ++i) {
      const std::size_t j = i + static_cast<std::size_t>(stream.below(distinct - i));
      std::swap(chosen[i], chosen[j]);
    }
    chosen.resize(spec.pool_size);
    std::sort(chosen.begin(), chosen.end());
  }
  return chosen;
}

}  // namespace

std::vector<std::size_t> pool_choice(const PoolData& pool, const PoolSpec& spec) {
  return seeded_subset(pool.obs_dim == 0 ? 0 : pool.distinct_obs.size() / pool.obs_dim, spec);
}

std::vector<double> pool_observations(const PoolData& pool,
                                      const std::vector<std::size_t>& chosen) {
  std::vector<double> obs(chosen.size() * pool.obs_dim);
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    std::copy_n(pool.distinct_obs.data() + chosen[i] * pool.obs_dim, pool.obs_dim,
                obs.data() + i * pool.obs_dim);
  }
  return obs;
}

std::vector<double> pool_latents(const LatentPolicies& policies, const PoolData& pool,
                                 const PoolSpec& spec) {
  const std::size_t d = policies.z_dim();
  if (policies.continuous()) {
    const std::vector<std::size_t> chosen = seeded_subset(pool_transitions(pool), spec);
    std::vector<double> next_obs, actions, features, z(chosen.size() * d);
    for (const std::size_t t : chosen) {
      const auto copy = [t](const std::vector<double>& from, std::size_t width,
                            std::vector<double>& to) {
        to.insert(to.end(), from.begin() + static_cast<std::ptrdiff_t>(t * width),
                  from.begin() + static_cast<std::ptrdiff_t>((t + 1) * width));
      };
      copy(pool.next_obs, pool.obs_dim, next_obs);
      copy(pool.actions, pool.action_dim, actions);
      copy(pool.features, pool.feature_dim, features);
    }
    if (!chosen.empty()) {
      policies.embed_outcomes(next_obs.data(), actions.data(),
                              pool.feature_dim == 0 ? nullptr : features.data(), chosen.size(),
                              z.data());
    }
    return z;
  }
  const std::vector<std::size_t> chosen = pool_choice(pool, spec);
  const std::vector<double> obs = pool_observations(pool, chosen);
  std::vector<double> z(chosen.size() * d);
  if (!chosen.empty())
    policies.embed_outcomes(obs.data(), nullptr, nullptr, chosen.size(), z.data());
  return z;
}

std::vector<double> gaussian_latents(std::size_t count, std::size_t d, std::uint64_t seed) {
  std::vector<double> z(count * d);
  RandomStream stream(seed, kPurposeGaussianCandidate, 0);
  for (std::size_t i = 0; i < count; ++i) sphere_point(stream, z.data() + i * d, d);
  return z;
}

void perturbed_latent(const double* parent, std::size_t d, double step, RandomStream& stream,
                      double* child) {
  const double radius = std::sqrt(static_cast<double>(d));
  double norm = 0.0;
  while (norm == 0.0) {
    norm = 0.0;
    for (std::size_t c = 0; c < d; ++c) {
      child[c] = parent[c] / radius + step * stream.normal() / radius;
      norm += child[c] * child[c];
    }
    norm = std::sqrt(norm);
  }
  for (std::size_t c = 0; c < d; ++c) child[c] *= radius / norm;
}

std::vector<double> embed_transitions(const LatentPolicies& policies, const PoolData& pool) {
  const std::size_t n = pool_transitions(pool);
  std::vector<double> z(n * policies.z_dim());
  if (n != 0) {
    policies.embed_outcomes(pool.next_obs.data(), pool.actions.data(),
                            pool.feature_dim == 0 ? nullptr : pool.features.data(), n, z.data());
  }
  return z;
}

bool reward_embedding(const PoolData& pool, const std::vector<double>& embedded, std::size_t d,
                      const std::vector<std::size_t>& objectives, const double* weight, double* z) {
  const std::size_t n = pool.reward_dim == 0 ? 0 : pool.rewards.size() / pool.reward_dim;
  std::vector<double> sum(d, 0.0);
  for (std::size_t t = 0; t < n; ++t) {
    double r = 0.0;
    for (std::size_t k = 0; k < objectives.size(); ++k) {
      r += weight[k] * pool.rewards[t * pool.reward_dim + objectives[k]];
    }
    if (r == 0.0) continue;
    for (std::size_t c = 0; c < d; ++c) sum[c] += r * embedded[t * d + c];
  }
  double norm = 0.0;
  for (double v : sum) norm += v * v;
  norm = std::sqrt(norm);
  if (!(norm > 0.0)) return false;
  const double scale = std::sqrt(static_cast<double>(d)) / norm;
  for (std::size_t c = 0; c < d; ++c) z[c] = sum[c] * scale;
  return true;
}

}  // namespace mofb::core
