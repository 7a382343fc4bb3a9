// ActorFbAgent::update(): the batch, its latents, TD3's smoothed next actions, the FB loss and
// the actor's (actor_agent.h says in which order, and why).
#include <algorithm>
#include <cmath>

#include "core/actor/actor_agent.h"
#include "core/fb/sphere.h"
#include "core/fb/training_support.h"
#include "core/nn/gemm.h"
#include "core/util/error.h"

namespace mofb::core {

using detail::ComputeScope;
using detail::LossMean;
using detail::ProgressReporter;

void ActorFbAgent::sample_batch() {
  const std::size_t n = hp_.batch_size;
  const auto rows = static_cast<Eigen::Index>(n);
  const auto obs_dim = static_cast<Eigen::Index>(arch_.obs_dim);
  batch_.obs.resize(rows, static_cast<Eigen::Index>(f_input_dim(arch_)));
  batch_.next_obs.resize(rows, static_cast<Eigen::Index>(outcome_dim(arch_)));
  batch_obs_.resize(rows, obs_dim);
  batch_next_obs_.resize(rows, obs_dim);
  batch_.actions.assign(n, 0);  // one output block: F's input carries the action
  batch_.discount.resize(n);
  batch_slots_.resize(n);
  RandomStream stream(arch_.seed, kPurposeReplaySample, updates_);
  for (std::size_t i = 0; i < n; ++i) {
    const auto slot = static_cast<std::size_t>(stream.below(buffer_.size()));
    const auto row = static_cast<Eigen::Index>(i);
    batch_slots_[i] = slot;
    obs_norm_.apply(buffer_.obs(slot), &batch_obs_(row, 0), batch_obs_.outerStride());
    obs_norm_.apply(buffer_.next_obs(slot), &batch_next_obs_(row, 0),
                    batch_next_obs_.outerStride());
    batch_.obs.row(row).head(obs_dim) = batch_obs_.row(row);
    for (std::size_t j = 0; j < arch_.action_dim; ++j) {
      batch_.obs(row, obs_dim + static_cast<Eigen::Index>(j)) =
          static_cast<float>(to_unit(buffer_.action(slot)[j], j));
    }
    encode_outcome(buffer_.next_obs(slot), buffer_.action(slot), buffer_.features(slot),
                   batch_.next_obs, row);
    batch_.discount[i] = buffer_.terminal(slot) ? 0.0f : static_cast<float>(hp_.gamma);
  }
}

void ActorFbAgent::sample_latents() {
  const auto n = static_cast<Eigen::Index>(hp_.batch_size);
  const auto d = static_cast<Eigen::Index>(arch_.z_dim);
  batch_.z.resize(n, d);
  RandomStream stream(arch_.seed, kPurposeTrainingLatent, updates_);
  mixed_rows_.clear();
  for (Eigen::Index i = 0; i < n; ++i) {
    sample_sphere(stream, batch_.z.row(i));
    if (stream.uniform() < hp_.mix_ratio) mixed_rows_.push_back(i);
  }
  if (mixed_rows_.empty()) return;
  // Goal latents: B(x') of another row's outcome (online B, no gradient), as [CA]'s mix_ratio.
  const auto mixed = static_cast<Eigen::Index>(mixed_rows_.size());
  mixed_outcomes_.resize(mixed, batch_.next_obs.cols());
  for (Eigen::Index m = 0; m < mixed; ++m) {
    mixed_outcomes_.row(m) = batch_.next_obs.row(static_cast<Eigen::Index>(stream.below(n)));
  }
  core::embed(online_.fb, mixed_outcomes_, mixed_latents_, mixed_cache_);
  for (Eigen::Index m = 0; m < mixed; ++m) {
    batch_.z.row(mixed_rows_[static_cast<std::size_t>(m)]) = mixed_latents_.row(m);
  }
}

void ActorFbAgent::smoothed_next_actions() {
  const auto n = static_cast<Eigen::Index>(hp_.batch_size);
  const auto obs_dim = static_cast<Eigen::Index>(arch_.obs_dim);
  const auto actions = static_cast<Eigen::Index>(arch_.action_dim);
  const Mat<float>& next =
      policy_infer(online_.actor, batch_next_obs_, batch_.z, n, target_actor_cache_);
  batch_.bootstrap_obs.resize(n, batch_.obs.cols());
  batch_.bootstrap_obs.leftCols(obs_dim) = batch_next_obs_;
  RandomStream stream(arch_.seed, kPurposeTargetNoise, updates_);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < actions; ++j) {
      const double noise =
          std::clamp(hp_.policy_noise * stream.normal(), -hp_.noise_clip, hp_.noise_clip);
      batch_.bootstrap_obs(i, obs_dim + j) =
          static_cast<float>(std::clamp(static_cast<double>(next(i, j)) + noise, -1.0, 1.0));
    }
  }
}

void ActorFbAgent::step_optimizers(ActorUpdateTerms& terms) {
  optimizers_[0].set_learning_rate(hp_.learning_rate_f);
  optimizers_[1].set_learning_rate(hp_.learning_rate_f);
  optimizers_[2].set_learning_rate(hp_.learning_rate_f);
  optimizers_[3].set_learning_rate(hp_.learning_rate_b);
  optimizers_[4].set_learning_rate(hp_.learning_rate_actor);
  FbNetworks<float>& fb = online_.fb;
  const auto step = [&](int k, nn::Mlp<float>& net, const float* grad, nn::Mlp<float>& averaged) {
    optimizers_[static_cast<std::size_t>(k)].step(net.parameters(), grad);
    nn::polyak_update(averaged.parameters(), net.parameters(), net.num_parameters(), hp_.tau);
  };
  nn::run_tasks({[&] { step(0, fb.f_trunk, grads_.f_trunk.data(), target_.f_trunk); },
                 [&] { step(1, fb.f_heads[0], grads_.f_head0.data(), target_.f_heads[0]); },
                 [&] { step(2, fb.f_heads[1], grads_.f_head1.data(), target_.f_heads[1]); },
                 [&] { step(3, fb.b, grads_.b.data(), target_.b); }});
  // The actor through the updated F (as [CA]: the critic first, then the actor).
  std::fill(actor_grad_.begin(), actor_grad_.end(), 0.0f);
  terms.actor = actor_loss_.compute(fb, online_.actor, batch_obs_, batch_.z, hp_.target_reduction,
                                    actor_grad_.data());
  optimizers_[4].step(online_.actor.parameters(), actor_grad_.data());
}

ActorUpdateTerms ActorFbAgent::update() {
  require(buffer_.size() >= 1, ErrorKind::bad_state,
          "the replay buffer is empty: nothing to train on");
  sample_batch();
  sample_latents();
  smoothed_next_actions();
  grads_.set_zero();
  FbLossOptions options;
  options.ortho_coef = hp_.ortho_coef;
  options.target_reduction = hp_.target_reduction;
  ActorUpdateTerms terms;
  terms.fb = loss_.compute(online_.fb, target_, batch_, 1, options, grads_);
  require(std::isfinite(terms.fb.total()), ErrorKind::internal, [&] {
    return "the FB loss diverged (non-finite) at update " + std::to_string(updates_);
  });
  step_optimizers(terms);
  require(std::isfinite(terms.actor), ErrorKind::internal, [&] {
    return "the actor loss diverged (non-finite) at update " + std::to_string(updates_);
  });
  ++updates_;
  return terms;
}

void ActorFbAgent::train_offline(std::uint64_t updates, const ProgressFn& progress,
                                 std::uint64_t report_every) {
  require(buffer_.size() >= hp_.batch_size, ErrorKind::bad_state, [&] {
    return "offline training needs at least a batch of transitions (" +
           std::to_string(hp_.batch_size) + "); the agent holds " + std::to_string(buffer_.size());
  });
  const ComputeScope compute(threads_);
  LossMean losses;
  ProgressReporter reporter(progress, report_every, updates);
  for (std::uint64_t done = 0; done < updates; ++done) {
    const ActorUpdateTerms terms = update();
    losses.add(terms.fb, terms.actor);
    if (!reporter.after(done, done + 1, *this, losses)) return;
  }
  reporter.finish(*this, losses);
}

}  // namespace mofb::core
