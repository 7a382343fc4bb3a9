#include "core/fb/hyperparameters.h"

#include <cmath>
#include <string>

#include "core/util/error.h"

namespace mofb::core {
namespace {

using H = FbHyperparameters;
using Field = HyperparameterField<H>;

// The real-valued fields.
double H::*real_field(const std::string& name) {
  if (name == "learning_rate_f") return &H::learning_rate_f;
  if (name == "learning_rate_b") return &H::learning_rate_b;
  if (name == "gamma") return &H::gamma;
  if (name == "tau") return &H::tau;
  if (name == "ortho_coef") return &H::ortho_coef;
  if (name == "mix_ratio") return &H::mix_ratio;
  if (name == "boltzmann_temperature") return &H::boltzmann_temperature;
  if (name == "q_loss_coef") return &H::q_loss_coef;
  if (name == "epsilon") return &H::epsilon;
  if (name == "collection_goal_ratio") return &H::collection_goal_ratio;
  if (name == "collection_goal_rarity") return &H::collection_goal_rarity;
  if (name == "hindsight_ratio") return &H::hindsight_ratio;
  if (name == "restart_ratio") return &H::restart_ratio;
  if (name == "gamma_final") return &H::gamma_final;
  if (name == "replay_balance") return &H::replay_balance;
  return nullptr;
}

// The sizes.
std::size_t H::*size_field(const std::string& name) {
  if (name == "collection_disagreement") return &H::collection_disagreement;
  if (name == "multistep") return &H::multistep;
  if (name == "batch_size") return &H::batch_size;
  if (name == "replay_capacity") return &H::replay_capacity;
  if (name == "collection_envs") return &H::collection_envs;
  return nullptr;
}

// The counts (of steps or updates).
std::uint64_t H::*count_field(const std::string& name) {
  if (name == "gamma_anneal_updates") return &H::gamma_anneal_updates;
  if (name == "update_repeats") return &H::update_repeats;
  if (name == "random_steps") return &H::random_steps;
  if (name == "update_every") return &H::update_every;
  if (name == "z_resample_every") return &H::z_resample_every;
  if (name == "learning_rate_half_life") return &H::learning_rate_half_life;
  return nullptr;
}

// The flags.
bool H::*flag_field(const std::string& name) {
  if (name == "absorbing_terminals") return &H::absorbing_terminals;
  if (name == "double_target") return &H::double_target;
  if (name == "multistep_cut") return &H::multistep_cut;
  if (name == "bf16_products") return &H::bf16_products;
  return nullptr;
}

// The field called `name`; none is set for an unknown name.
Field field_of(const std::string& name) {
  Field f;
  f.real = real_field(name);
  f.size = size_field(name);
  f.count = count_field(name);
  f.flag = flag_field(name);
  if (name == "target_reduction_mean") f.reduction = &H::target_reduction;
  return f;
}

// The entries of 1.0, whose indices mofb_agent_param_info() keeps.
std::vector<HyperparameterInfo> entries_of_1_0(const FbHyperparameters& d) {
  return {
      {"learning_rate_f", d.learning_rate_f, 1e-7, 1.0, false,
       "Adam learning rate of the forward network F"},
      {"learning_rate_b", d.learning_rate_b, 1e-7, 1.0, false,
       "Adam learning rate of the backward network B"},
      {"gamma", d.gamma, 0.0, 0.9999, false, "discount factor of the successor measure"},
      {"tau", d.tau, 1e-6, 1.0, false, "Polyak step of the target networks per update"},
      {"ortho_coef", d.ortho_coef, 0.0, 1e3, false, "weight of the orthonormality loss on B"},
      {"mix_ratio", d.mix_ratio, 0.0, 1.0, false,
       "share of training latents z taken from B(next observation)"},
      {"boltzmann_temperature", d.boltzmann_temperature, 0.0, 1e6, false,
       "softmax temperature of the target's next action; 0 = greedy"},
      {"target_reduction_mean", d.target_reduction == TwinReduction::mean ? 1.0 : 0.0, 0.0, 1.0,
       true, "1 = mean of the twin F heads in the target and when acting, 0 = minimum"},
      {"batch_size", static_cast<double>(d.batch_size), 2, 65536, true,
       "transitions per gradient update"},
      {"epsilon", d.epsilon, 0.0, 1.0, false, "epsilon-greedy exploration rate after the warm-up"},
      {"random_steps", static_cast<double>(d.random_steps), 0, 1e12, true,
       "environment steps with uniform random actions before learning starts"},
      {"update_every", static_cast<double>(d.update_every), 1, 1e6, true,
       "environment steps per gradient update"},
      {"z_resample_every", static_cast<double>(d.z_resample_every), 1, 1e12, true,
       "environment steps between latent resamples during collection (also at every episode)"},
      {"collection_goal_ratio", d.collection_goal_ratio, 0.0, 1.0, false,
       "share of collection latents that target a distinct observation seen so far, B(g)"},
      {"replay_balance", d.replay_balance, 0.0, 1.0, false,
       "share of each batch sampled uniformly over distinct next observations (flattens rho)"},
      {"replay_capacity", static_cast<double>(d.replay_capacity), 16, 1e9, true,
       "transitions kept in the replay buffer (oldest dropped first)"},
  };
}

// Since 1.1; appended, so that the indices of mofb_agent_param_info() stay stable.
std::vector<HyperparameterInfo> entries_since_1_1(const FbHyperparameters& d) {
  return {
      {"q_loss_coef", d.q_loss_coef, 0.0, 1e3, false,
       "weight of the auxiliary Q-loss on the implied reward B(s')^T Sigma^+ z (0 = off)"},
      {"absorbing_terminals", d.absorbing_terminals ? 1.0 : 0.0, 0.0, 1.0, true,
       "1 = terminal states absorb in the learned measure (goal latents of terminal goals "
       "resolve)"},
      {"learning_rate_half_life", static_cast<double>(d.learning_rate_half_life), 0, 1e12, true,
       "updates over which the learning rates halve, down to a tenth (0 = constant)"},
      {"double_target", d.double_target ? 1.0 : 0.0, 0.0, 1.0, true,
       "1 = the online networks choose the target's next action, the target networks evaluate it"},
      {"collection_goal_rarity", d.collection_goal_rarity, 0.0, 4.0, false,
       "collection goal latents pick observations with weight visits^-rarity (0 = uniform)"},
      {"collection_envs", static_cast<double>(d.collection_envs), 1, 4096, true,
       "copies of the environment collection steps in lockstep (1 = the environment alone)"},
      {"hindsight_ratio", d.hindsight_ratio, 0.0, 1.0, false,
       "share of training latents that are B of a later state of the row's own episode"},
      {"multistep", static_cast<double>(d.multistep), 1, 64, true,
       "steps of the row's own episode in its target (cut at the first non-greedy action)"},
      {"gamma_anneal_updates", static_cast<double>(d.gamma_anneal_updates), 0, 1e12, true,
       "updates over which gamma moves to gamma_final, linearly in the horizon (0 = constant)"},
      {"gamma_final", d.gamma_final, 0.0, 0.9999, false,
       "the discount gamma_anneal_updates reaches"},
      {"update_repeats", static_cast<double>(d.update_repeats), 1, 1024, true,
       "gradient updates each time one is due (update-to-data ratio = repeats / update_every)"},
      {"multistep_cut", d.multistep_cut ? 1.0 : 0.0, 0.0, 1.0, true,
       "1 = multi-step traces stop at the first non-greedy action, 0 = never (uncorrected)"},
      {"restart_ratio", d.restart_ratio, 0.0, 1.0, false,
       "share of episodes that first replay the path to a rarely entered observation "
       "(deterministic environments)"},
      {"bf16_products", d.bf16_products ? 1.0 : 0.0, 0.0, 1.0, true,
       "1 = the update's matrix products take bfloat16 operands (FP32 accumulation and weights)"},
      {"collection_disagreement", static_cast<double>(d.collection_disagreement), 0, 4096, true,
       "collection latents: keep the one of this many candidates whose twin F heads disagree "
       "most at the current observation (0 or 1 = off)"},
  };
}

}  // namespace

const std::vector<HyperparameterInfo>& hyperparameter_table() {
  static const FbHyperparameters d;
  static const std::vector<HyperparameterInfo> table = [] {
    std::vector<HyperparameterInfo> entries = entries_of_1_0(d);
    const std::vector<HyperparameterInfo> later = entries_since_1_1(d);
    entries.insert(entries.end(), later.begin(), later.end());
    return entries;
  }();
  return table;
}

const HyperparameterInfo& hyperparameter_info(const std::string& name) {
  for (const HyperparameterInfo& info : hyperparameter_table()) {
    if (name == info.name) return info;
  }
  throw Error(ErrorKind::not_found, "unknown hyperparameter '" + name + "'");
}

double get_hyperparameter(const FbHyperparameters& hp, const std::string& name) {
  hyperparameter_info(name);
  return read_field(hp, field_of(name));
}

void check_hyperparameter_value(const HyperparameterInfo& info, double value) {
  const std::string name = info.name;
  require(std::isfinite(value), ErrorKind::invalid_argument,
          "hyperparameter '" + name + "' must be finite");
  require(value >= info.min_value && value <= info.max_value, ErrorKind::out_of_range,
          "hyperparameter '" + name + "' = " + std::to_string(value) + " is outside [" +
              std::to_string(info.min_value) + ", " + std::to_string(info.max_value) + "]");
  require(!info.integer || value == std::floor(value), ErrorKind::invalid_argument,
          "hyperparameter '" + name + "' must be a whole number");
}

void set_hyperparameter(FbHyperparameters& hp, const std::string& name, double value) {
  check_hyperparameter_value(hyperparameter_info(name), value);
  write_field(hp, field_of(name), value);
}

}  // namespace mofb::core
