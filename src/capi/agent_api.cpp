// The C API of agents' life cycle: creation, threads, kind and info, and the checks of the
// handle that the other agent_*_api.cpp files (parameters, training, queries, checkpoints) share.
#include <algorithm>
#include <string>
#include <vector>

#include "capi/agent_handle.h"
#include "capi/env_handle.h"
#include "capi/marshal.h"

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

}  // namespace mofb::capi

namespace {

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
