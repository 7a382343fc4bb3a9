#include "core/fb/fb_agent.h"

#include <algorithm>
#include <cmath>

#include "core/fb/hyperparameters.h"
#include "core/fb/training_support.h"
#include "core/nn/gemm.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

using detail::ComputeScope;
using detail::LossMean;
using detail::ProgressReporter;

nn::Adam<float>::Config adam_config(double learning_rate) {
  nn::Adam<float>::Config config;
  config.learning_rate = learning_rate;
  return config;
}

// 2^(-updates / half_life), floored at 0.1; 1 when the half-life is 0.
double learning_rate_factor(const FbHyperparameters& hp, std::uint64_t updates) {
  if (hp.learning_rate_half_life == 0) return 1.0;
  const double halvings =
      static_cast<double>(updates) / static_cast<double>(hp.learning_rate_half_life);
  return std::max(0.1, std::exp2(-halvings));
}

FbLossOptions loss_options(const FbHyperparameters& hp) {
  FbLossOptions options;
  options.ortho_coef = hp.ortho_coef;
  options.boltzmann_temperature = hp.boltzmann_temperature;
  options.target_reduction = hp.target_reduction;
  options.q_loss_coef = hp.q_loss_coef;
  options.double_target = hp.double_target;
  return options;
}

}  // namespace

FbAgent::FbAgent(const FbArchitecture& arch, const FbHyperparameters& hp, std::size_t reward_dim)
    : arch_(arch), hp_(hp), collection_stream_(arch.seed, kPurposeCollection) {
  validate(arch_);
  validate(hp_);
  encoder_ = ObsEncoder(arch_);
  online_ = FbNetworks<float>(encoder_.output_dim(), arch_);
  online_.initialize(arch_.seed);
  target_ = online_;
  optimizers_[0] =
      nn::Adam<float>(online_.f_trunk.num_parameters(), adam_config(hp_.learning_rate_f));
  optimizers_[1] =
      nn::Adam<float>(online_.f_heads[0].num_parameters(), adam_config(hp_.learning_rate_f));
  optimizers_[2] =
      nn::Adam<float>(online_.f_heads[1].num_parameters(), adam_config(hp_.learning_rate_f));
  optimizers_[3] = nn::Adam<float>(online_.b.num_parameters(), adam_config(hp_.learning_rate_b));
  grads_.resize_like(online_);
  buffer_ = ReplayBuffer(hp_.replay_capacity, arch_.obs_dim, reward_dim);
  paths_ = ExplorationPaths(arch_.obs_dim);
  collection_z_.assign(arch_.z_dim, 0.0);
}

void FbAgent::set_param(const std::string& name, double value) {
  FbHyperparameters validated = hp_;
  set_hyperparameter(validated, name, value);  // the name and range, before the state check
  const bool capacity = name == "replay_capacity";
  require(!capacity || buffer_.size() == 0, ErrorKind::bad_state,
          "replay_capacity cannot change once the agent holds transitions");
  // Other lanes are other copies: the ones kept for collection go now (a vectorised Python
  // environment gets its lanes back).
  if (validated.collection_envs != hp_.collection_envs) lanes_.clear();
  hp_ = validated;
  if (capacity) buffer_ = ReplayBuffer(hp_.replay_capacity, arch_.obs_dim, buffer_.reward_dim());
}

void FbAgent::set_counters(std::uint64_t env_steps, std::uint64_t updates, std::uint64_t episodes) {
  env_steps_ = env_steps;
  updates_ = updates;
  episodes_ = episodes;
}

void FbAgent::set_environment_info(std::string name, std::vector<std::string> objective_names) {
  environment_name_ = std::move(name);
  objective_names_ = std::move(objective_names);
}

FbLossTerms FbAgent::update() {
  require(buffer_.size() >= 1, ErrorKind::bad_state,
          "the replay buffer is empty: nothing to train on");
  sample_batch();
  sample_latents(updates_);
  assemble_multistep();
  grads_.set_zero();
  const nn::ScopedGemmPrecision precision(hp_.bf16_products ? nn::GemmPrecision::bf16
                                                            : nn::GemmPrecision::fp32);
  const FbLossTerms terms =
      loss_.compute(online_, target_, batch_, arch_.num_actions, loss_options(hp_), grads_);
  require(std::isfinite(terms.total()), ErrorKind::internal, [&] {
    return "the FB loss diverged (non-finite) at update " + std::to_string(updates_);
  });
  const double decay = learning_rate_factor(hp_, updates_);
  optimizers_[0].set_learning_rate(hp_.learning_rate_f * decay);
  optimizers_[1].set_learning_rate(hp_.learning_rate_f * decay);
  optimizers_[2].set_learning_rate(hp_.learning_rate_f * decay);
  optimizers_[3].set_learning_rate(hp_.learning_rate_b * decay);
  // Each network's Adam step and Polyak average is its own task (nn::run_tasks); with two
  // threads the trunk and head 1 share one, head 0 and B the other (about equal halves).
  const auto step = [&](int k, nn::Mlp<float>& net, const float* grad, nn::Mlp<float>& averaged) {
    optimizers_[static_cast<std::size_t>(k)].step(net.parameters(), grad);
    nn::polyak_update(averaged.parameters(), net.parameters(), net.num_parameters(), hp_.tau);
  };
  nn::run_tasks({[&] { step(0, online_.f_trunk, grads_.f_trunk.data(), target_.f_trunk); },
                 [&] { step(1, online_.f_heads[0], grads_.f_head0.data(), target_.f_heads[0]); },
                 [&] { step(2, online_.f_heads[1], grads_.f_head1.data(), target_.f_heads[1]); },
                 [&] { step(3, online_.b, grads_.b.data(), target_.b); }});
  ++updates_;
  return terms;
}

void FbAgent::train_offline(std::uint64_t updates, const ProgressFn& progress,
                            std::uint64_t report_every) {
  require(buffer_.size() >= 1, ErrorKind::bad_state,
          "offline training needs a dataset: the agent holds no transitions");
  const ComputeScope compute(threads_);
  LossMean losses;
  ProgressReporter reporter(progress, report_every, updates);
  for (std::uint64_t done = 0; done < updates; ++done) {
    losses.add(update());
    if (!reporter.after(done, done + 1, *this, losses)) return;
  }
  reporter.finish(*this, losses);
}

std::array<const Mat<float>*, 2> FbAgent::forward_f(const double* obs, const double* z,
                                                    std::size_t count, QueryWorkspace& work) const {
  // The workspace only grows (nn::grow_rows): batches that shrink reuse its storage.
  const auto n = static_cast<Eigen::Index>(count);
  nn::grow_rows(work.input, n, static_cast<Eigen::Index>(encoder_.output_dim()));
  encoder_.encode(obs, count, work.input);
  nn::grow_rows(work.latents, n, static_cast<Eigen::Index>(arch_.z_dim));
  work.latents.topRows(n) =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          z, n, static_cast<Eigen::Index>(arch_.z_dim))
          .cast<float>();
  return infer_heads(online_, work.input, work.latents, n, work.cache);
}

void FbAgent::compute_q(const double* obs, const double* z, std::size_t count,
                        QueryWorkspace& work) const {
  const ComputeScope compute(threads_);
  core::q_values_of_rows(forward_f(obs, z, count, work), work.latents,
                         static_cast<Eigen::Index>(count), arch_.num_actions, hp_.target_reduction,
                         work.q);
}

void FbAgent::greedy_actions(const double* obs, const double* z, std::size_t count,
                             int* actions) const {
  QueryWorkspace work;
  greedy_actions(obs, z, count, actions, work);
}

void FbAgent::greedy_actions(const double* obs, const double* z, std::size_t count, int* actions,
                             QueryWorkspace& work) const {
  compute_q(obs, z, count, work);
  argmax_rows(work.q, static_cast<Eigen::Index>(count),
              static_cast<Eigen::Index>(arch_.num_actions), work.best);
  std::copy(work.best.begin(), work.best.end(), actions);
}

void FbAgent::q_values(const double* obs, const double* z, std::size_t count, double* q_out) const {
  QueryWorkspace work;
  compute_q(obs, z, count, work);
  const auto n = static_cast<Eigen::Index>(count);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      q_out, n, static_cast<Eigen::Index>(arch_.num_actions)) =
      work.q.topLeftCorner(n, static_cast<Eigen::Index>(arch_.num_actions)).cast<double>();
}

void FbAgent::embed(const double* obs, std::size_t count, double* z_out) const {
  const auto n = static_cast<Eigen::Index>(count);
  Mat<float> input(n, static_cast<Eigen::Index>(encoder_.output_dim()));
  encoder_.encode(obs, count, input);
  FbQueryCache<float> cache;
  Mat<float> embedded;
  {
    const ComputeScope compute(threads_);
    core::embed(online_, input, embedded, cache);
  }
  // Renormalise in double: the float network gets the norm right only to ~1e-7.
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> out(
      z_out, n, embedded.cols());
  out = embedded.cast<double>();
  if (!arch_.normalize_b) return;
  const double radius = std::sqrt(static_cast<double>(embedded.cols()));
  for (Eigen::Index i = 0; i < n; ++i) {
    const double norm = out.row(i).norm();
    if (norm > 0) out.row(i) *= radius / norm;
  }
}

void FbAgent::forward_measure(const double* obs, const double* z, std::size_t count,
                              double* f_out) const {
  QueryWorkspace work;
  const ComputeScope compute(threads_);
  const auto heads = forward_f(obs, z, count, work);
  const auto n = static_cast<Eigen::Index>(count);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      f_out, n, heads[0]->cols()) =
      ((heads[0]->topRows(n) + heads[1]->topRows(n)) * 0.5f).cast<double>();
}

std::vector<double> FbAgent::transition_weights() const {
  const double beta = hp_.replay_balance;
  const std::size_t n = buffer_.size();
  std::vector<double> weight(n, n == 0 ? 0.0 : (1.0 - beta) / static_cast<double>(n));
  for (std::size_t g = 0; g < buffer_.num_groups(); ++g) {
    const auto& members = buffer_.group(g);
    const double share = beta / static_cast<double>(buffer_.num_groups() * members.size());
    for (std::size_t i : members) weight[i] += share;
  }
  return weight;
}

void FbAgent::reward_latent(const double* rewards, double* z_out) const {
  require(buffer_.size() >= 1, ErrorKind::bad_state,
          "reward inference needs transitions: the agent's buffer is empty");
  // z_r = E_rho[r(s') B(s')] under the training distribution rho: a mixture of uniform over
  // transitions (weight 1 - beta) and uniform over distinct next observations (beta).
  const std::size_t d = arch_.z_dim;
  const std::size_t n = buffer_.size();
  const std::vector<double> weight = transition_weights();
  const std::size_t chunk = 1024;
  std::vector<double> sum(d, 0.0), embedded(chunk * d);
  for (std::size_t first = 0; first < n; first += chunk) {
    const std::size_t count = std::min(chunk, n - first);
    // The buffer stores transitions contiguously, so consecutive next observations form
    // one row-major block.
    embed(buffer_.next_obs(first), count, embedded.data());
    for (std::size_t i = 0; i < count; ++i) {
      const double w = weight[first + i] * rewards[first + i];
      for (std::size_t c = 0; c < d; ++c) sum[c] += w * embedded[i * d + c];
    }
  }
  double norm = 0.0;
  for (double v : sum) norm += v * v;
  norm = std::sqrt(norm);
  require(norm > 0.0, ErrorKind::invalid_argument,
          "the reward is zero on every transition of the buffer: its latent is undefined");
  for (std::size_t c = 0; c < d; ++c) z_out[c] = sum[c] * std::sqrt(static_cast<double>(d)) / norm;
}

}  // namespace mofb::core
