// ActorFbAgent: construction, conversions and the frozen-policy queries (updates in
// actor_update.cpp, collection in actor_collection.cpp).
#include "core/actor/actor_agent.h"

#include <algorithm>
#include <cmath>

#include "core/actor/actor_hyperparameters.h"
#include "core/fb/training_support.h"
#include "core/util/error.h"

namespace mofb::core {

using detail::ComputeScope;

ActorFbAgent::ActorFbAgent(const ActorArchitecture& arch, const ActorHyperparameters& hp,
                           std::size_t reward_dim)
    : arch_(arch),
      hp_(hp),
      reward_dim_(reward_dim),
      collection_stream_(arch.seed, kPurposeCollection, 0) {
  validate(arch_);
  validate(hp_);
  online_ = ActorFbNetworks<float>(arch_);
  online_.initialize(arch_.seed);
  target_ = FbNetworks<float>(f_input_dim(arch_), outcome_dim(arch_), fb_part(arch_));
  target_.copy_parameters_from(online_.fb);
  const auto adam = [](double lr) {
    nn::Adam<float>::Config config;
    config.learning_rate = lr;
    return config;
  };
  optimizers_[0] = nn::Adam<float>(online_.fb.f_trunk.num_parameters(), adam(hp_.learning_rate_f));
  optimizers_[1] =
      nn::Adam<float>(online_.fb.f_heads[0].num_parameters(), adam(hp_.learning_rate_f));
  optimizers_[2] =
      nn::Adam<float>(online_.fb.f_heads[1].num_parameters(), adam(hp_.learning_rate_f));
  optimizers_[3] = nn::Adam<float>(online_.fb.b.num_parameters(), adam(hp_.learning_rate_b));
  optimizers_[4] = nn::Adam<float>(online_.actor.num_parameters(), adam(hp_.learning_rate_actor));
  grads_.resize_like(online_.fb);
  actor_grad_.resize(online_.actor.num_parameters());
  obs_norm_ = RunningNormalizer(arch_.obs_dim);
  feature_norm_ = RunningNormalizer(arch_.feature_dim);
  buffer_ = TransitionStore(hp_.replay_capacity, arch_.obs_dim, arch_.action_dim, arch_.feature_dim,
                            reward_dim_);
}

double ActorFbAgent::to_unit(double action, std::size_t j) const {
  const double low = arch_.action_low[j], high = arch_.action_high[j];
  return std::clamp(2.0 * (action - low) / (high - low) - 1.0, -1.0, 1.0);
}

double ActorFbAgent::from_unit(double unit, std::size_t j) const {
  const double low = arch_.action_low[j], high = arch_.action_high[j];
  return std::clamp(low + (unit + 1.0) * 0.5 * (high - low), low, high);
}

void ActorFbAgent::encode_outcome(const double* next_obs, const double* action,
                                  const double* features, Mat<float>& out, Eigen::Index row) const {
  const Eigen::Index stride = out.outerStride();
  obs_norm_.apply(next_obs, &out(row, 0), stride);
  const auto obs_dim = static_cast<Eigen::Index>(arch_.obs_dim);
  for (std::size_t j = 0; j < arch_.action_dim; ++j) {
    out(row, obs_dim + static_cast<Eigen::Index>(j)) = static_cast<float>(to_unit(action[j], j));
  }
  if (arch_.feature_dim != 0) {
    feature_norm_.apply(features, &out(row, obs_dim + static_cast<Eigen::Index>(arch_.action_dim)),
                        stride);
  }
}

void ActorFbAgent::set_param(const std::string& name, double value) {
  ActorHyperparameters validated = hp_;
  set_actor_hyperparameter(validated, name, value);  // the name and range, before the state check
  const bool capacity = name == "replay_capacity";
  require(!capacity || buffer_.size() == 0, ErrorKind::bad_state,
          "replay_capacity cannot change once the agent holds transitions");
  hp_ = validated;
  if (capacity) {
    buffer_ = TransitionStore(hp_.replay_capacity, arch_.obs_dim, arch_.action_dim,
                              arch_.feature_dim, reward_dim_);
  }
}

void ActorFbAgent::set_counters(std::uint64_t env_steps, std::uint64_t updates,
                                std::uint64_t episodes) {
  env_steps_ = env_steps;
  updates_ = updates;
  episodes_ = episodes;
  for (auto& optimizer : optimizers_) optimizer.set_steps(updates);
}

void ActorFbAgent::set_environment_info(std::string name,
                                        std::vector<std::string> objective_names) {
  environment_name_ = std::move(name);
  objective_names_ = std::move(objective_names);
}

void ActorFbAgent::act(const double* obs, const double* z, std::size_t count,
                       double* actions) const {
  QueryWorkspace work;
  act(obs, z, count, actions, work);
}

void ActorFbAgent::act(const double* obs, const double* z, std::size_t count, double* actions,
                       QueryWorkspace& work) const {
  const ComputeScope compute(threads_);
  const auto n = static_cast<Eigen::Index>(count);
  const auto d = static_cast<Eigen::Index>(arch_.z_dim);
  nn::grow_rows(work.obs, n, static_cast<Eigen::Index>(arch_.obs_dim));
  nn::grow_rows(work.latents, n, d);
  for (Eigen::Index i = 0; i < n; ++i) {
    obs_norm_.apply(obs + static_cast<std::size_t>(i) * arch_.obs_dim, &work.obs(i, 0),
                    work.obs.outerStride());
    for (Eigen::Index c = 0; c < d; ++c) {
      work.latents(i, c) = static_cast<float>(z[static_cast<std::size_t>(i * d + c)]);
    }
  }
  const Mat<float>& u = policy_infer(online_.actor, work.obs, work.latents, n, work.actor);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < arch_.action_dim; ++j) {
      actions[static_cast<std::size_t>(i) * arch_.action_dim + j] =
          from_unit(static_cast<double>(u(i, static_cast<Eigen::Index>(j))), j);
    }
  }
}

void ActorFbAgent::q_values(const double* obs, const double* actions, const double* z,
                            std::size_t count, double* q) const {
  const ComputeScope compute(threads_);
  QueryWorkspace work;
  const auto n = static_cast<Eigen::Index>(count);
  const auto d = static_cast<Eigen::Index>(arch_.z_dim);
  const auto obs_dim = static_cast<Eigen::Index>(arch_.obs_dim);
  work.obs_action.resize(n, static_cast<Eigen::Index>(f_input_dim(arch_)));
  work.latents.resize(n, d);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t row = static_cast<std::size_t>(i);
    obs_norm_.apply(obs + row * arch_.obs_dim, &work.obs_action(i, 0),
                    work.obs_action.outerStride());
    for (std::size_t j = 0; j < arch_.action_dim; ++j) {
      work.obs_action(i, obs_dim + static_cast<Eigen::Index>(j)) =
          static_cast<float>(to_unit(actions[row * arch_.action_dim + j], j));
    }
    for (Eigen::Index c = 0; c < d; ++c) {
      work.latents(i, c) = static_cast<float>(z[row * arch_.z_dim + static_cast<std::size_t>(c)]);
    }
  }
  reduced_q(online_.fb, work.obs_action, work.latents, n, hp_.target_reduction, work.f, work.q);
  for (Eigen::Index i = 0; i < n; ++i) q[i] = static_cast<double>(work.q(i));
}

void ActorFbAgent::embed(const double* next_obs, const double* actions, const double* features,
                         std::size_t count, double* z_out) const {
  const ComputeScope compute(threads_);
  QueryWorkspace work;
  const auto n = static_cast<Eigen::Index>(count);
  work.outcome.resize(n, static_cast<Eigen::Index>(outcome_dim(arch_)));
  for (std::size_t i = 0; i < count; ++i) {
    encode_outcome(next_obs + i * arch_.obs_dim, actions + i * arch_.action_dim,
                   features == nullptr ? nullptr : features + i * arch_.feature_dim, work.outcome,
                   static_cast<Eigen::Index>(i));
  }
  Mat<float> embedded;
  core::embed(online_.fb, work.outcome, embedded, work.f);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      z_out, n, static_cast<Eigen::Index>(arch_.z_dim)) = embedded.cast<double>();
}

void ActorFbAgent::reward_latent_for_weights(const double* weights, double* z_out) const {
  require(buffer_.size() >= 1, ErrorKind::bad_state,
          "the replay buffer is empty: no data to infer a reward latent from");
  require(reward_dim_ >= 1, ErrorKind::bad_state, "the agent's buffer holds no rewards");
  bool any = false;
  for (std::size_t k = 0; k < reward_dim_; ++k) {
    require(std::isfinite(weights[k]), ErrorKind::invalid_argument,
            [&] { return "weights[" + std::to_string(k) + "] is not finite"; });
    any = any || weights[k] != 0;
  }
  require(any, ErrorKind::invalid_argument, "weights are all zero");
  std::vector<double> rewards(buffer_.size(), 0.0);
  for (std::size_t i = 0; i < rewards.size(); ++i) {
    const double* reward = buffer_.reward(i);
    for (std::size_t k = 0; k < reward_dim_; ++k) rewards[i] += weights[k] * reward[k];
  }
  reward_latent(rewards.data(), z_out);
}

void ActorFbAgent::reward_latent(const double* rewards, double* z_out) const {
  require(buffer_.size() >= 1, ErrorKind::bad_state,
          "the replay buffer is empty: no data to infer a reward latent from");
  // In blocks, so that B's pass over a million transitions does not hold them all at once.
  constexpr std::size_t kBlock = 4096;
  const std::size_t d = arch_.z_dim;
  std::vector<double> sum(d, 0.0), embedded(kBlock * d);
  for (std::size_t begin = 0; begin < buffer_.size(); begin += kBlock) {
    const std::size_t count = std::min(kBlock, buffer_.size() - begin);
    // Stored rows are contiguous in the store's arrays.
    embed(buffer_.next_obs(begin), buffer_.action(begin),
          arch_.feature_dim == 0 ? nullptr : buffer_.features(begin), count, embedded.data());
    for (std::size_t i = 0; i < count; ++i) {
      const double r = rewards[begin + i];
      require(std::isfinite(r), ErrorKind::invalid_argument,
              [&] { return "rewards[" + std::to_string(begin + i) + "] is not finite"; });
      for (std::size_t c = 0; c < d; ++c) sum[c] += r * embedded[i * d + c];
    }
  }
  double norm = 0;
  for (const double v : sum) norm += v * v;
  norm = std::sqrt(norm);
  require(norm > 0, ErrorKind::bad_state,
          "the weighted reward is zero on every stored transition: no latent to infer");
  const double scale = std::sqrt(static_cast<double>(d)) / norm;
  for (std::size_t c = 0; c < d; ++c) z_out[c] = sum[c] * scale;
}

}  // namespace mofb::core
