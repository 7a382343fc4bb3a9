#include "core/actor/actor_hyperparameters.h"

#include "core/util/error.h"

namespace mofb::core {
namespace {

using Field = HyperparameterField<ActorHyperparameters>;

Field field_of(const std::string& name) {
  using H = ActorHyperparameters;
  Field f;
  if (name == "learning_rate_f")
    f.real = &H::learning_rate_f;
  else if (name == "learning_rate_b")
    f.real = &H::learning_rate_b;
  else if (name == "learning_rate_actor")
    f.real = &H::learning_rate_actor;
  else if (name == "gamma")
    f.real = &H::gamma;
  else if (name == "tau")
    f.real = &H::tau;
  else if (name == "ortho_coef")
    f.real = &H::ortho_coef;
  else if (name == "mix_ratio")
    f.real = &H::mix_ratio;
  else if (name == "policy_noise")
    f.real = &H::policy_noise;
  else if (name == "noise_clip")
    f.real = &H::noise_clip;
  else if (name == "exploration_noise")
    f.real = &H::exploration_noise;
  else if (name == "target_reduction_mean")
    f.reduction = &H::target_reduction;
  else if (name == "batch_size")
    f.size = &H::batch_size;
  else if (name == "replay_capacity")
    f.size = &H::replay_capacity;
  else if (name == "random_steps")
    f.count = &H::random_steps;
  else if (name == "update_every")
    f.count = &H::update_every;
  else if (name == "z_resample_every")
    f.count = &H::z_resample_every;
  else if (name == "collection_goal_ratio")
    f.real = &H::collection_goal_ratio;
  else if (name == "collection_goal_candidates")
    f.size = &H::collection_goal_candidates;
  return f;
}

}  // namespace

const std::vector<HyperparameterInfo>& actor_hyperparameter_table() {
  static const ActorHyperparameters d;
  static const std::vector<HyperparameterInfo> table = {
      {"learning_rate_f", d.learning_rate_f, 1e-7, 1.0, false,
       "Adam learning rate of the forward network F"},
      {"learning_rate_b", d.learning_rate_b, 1e-7, 1.0, false,
       "Adam learning rate of the backward network B"},
      {"learning_rate_actor", d.learning_rate_actor, 1e-7, 1.0, false,
       "Adam learning rate of the actor pi(s, z)"},
      {"gamma", d.gamma, 0.0, 0.9999, false, "discount factor of the successor measure"},
      {"tau", d.tau, 1e-6, 1.0, false, "Polyak step of F's and B's target networks per update"},
      {"ortho_coef", d.ortho_coef, 0.0, 1e3, false, "weight of the orthonormality loss on B"},
      {"mix_ratio", d.mix_ratio, 0.0, 1.0, false,
       "share of training latents z taken from B of another row's outcome"},
      {"policy_noise", d.policy_noise, 0.0, 10.0, false,
       "standard deviation of the target's next-action noise (TD3 smoothing, [-1, 1] units)"},
      {"noise_clip", d.noise_clip, 0.0, 10.0, false,
       "the target's next-action noise is clipped to +-noise_clip"},
      {"exploration_noise", d.exploration_noise, 0.0, 10.0, false,
       "standard deviation of the collection's action noise ([-1, 1] units)"},
      {"target_reduction_mean", d.target_reduction == TwinReduction::mean ? 1.0 : 0.0, 0.0, 1.0,
       true, "1 = mean of the twin F heads in the target and the actor's loss, 0 = minimum"},
      {"batch_size", static_cast<double>(d.batch_size), 2, 65536, true,
       "transitions per gradient update"},
      {"replay_capacity", static_cast<double>(d.replay_capacity), 16, 1e9, true,
       "transitions kept in the replay buffer (oldest dropped first)"},
      {"random_steps", static_cast<double>(d.random_steps), 0, 1e12, true,
       "environment steps with uniform random actions before the actor collects"},
      {"update_every", static_cast<double>(d.update_every), 1, 1e6, true,
       "environment steps per gradient update"},
      {"z_resample_every", static_cast<double>(d.z_resample_every), 1, 1e12, true,
       "environment steps between latent resamples during collection (also at every episode)"},
      {"collection_goal_ratio", d.collection_goal_ratio, 0.0, 1.0, false,
       "share of collection latents that are B(x') of a rarely seen stored outcome (0 = off)"},
      {"collection_goal_candidates", static_cast<double>(d.collection_goal_candidates), 1, 65536,
       true, "stored outcomes drawn per goal-seeking collection latent, the rarest-in-B kept"},
  };
  return table;
}

const HyperparameterInfo& actor_hyperparameter_info(const std::string& name) {
  for (const HyperparameterInfo& info : actor_hyperparameter_table()) {
    if (name == info.name) return info;
  }
  throw Error(ErrorKind::not_found,
              "unknown hyperparameter '" + name + "' of an agent with continuous actions");
}

double get_actor_hyperparameter(const ActorHyperparameters& hp, const std::string& name) {
  actor_hyperparameter_info(name);
  return read_field(hp, field_of(name));
}

void set_actor_hyperparameter(ActorHyperparameters& hp, const std::string& name, double value) {
  check_hyperparameter_value(actor_hyperparameter_info(name), value);
  write_field(hp, field_of(name), value);
}

}  // namespace mofb::core
