// A Forward-Backward agent for continuous actions: F(s, a, z), B(x') over the transition
// outcome x' = (s', a, features), and an actor pi(s, z) trained to maximise
// reduce_k F_k(s, pi(s, z), z)^T z (docs/fb-training.md, "Continuous actions").
//
// One update: a batch of stored transitions (uniform), training latents (uniform on the sphere
// of radius sqrt(d), mix_ratio of them B(x') of another row's outcome), the FB loss of
// fb_loss.h with one output block, its target taken at TD3's smoothed next action
// pi(s', z) + clipped noise by the Polyak-averaged F and B; Adam on F and B; then the actor's
// loss through the updated F (actor_networks.h) and Adam on the actor.
//
// Determinism: as FbAgent, every draw comes from a RandomStream keyed by the architecture's
// seed (initialisation, replay rows, latents and target noise per update index, one
// collection stream), the products split rows in fixed blocks, and the result is the same
// bits for any thread count.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/actor/actor_config.h"
#include "core/actor/actor_networks.h"
#include "core/actor/running_normalizer.h"
#include "core/actor/transition_store.h"
#include "core/env/environment.h"
#include "core/fb/fb_loss.h"
#include "core/fb/train_progress.h"
#include "core/nn/mlp.h"
#include "core/util/random.h"

namespace mofb::core {

struct ActorUpdateTerms {
  FbLossTerms fb;
  double actor = 0;  // - mean reduce_k Q_k(s, pi(s, z), z)
};

class ActorFbAgent {
 public:
  ActorFbAgent(const ActorArchitecture& arch, const ActorHyperparameters& hp,
               std::size_t reward_dim);

  const ActorArchitecture& architecture() const { return arch_; }
  ActorHyperparameters& hyperparameters() { return hp_; }
  const ActorHyperparameters& hyperparameters() const { return hp_; }
  // Sets one hyperparameter by name (actor_hyperparameters.h): an unknown name or a value out of
  // its range throws Error naming it and changes nothing; replay_capacity cannot change once
  // the buffer holds transitions (Error bad_state).
  void set_param(const std::string& name, double value);
  // Appends a stored transition as collection would (for checkpoints): the normalisers are
  // restored separately, so they do not see it.
  void restore_transition(const double* obs, const double* action, const double* next_obs,
                          const double* features, const double* reward, bool terminal) {
    buffer_.add(obs, action, next_obs, features, reward, terminal);
  }
  std::size_t z_dim() const { return arch_.z_dim; }
  std::size_t reward_dim() const { return reward_dim_; }
  const TransitionStore& buffer() const { return buffer_; }
  std::uint64_t env_steps() const { return env_steps_; }
  std::uint64_t updates() const { return updates_; }
  std::uint64_t episodes() const { return episodes_; }
  // The latent collection currently follows (z_dim values; empty before the first episode).
  const std::vector<double>& collection_latent() const { return collection_z_; }
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }
  int threads() const { return threads_; }

  // Collects `steps` environment steps: uniform random actions for the first random_steps,
  // then pi(s, z) plus Gaussian exploration noise, z drawn on the sphere at every episode and
  // every z_resample_every steps; one update every update_every steps once the buffer holds a
  // batch. Resumes the running episode of the previous call on the same environment.
  // Error not_supported for a discrete environment, invalid_argument for other spaces.
  void train_online(Environment& env, std::uint64_t steps, const ProgressFn& progress,
                    std::uint64_t report_every);
  // `updates` gradient updates on the buffer (Error bad_state when it holds less than a batch).
  void train_offline(std::uint64_t updates, const ProgressFn& progress, std::uint64_t report_every);
  ActorUpdateTerms update();

  // --- Frozen-policy queries (const, thread-safe with a workspace per caller) ---
  struct QueryWorkspace {
    Mat<float> obs, latents, obs_action, outcome;
    ActorCache<float> actor;
    FbQueryCache<float> f;
    Eigen::VectorXf q;
  };
  // The policy's mean action pi(s, z) in the environment's units, count rows of action_dim.
  void act(const double* obs, const double* z, std::size_t count, double* actions) const;
  void act(const double* obs, const double* z, std::size_t count, double* actions,
           QueryWorkspace& work) const;
  // reduce_k F_k(s, a, z)^T z for count (observation, action in the environment's units,
  // latent) triples.
  void q_values(const double* obs, const double* actions, const double* z, std::size_t count,
                double* q) const;
  // B(x') rescaled to norm sqrt(d) for count outcomes: next observations, actions (the
  // environment's units) and features (may be null when feature_dim is 0).
  void embed(const double* next_obs, const double* actions, const double* features,
             std::size_t count, double* z_out) const;
  // z_r = sqrt(d) normalise(mean_i (w . r_i) B(x'_i)) over the buffer's transitions
  // (reward_dim() finite weights, not all zero). Error bad_state for an empty buffer or a
  // weighted reward that is zero on every transition.
  void reward_latent_for_weights(const double* weights, double* z_out) const;
  // The same for any reward: rewards[i] is the reward of stored transition i (buffer().size()
  // finite values).
  void reward_latent(const double* rewards, double* z_out) const;

  // Parameters and state, for checkpoints.
  ActorFbNetworks<float>& online() { return online_; }
  const ActorFbNetworks<float>& online() const { return online_; }
  FbNetworks<float>& target() { return target_; }
  const RunningNormalizer& obs_normalizer() const { return obs_norm_; }
  const RunningNormalizer& feature_normalizer() const { return feature_norm_; }
  RunningNormalizer& obs_normalizer() { return obs_norm_; }
  RunningNormalizer& feature_normalizer() { return feature_norm_; }
  void set_counters(std::uint64_t env_steps, std::uint64_t updates, std::uint64_t episodes);
  const std::string& environment_name() const { return environment_name_; }
  const std::vector<std::string>& objective_names() const { return objective_names_; }
  void set_environment_info(std::string name, std::vector<std::string> objective_names);

  // Actions between the environment's box and the networks' [-1, 1] (per coordinate).
  double to_unit(double action, std::size_t j) const;
  double from_unit(double unit, std::size_t j) const;

 private:
  // update()'s parts (actor_update.cpp).
  void sample_batch();
  void sample_latents();
  void smoothed_next_actions();
  void step_optimizers(ActorUpdateTerms& terms);
  // Row i of `out` (from column `first`) <- the outcome x' of stored transition `slot`.
  void encode_outcome(const double* next_obs, const double* action, const double* features,
                      Mat<float>& out, Eigen::Index row) const;
  // Collection (actor_collection.cpp).
  void start_episode(Environment& env);
  void collection_action(double* action);
  void draw_collection_latent();
  // collection_z_ <- B(x') of a stored outcome isolated in B's space (collection_goal_ratio).
  void draw_goal_latent();

  ActorArchitecture arch_;
  ActorHyperparameters hp_;
  std::size_t reward_dim_;
  ActorFbNetworks<float> online_;
  FbNetworks<float> target_;
  std::array<nn::Adam<float>, 5> optimizers_;  // trunk, head 0, head 1, B, actor
  RunningNormalizer obs_norm_, feature_norm_;
  TransitionStore buffer_;
  FbLoss<float> loss_;
  FbGradients<float> grads_;
  ActorLoss<float> actor_loss_;
  std::vector<float> actor_grad_;
  FbBatch<float> batch_;
  Mat<float> batch_obs_, batch_next_obs_;  // normalised s and s' of the batch rows
  std::vector<std::size_t> batch_slots_;
  Mat<float> mixed_outcomes_, mixed_latents_;
  std::vector<Eigen::Index> mixed_rows_;
  FbQueryCache<float> mixed_cache_;
  ActorCache<float> target_actor_cache_;
  std::uint64_t env_steps_ = 0, updates_ = 0, episodes_ = 0;
  int threads_ = 1;
  std::string environment_name_;
  std::vector<std::string> objective_names_;

  // Collection state (kept between train_online calls).
  RandomStream collection_stream_;
  std::uint64_t collecting_env_serial_ = 0;
  bool episode_running_ = false;
  std::uint64_t latent_steps_ = 0;
  std::vector<double> obs_, next_obs_, action_, features_, reward_, collection_z_;
  std::vector<double> goal_next_obs_, goal_actions_, goal_features_, goal_latents_;
  QueryWorkspace collection_work_;
};

}  // namespace mofb::core
