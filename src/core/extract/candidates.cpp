#include "core/extract/candidates.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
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

namespace {

// The reward-free rollouts of collect_pool, one episode at a time, into one PoolData.
class PoolCollector {
 public:
  PoolCollector(const LatentPolicies& policies, Environment& env, const PoolSpec& spec)
      : policies_(policies),
        env_(env),
        spec_(spec),
        s_(env.spec()),
        d_(policies.z_dim()),
        obs_(s_.obs_dim),
        next_(s_.obs_dim),
        reward_(s_.reward_dim),
        z_(d_),
        action_vector_(s_.action_dim),
        features_(s_.feature_dim),
        paths_(s_.obs_dim),
        work_(policies.workspace()) {
    pool_.obs_dim = s_.obs_dim;
    pool_.reward_dim = s_.reward_dim;
    pool_.action_dim = s_.action_dim;
    pool_.feature_dim = s_.feature_dim;
  }

  void run_episode(std::size_t e) {
    RandomStream stream(spec_.seed, kPurposePoolRollout, e);
    const std::uint64_t seed = restart_seed(e, stream.next_u64());
    env_.reset(seed, obs_.data());
    remember(obs_.data());
    if (e == 0) pool_.start_obs = obs_;
    std::size_t node = restarts() ? paths_.root(obs_.data(), seed) : ExplorationPaths::kNone;
    sphere_point(stream, z_.data(), d_);
    for (std::uint64_t t = 0; t < spec_.horizon; ++t) {
      if (spec_.z_every != 0 && t != 0 && t % spec_.z_every == 0)
        sphere_point(stream, z_.data(), d_);
      int action = 0;
      const StepOutcome outcome = step(t, stream, action);
      ++pool_.env_steps;
      const std::size_t entered = remember(next_.data());
      if (outcome.terminated && s_.obs_dim != 0) pool_.terminal[entered] = 1;
      if (restarts()) node = paths_.step(node, action, next_.data());
      pool_.next_obs.insert(pool_.next_obs.end(), next_.begin(), next_.end());
      pool_.rewards.insert(pool_.rewards.end(), reward_.begin(), reward_.end());
      obs_.swap(next_);
      if (outcome.terminated || outcome.truncated) break;
      // Arrived: explore from here with a latent of its own.
      if (!replay_.empty() && t + 1 == replay_.size()) sphere_point(stream, z_.data(), d_);
    }
  }

  PoolData take() { return std::move(pool_); }

 private:
  const LatentPolicies& policies_;
  Environment& env_;
  const PoolSpec& spec_;
  const EnvSpec& s_;
  std::size_t d_;
  PoolData pool_;
  std::vector<double> obs_, next_, reward_, z_, action_vector_, features_;
  // Observations are compared exactly (bit for bit), as the replay buffer groups them. A hash
  // of their bits finds the candidates among those seen, so a step that revisits an
  // observation allocates nothing.
  std::unordered_multimap<std::uint64_t, std::size_t> seen_;  // hash -> index in distinct_obs
  ExplorationPaths paths_;
  std::vector<int> replay_;  // the action path this episode replays first (restarts)
  std::unique_ptr<LatentPolicies::Workspace> work_;

  bool restarts() const { return spec_.restart_ratio > 0; }

  // The observation's index in distinct_obs, added if new.
  std::size_t remember(const double* o) {
    if (s_.obs_dim == 0) return 0;
    std::uint64_t hash = 0;
    for (std::size_t i = 0; i < s_.obs_dim; ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, o + i, sizeof bits);
      hash = mix64(hash ^ bits);
    }
    const auto range = seen_.equal_range(hash);
    for (auto it = range.first; it != range.second; ++it) {
      if (std::memcmp(pool_.distinct_obs.data() + it->second * s_.obs_dim, o,
                      s_.obs_dim * sizeof(double)) == 0)
        return it->second;
    }
    const std::size_t index = pool_.terminal.size();
    seen_.emplace(hash, index);
    pool_.distinct_obs.insert(pool_.distinct_obs.end(), o, o + s_.obs_dim);
    pool_.terminal.push_back(0);
    return index;
  }

  // With restarts, a share of the episodes first replays the path to a rarely entered
  // observation (replay_), from that path's reset seed; returns the episode's reset seed.
  std::uint64_t restart_seed(std::size_t e, std::uint64_t seed) {
    replay_.clear();
    if (!restarts()) return seed;
    // Its own stream, so that the rollouts without restarts stay those of restart_ratio 0.
    RandomStream restart(spec_.seed, kPurposePoolRestart, e);
    if (restart.uniform() < spec_.restart_ratio) {
      const std::size_t target = paths_.choose(restart);
      if (target != ExplorationPaths::kNone) seed = paths_.path(target, replay_);
    }
    return seed;
  }

  // One step at t: epsilon-greedy (a replayed action first), into next_ and reward_.
  StepOutcome step(std::uint64_t t, RandomStream& stream, int& action) {
    const double explore = stream.uniform();
    if (!policies_.continuous()) {
      const auto random_action = static_cast<int>(stream.below(s_.num_actions));
      if (t < replay_.size()) {
        action = replay_[t];
      } else if (explore < spec_.epsilon) {
        action = random_action;
      } else {
        policies_.act(obs_.data(), z_.data(), 1, &action, nullptr, *work_);
      }
      return env_.step(action, next_.data(), reward_.data());
    }
    // Uniform in the box with the rate epsilon, the actor's mean otherwise.
    for (std::size_t j = 0; j < s_.action_dim; ++j) {
      const double u = stream.uniform();
      action_vector_[j] = s_.action_low[j] + u * (s_.action_high[j] - s_.action_low[j]);
    }
    if (explore >= spec_.epsilon) {
      policies_.act(obs_.data(), z_.data(), 1, nullptr, action_vector_.data(), *work_);
    }
    const StepOutcome outcome =
        env_.step_continuous(action_vector_.data(), next_.data(), reward_.data());
    env_.outcome_features(features_.data());
    pool_.actions.insert(pool_.actions.end(), action_vector_.begin(), action_vector_.end());
    pool_.features.insert(pool_.features.end(), features_.begin(), features_.end());
    return outcome;
  }
};

}  // namespace

PoolData collect_pool(const LatentPolicies& policies, Environment& env, const PoolSpec& spec) {
  require(spec.restart_ratio == 0 || !policies.continuous(), ErrorKind::not_supported,
          "pool restarts replay discrete action paths; agent with continuous actions cannot use "
          "them (pool_restart_ratio must be 0)");
  require(spec.restart_ratio == 0 || env.deterministic(), ErrorKind::not_supported,
          "pool restarts return to observations by replaying action paths, which needs a "
          "deterministic environment; '" +
              env.spec().name + "' is not");
  PoolCollector collector(policies, env, spec);
  for (std::size_t e = 0; e < spec.episodes; ++e) collector.run_episode(e);
  return collector.take();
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
