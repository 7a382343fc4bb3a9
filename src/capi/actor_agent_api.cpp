// The C API of continuous agents' own queries: actions, Q-values and B of transition outcomes.
// (Creation, training, checkpoints and reward latents serve both kinds: the agent_*api.cpp files.)
#include <string>

#include "capi/agent_handle.h"
#include "capi/marshal.h"

using mofb::capi::checked_product;
using mofb::capi::continuous_agent;
using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::require_arg;
using mofb::capi::require_array;
using mofb::capi::require_finite;

namespace {

// Every action of `count` rows is finite (MOFB_EINVAL) and inside the agent's box (MOFB_ERANGE),
// naming its index in `name`.
void require_actions_in_box(const mofb::core::ActorFbAgent& agent, const double* actions,
                            std::size_t count, const char* name) {
  const auto& arch = agent.architecture();
  require_finite(actions, count * arch.action_dim, name);
  for (std::size_t i = 0; i < count * arch.action_dim; ++i) {
    const std::size_t j = i % arch.action_dim;
    if (actions[i] < arch.action_low[j] || actions[i] > arch.action_high[j]) {
      fail(MOFB_ERANGE, std::string(name) + "[" + std::to_string(i) +
                            "] = " + std::to_string(actions[i]) + " is outside [" +
                            std::to_string(arch.action_low[j]) + ", " +
                            std::to_string(arch.action_high[j]) + "]");
    }
  }
}

}  // namespace

extern "C" {

mofb_status mofb_agent_act_continuous(double* actions_out, size_t actions_len,
                                      const mofb_agent* agent, const double* obs, size_t obs_len,
                                      const double* z, size_t z_len, size_t count) {
  return guarded(__func__, [&] {
    const auto& a = continuous_agent(agent, "mofb_agent_act");
    if (count == 0) fail(MOFB_ERANGE, "count is 0");
    const auto& arch = a.architecture();
    require_array(actions_out, actions_len, checked_product(count, arch.action_dim, "actions_len"),
                  "actions_out", "actions_len");
    require_array(obs, obs_len, checked_product(count, arch.obs_dim, "obs_len"), "obs", "obs_len");
    require_array(z, z_len, checked_product(count, arch.z_dim, "z_len"), "z", "z_len");
    require_finite(obs, obs_len, "obs");
    require_finite(z, z_len, "z");
    a.act(obs, z, count, actions_out);
    return MOFB_OK;
  });
}

mofb_status mofb_agent_q_values_continuous(double* q_out, size_t count, const mofb_agent* agent,
                                           const double* obs, size_t obs_len, const double* actions,
                                           size_t actions_len, const double* z, size_t z_len) {
  return guarded(__func__, [&] {
    const auto& a = continuous_agent(agent, "mofb_agent_q_values");
    if (count == 0) fail(MOFB_ERANGE, "count is 0");
    require_arg(q_out, "q_out");
    const auto& arch = a.architecture();
    require_array(obs, obs_len, checked_product(count, arch.obs_dim, "obs_len"), "obs", "obs_len");
    require_array(actions, actions_len, checked_product(count, arch.action_dim, "actions_len"),
                  "actions", "actions_len");
    require_array(z, z_len, checked_product(count, arch.z_dim, "z_len"), "z", "z_len");
    require_finite(obs, obs_len, "obs");
    require_finite(z, z_len, "z");
    require_actions_in_box(a, actions, count, "actions");
    a.q_values(obs, actions, z, count, q_out);
    return MOFB_OK;
  });
}

mofb_status mofb_agent_embed_outcomes(double* z_out, size_t z_len, const mofb_agent* agent,
                                      const double* next_obs, size_t next_obs_len,
                                      const double* actions, size_t actions_len,
                                      const double* features, size_t features_len, size_t count) {
  return guarded(__func__, [&] {
    const auto& a = continuous_agent(agent, "mofb_agent_embed");
    if (count == 0) fail(MOFB_ERANGE, "count is 0");
    const auto& arch = a.architecture();
    require_array(z_out, z_len, checked_product(count, arch.z_dim, "z_len"), "z_out", "z_len");
    require_array(next_obs, next_obs_len, checked_product(count, arch.obs_dim, "next_obs_len"),
                  "next_obs", "next_obs_len");
    require_array(actions, actions_len, checked_product(count, arch.action_dim, "actions_len"),
                  "actions", "actions_len");
    require_array(features, features_len, checked_product(count, arch.feature_dim, "features_len"),
                  "features", "features_len");
    require_finite(next_obs, next_obs_len, "next_obs");
    require_finite(features, features_len, "features");
    require_actions_in_box(a, actions, count, "actions");
    a.embed(next_obs, actions, arch.feature_dim == 0 ? nullptr : features, count, z_out);
    return MOFB_OK;
  });
}

}  // extern "C"
