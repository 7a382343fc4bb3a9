// The FB architecture of an environment's spaces for the core tests: observation and action
// sizes and bounds from its spec, the given latent size and hidden widths (F and B alike).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/env/environment.h"
#include "core/fb/config.h"

namespace mofb::core {

inline FbArchitecture architecture_for(const Environment& env, std::size_t z_dim, std::size_t width,
                                       std::uint64_t seed = 0) {
  FbArchitecture arch;
  arch.obs_dim = env.spec().obs_dim;
  arch.num_actions = env.spec().num_actions;
  arch.obs_low = env.spec().obs_low;
  arch.obs_high = env.spec().obs_high;
  arch.z_dim = z_dim;
  arch.f_hidden = arch.b_hidden = width;
  arch.seed = seed;
  return arch;
}

}  // namespace mofb::core
