// The C API of agents' named hyperparameters: the tables of each kind, and reading and
// setting a value.
#include <string>
#include <vector>

#include "capi/agent_handle.h"
#include "capi/marshal.h"
#include "core/actor/actor_hyperparameters.h"
#include "core/fb/hyperparameters.h"

using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::mutable_agent;
using mofb::capi::require_arg;

namespace {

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

}  // namespace

extern "C" {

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

}  // extern "C"
