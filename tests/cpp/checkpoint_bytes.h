// The bytes an agent's checkpoint would hold (safetensors, as save_agent writes them): what the
// determinism tests compare, since equal bytes mean equal networks, counters and data.
#pragma once

#include <string>

#include "core/fb/checkpoint.h"
#include "core/io/safetensors.h"

namespace mofb::core {

inline std::string checkpoint_bytes(const FbAgent& agent) {
  return io::encode_safetensors(agent_to_tensors(agent, "test"));
}

}  // namespace mofb::core
