// Configuration of a Forward-Backward agent for continuous actions (FB with an actor).
//
// The agent learns F(s, a, z), B(x') and a policy pi(s, z) in [-1, 1]^A. B reads the
// transition outcome x' = (s', a, features): the next observation, the action (rescaled to
// [-1, 1]) and the features the environment declares (e.g. the forward velocity, which the
// observation of MO-MuJoCo tasks leaves out). Every objective of those tasks is then a function
// of what B sees, so reward embeddings z(w) = E[(w . r) B(x')] stay linear in the weights
// (docs/fb-training.md, "Continuous actions"). The defaults are [CA]'s fb_ddpg (d 50, tau 0.01,
// policy noise 0.2 clipped at 0.3, the twin heads' minimum) at the widths that fit two cores
// (../shared/research/CONTINUOUS.md, section 5).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/fb/config.h"

namespace mofb::core {

struct EnvSpec;

struct ActorArchitecture {
  std::size_t obs_dim = 0;
  std::size_t action_dim = 0;
  std::vector<double> action_low, action_high;  // action_dim each, finite, low < high
  std::size_t feature_dim = 0;                  // the environment's declared outcome features
  std::size_t z_dim = 50;
  std::size_t f_hidden = 256;
  std::size_t b_hidden = 256;
  std::size_t actor_hidden = 256;
  std::uint64_t seed = 0;
};

struct ActorHyperparameters {
  double learning_rate_f = 1e-4;
  double learning_rate_b = 1e-4;
  double learning_rate_actor = 1e-4;
  double gamma = 0.98;
  double tau = 0.01;  // Polyak step of F's and B's targets (there is no actor target, as [CA])
  double ortho_coef = 1.0;
  double mix_ratio = 0.5;  // share of training latents taken from B of another row's outcome
  // TD3's target policy smoothing: the target's next action is pi(s', z) + clip(N(0, noise^2),
  // -clip, clip), clamped to [-1, 1].
  double policy_noise = 0.2;
  double noise_clip = 0.3;
  TwinReduction target_reduction = TwinReduction::min;
  std::size_t batch_size = 256;
  std::size_t replay_capacity = 1000000;
  // Online collection: uniform random actions first, then pi(s, z) + N(0, exploration_noise^2)
  // (in [-1, 1] units, clamped), z drawn on the sphere at every episode and every
  // z_resample_every steps; one update every update_every steps once the buffer holds a batch.
  double exploration_noise = 0.2;
  std::uint64_t random_steps = 4000;
  std::uint64_t update_every = 2;
  std::uint64_t z_resample_every = 300;
  // Goal-seeking collection (reward-free): at each latent draw after random_steps, with this
  // probability z is B(x') of a stored outcome instead of a point of the sphere. The outcome
  // is the one of collection_goal_candidates uniformly drawn stored ones whose embedding lies
  // closest to a uniformly random direction: an embedding is chosen with the probability of its
  // cell on the sphere, so isolated outcomes (rare in the buffer) are sought more often than
  // crowded ones. 0 turns it off and leaves collection as it was.
  double collection_goal_ratio = 0.0;
  std::size_t collection_goal_candidates = 256;
};

// Throws Error (invalid_argument / out_of_range) naming the first bad field.
void validate(const ActorArchitecture& arch);
void validate(const ActorHyperparameters& hp);

// The architecture's spaces from a continuous environment's spec (Error not_supported for a
// discrete one); the widths and z_dim keep their defaults.
ActorArchitecture actor_architecture_for(const EnvSpec& spec, std::uint64_t seed);
// The environment has the architecture's spaces (Error invalid_argument naming both sides).
void check_env_fits(const ActorArchitecture& arch, const EnvSpec& spec);

// The FbArchitecture of the agent's F and B (one output block: F's input carries the action).
FbArchitecture fb_part(const ActorArchitecture& arch);
// Widths of the network inputs: F and the actor read [s, a] and s; B reads x' = (s', a, f).
inline std::size_t f_input_dim(const ActorArchitecture& arch) {
  return arch.obs_dim + arch.action_dim;
}
inline std::size_t outcome_dim(const ActorArchitecture& arch) {
  return arch.obs_dim + arch.action_dim + arch.feature_dim;
}

}  // namespace mofb::core
