#include "core/actor/actor_config.h"

#include <cmath>
#include <string>

#include "core/env/environment.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

constexpr std::size_t kMaxWidth = 1 << 14;
constexpr std::size_t kMaxActionDim = 4096;

void require_width(std::size_t value, const char* name) {
  require(value >= 1 && value <= kMaxWidth, ErrorKind::out_of_range, [&] {
    return std::string(name) + " must be in [1, " + std::to_string(kMaxWidth) + "], not " +
           std::to_string(value);
  });
}

void require_fraction(double value, const char* name) {
  require(std::isfinite(value) && value >= 0 && value <= 1, ErrorKind::out_of_range,
          [&] { return std::string(name) + " must be in [0, 1]"; });
}

void require_rate(double value, const char* name) {
  require(std::isfinite(value) && value > 0 && value <= 1, ErrorKind::out_of_range,
          [&] { return std::string(name) + " must be in (0, 1]"; });
}

}  // namespace

void validate(const ActorArchitecture& arch) {
  validate_spaces(arch.obs_dim, 1);
  require(arch.action_dim >= 1 && arch.action_dim <= kMaxActionDim, ErrorKind::out_of_range,
          "action_dim must be in [1, 4096]");
  require(arch.action_low.size() == arch.action_dim && arch.action_high.size() == arch.action_dim,
          ErrorKind::out_of_range, "action_low and action_high must have action_dim values");
  for (std::size_t j = 0; j < arch.action_dim; ++j) {
    require(std::isfinite(arch.action_low[j]) && std::isfinite(arch.action_high[j]) &&
                arch.action_low[j] < arch.action_high[j],
            ErrorKind::invalid_argument, [&] {
              return "action bounds [" + std::to_string(arch.action_low[j]) + ", " +
                     std::to_string(arch.action_high[j]) + "] of coordinate " + std::to_string(j) +
                     " must be finite with low < high";
            });
  }
  require(arch.feature_dim <= kMaxActionDim, ErrorKind::out_of_range,
          "feature_dim must be at most 4096");
  require(arch.z_dim >= 1 && arch.z_dim <= 4096, ErrorKind::out_of_range,
          "z_dim must be in [1, 4096]");
  require_width(arch.f_hidden, "f_hidden");
  require_width(arch.b_hidden, "b_hidden");
  require_width(arch.actor_hidden, "actor_hidden");
}

void validate(const ActorHyperparameters& hp) {
  require_rate(hp.learning_rate_f, "learning_rate_f");
  require_rate(hp.learning_rate_b, "learning_rate_b");
  require_rate(hp.learning_rate_actor, "learning_rate_actor");
  require(std::isfinite(hp.gamma) && hp.gamma >= 0 && hp.gamma < 1, ErrorKind::out_of_range,
          "gamma must be in [0, 1)");
  require_rate(hp.tau, "tau");
  require(std::isfinite(hp.ortho_coef) && hp.ortho_coef >= 0, ErrorKind::out_of_range,
          "ortho_coef must be >= 0");
  require_fraction(hp.mix_ratio, "mix_ratio");
  require(std::isfinite(hp.policy_noise) && hp.policy_noise >= 0, ErrorKind::out_of_range,
          "policy_noise must be >= 0");
  require(std::isfinite(hp.noise_clip) && hp.noise_clip >= 0, ErrorKind::out_of_range,
          "noise_clip must be >= 0");
  require(std::isfinite(hp.exploration_noise) && hp.exploration_noise >= 0, ErrorKind::out_of_range,
          "exploration_noise must be >= 0");
  require(hp.batch_size >= 2 && hp.batch_size <= 65536, ErrorKind::out_of_range,
          "batch_size must be in [2, 65536]");
  require(hp.replay_capacity >= 16, ErrorKind::out_of_range, "replay_capacity must be >= 16");
  require(hp.update_every >= 1, ErrorKind::out_of_range, "update_every must be >= 1");
  require(hp.z_resample_every >= 1, ErrorKind::out_of_range, "z_resample_every must be >= 1");
  require_fraction(hp.collection_goal_ratio, "collection_goal_ratio");
  require(hp.collection_goal_candidates >= 1 && hp.collection_goal_candidates <= 65536,
          ErrorKind::out_of_range, "collection_goal_candidates must be in [1, 65536]");
}

ActorArchitecture actor_architecture_for(const EnvSpec& spec, std::uint64_t seed) {
  require(spec.continuous_actions(), ErrorKind::not_supported, [&] {
    return "environment '" + spec.name + "' has " + std::to_string(spec.num_actions) +
           " discrete actions; the agent with an actor needs continuous ones";
  });
  ActorArchitecture arch;
  arch.obs_dim = spec.obs_dim;
  arch.action_dim = spec.action_dim;
  arch.action_low = spec.action_low;
  arch.action_high = spec.action_high;
  arch.feature_dim = spec.feature_dim;
  arch.seed = seed;
  return arch;
}

void check_env_fits(const ActorArchitecture& arch, const EnvSpec& spec) {
  require(spec.continuous_actions(), ErrorKind::not_supported, [&] {
    return "environment '" + spec.name + "' has discrete actions; this agent acts continuously";
  });
  const bool fits = spec.obs_dim == arch.obs_dim && spec.action_dim == arch.action_dim &&
                    spec.feature_dim == arch.feature_dim && spec.action_low == arch.action_low &&
                    spec.action_high == arch.action_high;
  require(fits, ErrorKind::invalid_argument, [&] {
    return "environment '" + spec.name + "' has obs_dim " + std::to_string(spec.obs_dim) +
           ", action_dim " + std::to_string(spec.action_dim) + " and " +
           std::to_string(spec.feature_dim) +
           " features (or other action bounds); the agent expects " + std::to_string(arch.obs_dim) +
           ", " + std::to_string(arch.action_dim) + " and " + std::to_string(arch.feature_dim);
  });
}

FbArchitecture fb_part(const ActorArchitecture& arch) {
  FbArchitecture fb;
  fb.encoding = ObsEncoding::raw;
  fb.obs_dim = f_input_dim(arch);
  fb.num_actions = 1;
  fb.z_dim = arch.z_dim;
  fb.f_hidden = arch.f_hidden;
  fb.b_hidden = arch.b_hidden;
  fb.seed = arch.seed;
  return fb;
}

}  // namespace mofb::core
