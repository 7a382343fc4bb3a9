// The C API of Forward-Backward agents: creation, hyperparameters, training, queries.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "capi/agent_handle.h"
#include "capi/env_handle.h"
#include "capi/marshal.h"
#include "core/actor/actor_checkpoint.h"
#include "core/actor/actor_hyperparameters.h"
#include "core/fb/checkpoint.h"
#include "core/fb/hyperparameters.h"
#include "core/io/safetensors.h"

using mofb::capi::checked_product;
using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::require_arg;
using mofb::capi::require_array;
using mofb::capi::require_finite;

namespace mofb::capi {

const mofb::core::FbAgent& discrete_agent(const mofb_agent* agent, const char* instead) {
  require_arg(agent, "agent");
  if (agent->continuous()) {
    fail(MOFB_EINVAL, std::string("agent has continuous actions: use ") + instead);
  }
  return *agent->impl;
}

const mofb::core::ActorFbAgent& continuous_agent(const mofb_agent* agent, const char* instead) {
  require_arg(agent, "agent");
  if (!agent->continuous()) {
    fail(MOFB_EINVAL, std::string("agent has discrete actions: use ") + instead);
  }
  return *agent->actor;
}

}  // namespace mofb::capi

namespace {

using mofb::capi::continuous_agent;
using mofb::capi::discrete_agent;

// The agent for a call that changes it. Jobs hold shared references to the agent they borrow
// (job_handle.h) and read it while they exist, so a change must wait until they are destroyed:
// refusing it turns what would be a data race or a silently different front into an error.
mofb_agent& mutable_agent(mofb_agent* agent) {
  require_arg(agent, "agent");
  const long jobs = agent->borrowers();
  if (jobs > 0) {
    fail(MOFB_ESTATE, "the agent is borrowed by " + std::to_string(jobs) + " extraction job" +
                          (jobs == 1 ? "" : "s") + ": destroy " + (jobs == 1 ? "it" : "them") +
                          " before training or changing the agent");
  }
  return *agent;
}

mofb::core::FbAgent& mutable_discrete(mofb_agent* agent, const char* instead) {
  mofb_agent& handle = mutable_agent(agent);
  discrete_agent(&handle, instead);
  return *handle.impl;
}

// A continuous agent from the options (encoding is not used: its inputs are normalised).
mofb::core::ActorArchitecture actor_architecture(const mofb_agent_options& o,
                                                 const mofb::core::EnvSpec& spec) {
  mofb::core::ActorArchitecture arch = mofb::core::actor_architecture_for(spec, o.seed);
  arch.z_dim = o.z_dim;
  arch.f_hidden = o.f_hidden;
  arch.b_hidden = o.b_hidden;
  arch.actor_hidden = static_cast<std::size_t>(
      std::min<uint64_t>(o.actor_hidden, uint64_t{1} << 20));  // the core names a wide one
  return arch;
}

// The named-hyperparameter table of a mofb_agent_kind.
const std::vector<mofb::core::HyperparameterInfo>& param_table(int32_t kind) {
  switch (kind) {
    case MOFB_AGENT_DISCRETE:
      return mofb::core::hyperparameter_table();
    case MOFB_AGENT_CONTINUOUS:
      return mofb::core::actor_hyperparameter_table();
    default:
      fail(MOFB_EINVAL, "kind " + std::to_string(kind) + " is not a mofb_agent_kind");
  }
}

mofb::core::FbArchitecture architecture(const mofb_agent_options& o, std::size_t obs_dim,
                                        std::size_t num_actions, std::vector<double> low,
                                        std::vector<double> high) {
  mofb::core::FbArchitecture arch;
  switch (o.encoding) {
    case MOFB_ENCODING_RAW:
      arch.encoding = mofb::core::ObsEncoding::raw;
      break;
    case MOFB_ENCODING_SCALED:
      arch.encoding = mofb::core::ObsEncoding::scaled;
      break;
    case MOFB_ENCODING_ONE_HOT:
      arch.encoding = mofb::core::ObsEncoding::one_hot;
      break;
    default:
      fail(MOFB_EINVAL,
           "opts->encoding " + std::to_string(o.encoding) + " is not a mofb_obs_encoding");
  }
  arch.obs_dim = obs_dim;
  arch.num_actions = num_actions;
  arch.obs_low = std::move(low);
  arch.obs_high = std::move(high);
  arch.z_dim = o.z_dim;
  arch.f_hidden = o.f_hidden;
  arch.b_hidden = o.b_hidden;
  arch.seed = o.seed;
  return arch;
}

mofb_status create_agent(mofb_agent** out, const mofb::core::FbArchitecture& arch,
                         std::size_t reward_dim, uint32_t num_threads) {
  const int threads = mofb::capi::thread_count(num_threads, "opts->num_threads");
  auto agent = std::make_unique<mofb_agent>();
  agent->impl =
      std::make_unique<mofb::core::FbAgent>(arch, mofb::core::FbHyperparameters{}, reward_dim);
  agent->impl->set_threads(threads);
  *out = agent.release();
  return MOFB_OK;
}

mofb_agent_options read_agent_options(const mofb_agent_options* opts) {
  mofb_agent_options options = MOFB_AGENT_OPTIONS_INIT;
  mofb::capi::read_versioned(options, opts, mofb::capi::abi10::kAgentOptions, "opts");
  return options;
}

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

mofb_status mofb_agent_options_init(mofb_agent_options* opts, size_t struct_size) {
  return guarded(__func__, [&] {
    static const mofb_agent_options defaults = MOFB_AGENT_OPTIONS_INIT;
    mofb::capi::init_versioned(opts, struct_size, defaults, mofb::capi::abi10::kAgentOptions,
                               "opts");
    return MOFB_OK;
  });
}

mofb_status mofb_agent_create(mofb_agent** out, const mofb_env* env,
                              const mofb_agent_options* opts) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = nullptr;
    require_arg(env, "env");
    const mofb_agent_options o = read_agent_options(opts);
    const mofb::core::EnvSpec& spec = env->impl->spec();
    if (spec.continuous_actions()) {
      const int threads = mofb::capi::thread_count(o.num_threads, "opts->num_threads");
      auto agent = std::make_unique<mofb_agent>();
      agent->actor = std::make_shared<mofb::core::ActorFbAgent>(
          actor_architecture(o, spec), mofb::core::ActorHyperparameters{}, spec.reward_dim);
      agent->actor->set_threads(threads);
      *out = agent.release();
      return MOFB_OK;
    }
    return create_agent(
        out, architecture(o, spec.obs_dim, spec.num_actions, spec.obs_low, spec.obs_high),
        spec.reward_dim, o.num_threads);
  });
}

mofb_status mofb_agent_create_for_spaces(mofb_agent** out, uint32_t obs_dim, uint32_t num_actions,
                                         const double* obs_low, const double* obs_high,
                                         size_t bounds_len, const mofb_agent_options* opts) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = nullptr;
    mofb::core::validate_spaces(obs_dim, num_actions);  // before reading bounds of obs_dim values
    const mofb_agent_options o = read_agent_options(opts);
    std::vector<double> low, high;
    if (bounds_len != 0 || obs_low != nullptr || obs_high != nullptr) {
      require_array(obs_low, bounds_len, obs_dim, "obs_low", "bounds_len");
      require_arg(obs_high, "obs_high");
      require_finite(obs_low, bounds_len, "obs_low");
      require_finite(obs_high, bounds_len, "obs_high");
      low.assign(obs_low, obs_low + bounds_len);
      high.assign(obs_high, obs_high + bounds_len);
    }
    return create_agent(out, architecture(o, obs_dim, num_actions, low, high), 0, o.num_threads);
  });
}

void mofb_agent_destroy(mofb_agent* agent) { delete agent; }

mofb_status mofb_agent_set_threads(mofb_agent* agent, uint32_t num_threads) {
  return guarded(__func__, [&] {
    // The thread count never changes results, so jobs holding the agent do not forbid it.
    require_arg(agent, "agent");
    const int threads = mofb::capi::thread_count(num_threads, "num_threads");
    if (agent->continuous()) {
      agent->actor->set_threads(threads);
    } else {
      agent->impl->set_threads(threads);
    }
    return MOFB_OK;
  });
}

mofb_status mofb_agent_get_kind(int32_t* out, const mofb_agent* agent) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    require_arg(agent, "agent");
    *out = agent->continuous() ? MOFB_AGENT_CONTINUOUS : MOFB_AGENT_DISCRETE;
    return MOFB_OK;
  });
}

size_t mofb_agent_param_count(void) { return mofb::core::hyperparameter_table().size(); }

mofb_status mofb_agent_param_info(mofb_param_info* out, size_t index) {
  return mofb_agent_kind_param_info(out, MOFB_AGENT_DISCRETE, index);
}

mofb_status mofb_agent_kind_param_count(size_t* out, int32_t kind) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = param_table(kind).size();
    return MOFB_OK;
  });
}

mofb_status mofb_agent_kind_param_info(mofb_param_info* out, int32_t kind, size_t index) {
  return guarded("mofb_agent_param_info", [&] {
    require_arg(out, "out");
    const auto& table = param_table(kind);
    if (index >= table.size()) {
      fail(MOFB_ERANGE, "index " + std::to_string(index) + " is out of range [0, " +
                            std::to_string(table.size()) + ")");
    }
    const auto& e = table[index];
    mofb_param_info info;
    std::memset(&info, 0, sizeof info);  // no uninitialised padding reaches the caller
    info.name = e.name;
    info.default_value = e.default_value;
    info.min_value = e.min_value;
    info.max_value = e.max_value;
    info.integer = e.integer ? 1 : 0;
    info.description = e.description;
    mofb::capi::write_versioned(out, info, mofb::capi::abi10::kParamInfo, "MOFB_PARAM_INFO_INIT");
    return MOFB_OK;
  });
}

mofb_status mofb_agent_get_param(double* out, const mofb_agent* agent, const char* name) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    require_arg(agent, "agent");
    require_arg(name, "name");
    *out = agent->continuous()
               ? mofb::core::get_actor_hyperparameter(agent->actor->hyperparameters(), name)
               : mofb::core::get_hyperparameter(agent->impl->hyperparameters(), name);
    return MOFB_OK;
  });
}

mofb_status mofb_agent_set_param(mofb_agent* agent, const char* name, double value) {
  return guarded(__func__, [&] {
    mofb_agent& a = mutable_agent(agent);
    require_arg(name, "name");
    if (a.continuous()) {
      a.actor->set_param(name, value);
    } else {
      a.impl->set_param(name, value);
    }
    return MOFB_OK;
  });
}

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

mofb_status mofb_agent_save(const mofb_agent* agent, const char* path) {
  return guarded(__func__, [&] {
    require_arg(agent, "agent");
    require_arg(path, "path");
    if (agent->continuous()) {
      mofb::core::io::save_safetensors(
          path, mofb::core::actor_agent_to_tensors(*agent->actor, MOFB_VERSION_STRING));
    } else {
      mofb::core::save_agent(path, *agent->impl, MOFB_VERSION_STRING);
    }
    return MOFB_OK;
  });
}

mofb_status mofb_agent_load(mofb_agent** out, const char* path) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = nullptr;
    require_arg(path, "path");
    const mofb::core::io::TensorFile file = mofb::core::io::load_safetensors(path);
    auto agent = std::make_unique<mofb_agent>();
    if (mofb::core::is_actor_checkpoint(file)) {
      agent->actor = mofb::core::actor_agent_from_tensors(file, path);
    } else {
      agent->impl = mofb::core::agent_from_tensors(file, path);
    }
    *out = agent.release();
    return MOFB_OK;
  });
}

mofb_status mofb_agent_get_info(mofb_agent_info* out, const mofb_agent* agent) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    mofb_agent_info info;
    std::memset(&info, 0, sizeof info);  // no uninitialised padding reaches the caller
    mofb::capi::visit_agent(agent, [&](const auto& a) {
      const auto& arch = a.architecture();
      info.obs_dim = static_cast<uint32_t>(arch.obs_dim);
      info.reward_dim = static_cast<uint32_t>(a.buffer().reward_dim());
      info.z_dim = static_cast<uint32_t>(arch.z_dim);
      info.f_hidden = static_cast<uint32_t>(arch.f_hidden);
      info.b_hidden = static_cast<uint32_t>(arch.b_hidden);
      info.seed = arch.seed;
      info.env_steps = a.env_steps();
      info.updates = a.updates();
      info.episodes = a.episodes();
      info.transitions = a.buffer().size();
    });
    if (agent->continuous()) {
      const auto& arch = agent->actor->architecture();
      info.kind = MOFB_AGENT_CONTINUOUS;
      info.encoding = MOFB_ENCODING_RAW;  // normalised by running statistics, not by bounds
      info.action_dim = static_cast<uint32_t>(arch.action_dim);
      info.feature_dim = static_cast<uint32_t>(arch.feature_dim);
      info.actor_hidden = static_cast<uint32_t>(arch.actor_hidden);
    } else {
      const auto& arch = agent->impl->architecture();
      info.kind = MOFB_AGENT_DISCRETE;
      info.num_actions = static_cast<uint32_t>(arch.num_actions);
      info.encoding = static_cast<int32_t>(arch.encoding);
    }
    mofb::capi::write_versioned(out, info, mofb::capi::abi10::kAgentInfo, "MOFB_AGENT_INFO_INIT");
    return MOFB_OK;
  });
}

}  // extern "C"
