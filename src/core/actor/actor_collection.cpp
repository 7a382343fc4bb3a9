// ActorFbAgent's reward-free online collection: the policy of a latent plus Gaussian noise.
#include <algorithm>
#include <cmath>

#include "core/actor/actor_agent.h"
#include "core/fb/training_support.h"
#include "core/util/error.h"

namespace mofb::core {

using detail::ComputeScope;
using detail::LossMean;
using detail::ProgressReporter;

namespace {

// A point uniformly distributed on the sphere of radius `radius`.
void sample_sphere_point(RandomStream& stream, double radius, std::vector<double>& point) {
  double norm = 0;
  while (norm == 0) {
    for (double& v : point) v = stream.normal();
    norm = 0;
    for (const double v : point) norm += v * v;
    norm = std::sqrt(norm);
  }
  for (double& v : point) v *= radius / norm;
}

}  // namespace

void ActorFbAgent::draw_collection_latent() {
  const std::size_t d = arch_.z_dim;
  collection_z_.assign(d, 0.0);
  latent_steps_ = 0;
  // The draw happens only when the option is on, so that collection without it keeps its stream.
  const bool seek_goal = hp_.collection_goal_ratio > 0 && env_steps_ >= hp_.random_steps &&
                         buffer_.size() != 0 &&
                         collection_stream_.uniform() < hp_.collection_goal_ratio;
  if (seek_goal) {
    draw_goal_latent();
    return;
  }
  sample_sphere_point(collection_stream_, std::sqrt(static_cast<double>(d)), collection_z_);
}

void ActorFbAgent::draw_goal_latent() {
  const std::size_t d = arch_.z_dim, k = hp_.collection_goal_candidates;
  const std::size_t obs_dim = arch_.obs_dim, action_dim = arch_.action_dim;
  const std::size_t feature_dim = arch_.feature_dim;
  goal_next_obs_.resize(k * obs_dim);
  goal_actions_.resize(k * action_dim);
  goal_features_.resize(k * feature_dim);
  goal_latents_.resize(k * d);
  for (std::size_t i = 0; i < k; ++i) {
    const auto slot = static_cast<std::size_t>(collection_stream_.below(buffer_.size()));
    std::copy_n(buffer_.next_obs(slot), obs_dim, goal_next_obs_.begin() + i * obs_dim);
    std::copy_n(buffer_.action(slot), action_dim, goal_actions_.begin() + i * action_dim);
    std::copy_n(buffer_.features(slot), feature_dim, goal_features_.begin() + i * feature_dim);
  }
  embed(goal_next_obs_.data(), goal_actions_.data(),
        feature_dim == 0 ? nullptr : goal_features_.data(), k, goal_latents_.data());
  // The embeddings have norm sqrt(d): the nearest to a random direction has the largest
  // inner product with it.
  sample_sphere_point(collection_stream_, 1.0, collection_z_);
  std::size_t best = 0;
  double best_dot = -1e300;
  for (std::size_t i = 0; i < k; ++i) {
    double dot = 0;
    for (std::size_t c = 0; c < d; ++c) dot += collection_z_[c] * goal_latents_[i * d + c];
    if (dot > best_dot) {
      best_dot = dot;
      best = i;
    }
  }
  std::copy_n(goal_latents_.begin() + best * d, d, collection_z_.begin());
}

void ActorFbAgent::start_episode(Environment& env) {
  env.reset(collection_stream_.next_u64(), obs_.data());
  obs_norm_.add(obs_.data());
  draw_collection_latent();
  episode_running_ = true;
}

void ActorFbAgent::collection_action(double* action) {
  if (env_steps_ < hp_.random_steps) {
    for (std::size_t j = 0; j < arch_.action_dim; ++j) {
      action[j] = from_unit(2.0 * collection_stream_.uniform() - 1.0, j);
    }
    return;
  }
  act(obs_.data(), collection_z_.data(), 1, action, collection_work_);
  for (std::size_t j = 0; j < arch_.action_dim; ++j) {
    const double unit = to_unit(action[j], j) + hp_.exploration_noise * collection_stream_.normal();
    action[j] = from_unit(std::clamp(unit, -1.0, 1.0), j);
  }
}

void ActorFbAgent::train_online(Environment& env, std::uint64_t steps, const ProgressFn& progress,
                                std::uint64_t report_every) {
  const EnvSpec& spec = env.spec();
  check_env_fits(arch_, spec);
  require(spec.reward_dim == reward_dim_, ErrorKind::invalid_argument, [&] {
    return "environment '" + spec.name + "' has " + std::to_string(spec.reward_dim) +
           " objectives; the agent was made for " + std::to_string(reward_dim_);
  });
  const ComputeScope compute(threads_);
  obs_.resize(arch_.obs_dim);
  next_obs_.resize(arch_.obs_dim);
  action_.resize(arch_.action_dim);
  features_.resize(arch_.feature_dim);
  reward_.resize(reward_dim_);
  // A different environment (or one whose episode ended elsewhere) starts a new episode.
  if (env.serial() != collecting_env_serial_ || !env.episode_running()) episode_running_ = false;
  collecting_env_serial_ = env.serial();
  if (environment_name_.empty()) set_environment_info(spec.name, spec.objective_names);
  LossMean losses;
  ProgressReporter reporter(progress, report_every, steps);
  for (std::uint64_t done = 0; done < steps; ++done) {
    if (!episode_running_) start_episode(env);
    if (latent_steps_ >= hp_.z_resample_every) draw_collection_latent();
    collection_action(action_.data());
    const StepOutcome outcome =
        env.step_continuous(action_.data(), next_obs_.data(), reward_.data());
    env.outcome_features(features_.data());
    buffer_.add(obs_.data(), action_.data(), next_obs_.data(), features_.data(), reward_.data(),
                outcome.terminated);
    obs_norm_.add(next_obs_.data());
    if (arch_.feature_dim != 0) feature_norm_.add(features_.data());
    ++env_steps_;
    ++latent_steps_;
    if (buffer_.size() >= hp_.batch_size && env_steps_ % hp_.update_every == 0) {
      const ActorUpdateTerms terms = update();
      losses.add(terms.fb, terms.actor);
    }
    if (outcome.terminated || outcome.truncated) {
      episode_running_ = false;
      ++episodes_;
    } else {
      obs_.swap(next_obs_);
    }
    if (!reporter.after(done, done + 1, *this, losses)) return;
  }
  reporter.finish(*this, losses);
}

}  // namespace mofb::core
