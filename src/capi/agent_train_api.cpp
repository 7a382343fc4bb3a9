// The C API of agents' training: online in an environment, offline on transitions added by
// the caller, with progress reported through a C callback.
#include <cstring>
#include <string>

#include "capi/agent_handle.h"
#include "capi/env_handle.h"
#include "capi/marshal.h"

using mofb::capi::checked_product;
using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::mutable_agent;
using mofb::capi::mutable_discrete;
using mofb::capi::require_arg;
using mofb::capi::require_array;

namespace {

// Adapts a C progress callback to the core's; remembers whether the caller asked to stop.
struct ProgressBridge {
  mofb_progress_fn callback;
  void* user_data;
  bool stopped = false;

  mofb::core::ProgressFn function() {
    if (callback == nullptr) return nullptr;
    return [this](const mofb::core::TrainProgress& p) {
      mofb_train_progress c;
      std::memset(&c, 0, sizeof c);
      c.struct_size = sizeof c;
      c.env_steps = p.env_steps;
      c.updates = p.updates;
      c.episodes = p.episodes;
      c.done = p.chunk_done;
      c.total = p.chunk_total;
      c.elapsed_seconds = p.elapsed_seconds;
      c.loss_fb_offdiag = p.loss.fb_offdiag;
      c.loss_fb_diag = p.loss.fb_diag;
      c.loss_ortho = p.loss.ortho;
      c.ortho_error = p.loss.ortho_error;
      c.loss_actor = p.actor_loss;
      stopped = callback(&c, user_data) != 0;
      return !stopped;
    };
  }

  mofb_status result(uint64_t done, uint64_t total) const {
    if (stopped && done < total) {
      fail(MOFB_ECANCELED, "training stopped by the progress callback after " +
                               std::to_string(done) + " of " + std::to_string(total));
    }
    return MOFB_OK;
  }
};

}  // namespace

extern "C" {

mofb_status mofb_agent_train(mofb_agent* agent, mofb_env* env, uint64_t env_steps,
                             uint64_t report_every, mofb_progress_fn progress, void* user_data) {
  return guarded(__func__, [&] {
    mofb_agent& a = mutable_agent(agent);
    require_arg(env, "env");
    ProgressBridge bridge{progress, user_data};
    if (a.continuous()) {
      const uint64_t before = a.actor->env_steps();
      a.actor->train_online(*env->impl, env_steps, bridge.function(), report_every);
      return bridge.result(a.actor->env_steps() - before, env_steps);
    }
    const uint64_t before = a.impl->env_steps();
    a.impl->train_online(*env->impl, env_steps, bridge.function(), report_every);
    return bridge.result(a.impl->env_steps() - before, env_steps);
  });
}

mofb_status mofb_agent_add_transitions(mofb_agent* agent, const double* obs, size_t obs_len,
                                       const int32_t* actions, const double* next_obs,
                                       size_t next_obs_len, const int32_t* terminals,
                                       size_t num_transitions) {
  return guarded(__func__, [&] {
    auto& a =
        mutable_discrete(agent, "mofb_agent_train (continuous agents collect their own data)");
    const std::size_t d = a.architecture().obs_dim;
    const std::size_t values = checked_product(num_transitions, d, "obs_len");
    require_array(obs, obs_len, values, "obs", "obs_len");
    require_array(next_obs, next_obs_len, values, "next_obs", "next_obs_len");
    if (num_transitions != 0) {
      require_arg(actions, "actions");
      require_arg(terminals, "terminals");
    }
    a.add_transitions(obs, actions, next_obs, terminals, num_transitions);
    return MOFB_OK;
  });
}

mofb_status mofb_agent_train_offline(mofb_agent* agent, uint64_t updates, uint64_t report_every,
                                     mofb_progress_fn progress, void* user_data) {
  return guarded(__func__, [&] {
    mofb_agent& a = mutable_agent(agent);
    ProgressBridge bridge{progress, user_data};
    if (a.continuous()) {
      const uint64_t before = a.actor->updates();
      a.actor->train_offline(updates, bridge.function(), report_every);
      return bridge.result(a.actor->updates() - before, updates);
    }
    const uint64_t before = a.impl->updates();
    a.impl->train_offline(updates, bridge.function(), report_every);
    return bridge.result(a.impl->updates() - before, updates);
  });
}

}  // extern "C"
