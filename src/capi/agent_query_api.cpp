// The C API of discrete agents' queries (greedy actions, Q-values, B of observations) and of
// the reward latents of either kind. (Continuous agents' own queries: actor_agent_api.cpp.)
#include <cmath>
#include <string>
#include <vector>

#include "capi/agent_handle.h"
#include "capi/marshal.h"

using mofb::capi::checked_product;
using mofb::capi::discrete_agent;
using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::require_arg;
using mofb::capi::require_array;

extern "C" {

mofb_status mofb_agent_act(int32_t* actions_out, size_t count, const mofb_agent* agent,
                           const double* obs, size_t obs_len, const double* z, size_t z_len) {
  return guarded(__func__, [&] {
    const auto& a = discrete_agent(agent, "mofb_agent_act_continuous");
    if (count == 0) fail(MOFB_ERANGE, "count is 0");
    require_arg(actions_out, "actions_out");
    require_array(obs, obs_len, checked_product(count, a.architecture().obs_dim, "obs_len"), "obs",
                  "obs_len");
    require_array(z, z_len, checked_product(count, a.z_dim(), "z_len"), "z", "z_len");
    a.check_observations(obs, count, "obs");
    a.check_latents(z, count, "z");
    std::vector<int> actions(count);
    a.greedy_actions(obs, z, count, actions.data());
    for (std::size_t i = 0; i < count; ++i) actions_out[i] = actions[i];
    return MOFB_OK;
  });
}

mofb_status mofb_agent_q_values(double* q_out, size_t q_len, const mofb_agent* agent,
                                const double* obs, size_t obs_len, const double* z, size_t z_len,
                                size_t count) {
  return guarded(__func__, [&] {
    const auto& a = discrete_agent(agent, "mofb_agent_q_values_continuous");
    if (count == 0) fail(MOFB_ERANGE, "count is 0");
    require_array(q_out, q_len, checked_product(count, a.architecture().num_actions, "q_len"),
                  "q_out", "q_len");
    require_array(obs, obs_len, checked_product(count, a.architecture().obs_dim, "obs_len"), "obs",
                  "obs_len");
    require_array(z, z_len, checked_product(count, a.z_dim(), "z_len"), "z", "z_len");
    a.check_observations(obs, count, "obs");
    a.check_latents(z, count, "z");
    a.q_values(obs, z, count, q_out);
    return MOFB_OK;
  });
}

mofb_status mofb_agent_embed(double* z_out, size_t z_len, const mofb_agent* agent,
                             const double* obs, size_t obs_len, size_t count) {
  return guarded(__func__, [&] {
    const auto& a = discrete_agent(agent, "mofb_agent_embed_outcomes");
    if (count == 0) fail(MOFB_ERANGE, "count is 0");
    require_array(z_out, z_len, checked_product(count, a.z_dim(), "z_len"), "z_out", "z_len");
    require_array(obs, obs_len, checked_product(count, a.architecture().obs_dim, "obs_len"), "obs",
                  "obs_len");
    a.check_observations(obs, count, "obs");
    a.embed(obs, count, z_out);
    return MOFB_OK;
  });
}

mofb_status mofb_agent_reward_latent(double* z_out, size_t z_len, const mofb_agent* agent,
                                     const double* weights, size_t num_weights) {
  return guarded(__func__, [&] {
    mofb::capi::visit_agent(agent, [&](const auto& a) {
      require_array(z_out, z_len, a.z_dim(), "z_out", "z_len");
      // The weights' length is the agent's reward_dim; 0 (a reward-free agent) is the core's
      // state error, so an empty weights array is passed through for it to report.
      const std::size_t reward_dim = a.buffer().reward_dim();
      if (reward_dim != 0)
        require_array(weights, num_weights, reward_dim, "weights", "num_weights");
      a.reward_latent_for_weights(weights, z_out);
    });
    return MOFB_OK;
  });
}

mofb_status mofb_agent_reward_latent_fn(double* z_out, size_t z_len, const mofb_agent* agent,
                                        mofb_reward_fn reward, void* user_data) {
  return guarded(__func__, [&] {
    mofb::capi::visit_agent(agent, [&](const auto& a) {
      require_array(z_out, z_len, a.z_dim(), "z_out", "z_len");
      if (reward == nullptr) fail(MOFB_EINVAL, "reward is NULL");
      const std::size_t d = a.architecture().obs_dim;
      std::vector<double> rewards(a.buffer().size());
      for (std::size_t i = 0; i < rewards.size(); ++i) {
        const std::uint64_t errors_before = mofb::capi::error_count();
        const int code = reward(&rewards[i], a.buffer().next_obs(i), d, user_data);
        if (code != 0) {
          fail(MOFB_ECALLBACK, "reward callback failed with code " + std::to_string(code) +
                                   " on transition " + std::to_string(i) +
                                   mofb::capi::callback_message(errors_before));
        }
        if (!std::isfinite(rewards[i])) {
          fail(MOFB_ECALLBACK,
               "reward callback returned a non-finite reward on transition " + std::to_string(i));
        }
      }
      a.reward_latent(rewards.data(), z_out);
    });
    return MOFB_OK;
  });
}

}  // extern "C"
