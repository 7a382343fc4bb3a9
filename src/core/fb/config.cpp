#include "core/fb/config.h"

#include <cmath>
#include <string>

#include "core/env/environment.h"
#include "core/util/error.h"

namespace mofb::core {

const char* encoding_name(ObsEncoding e) {
  switch (e) {
    case ObsEncoding::raw:
      return "raw";
    case ObsEncoding::scaled:
      return "scaled";
    case ObsEncoding::one_hot:
      return "one_hot";
  }
  return "raw";
}

namespace {
constexpr std::size_t kMaxOneHotCells = 1 << 20;
constexpr std::size_t kMaxWidth = 1 << 14;
}  // namespace

std::size_t encoded_dim(const FbArchitecture& arch) {
  if (arch.encoding != ObsEncoding::one_hot) return arch.obs_dim;
  std::size_t cells = 1;
  for (std::size_t i = 0; i < arch.obs_dim; ++i) {
    cells *= static_cast<std::size_t>(arch.obs_high[i] - arch.obs_low[i] + 1);
  }
  return cells;
}

void validate_spaces(std::size_t obs_dim, std::size_t num_actions) {
  require(obs_dim >= 1, ErrorKind::invalid_argument, "obs_dim must be >= 1");
  // The networks' input width is an int in the MLP code; far below that, 2^20 inputs already
  // mean gigabytes of weights.
  constexpr std::size_t kMaxObsDim = std::size_t{1} << 20;
  require(obs_dim <= kMaxObsDim, ErrorKind::out_of_range,
          "obs_dim is " + std::to_string(obs_dim) + ", above the limit 2^20");
  require(num_actions >= 1, ErrorKind::invalid_argument, "num_actions must be >= 1");
  require(num_actions <= 4096, ErrorKind::out_of_range, "num_actions must be in [1, 4096]");
}

void require_discrete_actions(const EnvSpec& spec) {
  require(!spec.continuous_actions(), ErrorKind::not_supported, [&] {
    return "environment '" + spec.name + "' has continuous actions (action_dim " +
           std::to_string(spec.action_dim) +
           "), and the Forward-Backward agent of this version chooses among discrete actions";
  });
}

void check_env_fits(const FbArchitecture& arch, const EnvSpec& spec) {
  require_discrete_actions(spec);
  require(spec.obs_dim == arch.obs_dim && spec.num_actions == arch.num_actions,
          ErrorKind::invalid_argument, [&] {
            return "environment '" + spec.name + "' has obs_dim " + std::to_string(spec.obs_dim) +
                   " and " + std::to_string(spec.num_actions) + " actions; the agent expects " +
                   std::to_string(arch.obs_dim) + " and " + std::to_string(arch.num_actions);
          });
}

void validate(const FbArchitecture& arch) {
  validate_spaces(arch.obs_dim, arch.num_actions);
  require(arch.z_dim >= 1 && arch.z_dim <= 4096, ErrorKind::out_of_range,
          "z_dim must be in [1, 4096]");
  require(arch.f_hidden >= 1 && arch.f_hidden <= kMaxWidth, ErrorKind::out_of_range,
          "f_hidden must be in [1, " + std::to_string(kMaxWidth) + "]");
  require(arch.b_hidden >= 1 && arch.b_hidden <= kMaxWidth, ErrorKind::out_of_range,
          "b_hidden must be in [1, " + std::to_string(kMaxWidth) + "]");
  if (arch.encoding == ObsEncoding::raw) return;
  require(arch.obs_low.size() == arch.obs_dim && arch.obs_high.size() == arch.obs_dim,
          ErrorKind::invalid_argument,
          "the scaled and one-hot encodings need the environment's observation bounds");
  std::size_t cells = 1;
  for (std::size_t i = 0; i < arch.obs_dim; ++i) {
    const double lo = arch.obs_low[i], hi = arch.obs_high[i];
    require(std::isfinite(lo) && std::isfinite(hi) && hi > lo, ErrorKind::invalid_argument,
            "observation bounds of coordinate " + std::to_string(i) +
                " must be finite with high > low for this encoding");
    if (arch.encoding == ObsEncoding::one_hot) {
      require(lo == std::floor(lo) && hi == std::floor(hi), ErrorKind::invalid_argument,
              "the one-hot encoding needs integer observation bounds");
      // Compared as doubles first: converting a span beyond size_t's range would be undefined.
      const double span = hi - lo + 1;
      require(static_cast<double>(cells) * span <= static_cast<double>(kMaxOneHotCells),
              ErrorKind::out_of_range, "the one-hot encoding would have more than 2^20 cells");
      cells *= static_cast<std::size_t>(span);
    }
  }
}

void validate(const FbHyperparameters& hp) {
  require(hp.batch_size >= 2, ErrorKind::out_of_range, "batch_size must be >= 2");
  require(hp.update_every >= 1, ErrorKind::out_of_range, "update_every must be >= 1");
  require(hp.z_resample_every >= 1, ErrorKind::out_of_range, "z_resample_every must be >= 1");
}

}  // namespace mofb::core
