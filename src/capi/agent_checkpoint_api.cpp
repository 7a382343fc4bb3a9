// The C API of agents' checkpoints: saving an agent of either kind and loading one back.
#include <memory>

#include "capi/agent_handle.h"
#include "capi/marshal.h"
#include "core/actor/actor_checkpoint.h"
#include "core/fb/checkpoint.h"
#include "core/io/safetensors.h"

using mofb::capi::guarded;
using mofb::capi::require_arg;

extern "C" {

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

}  // extern "C"
