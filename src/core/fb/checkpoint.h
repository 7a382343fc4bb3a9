// FB agent checkpoints: the networks, the configuration, the environment it was trained on,
// the library version and a sample of transitions for reward inference, in the safetensors
// container of core/io (docs/checkpoint-format.md, "FB agent contents").
#pragma once

#include <memory>
#include <string>

#include "core/fb/fb_agent.h"
#include "core/io/safetensors.h"

namespace mofb::core {

// Transitions kept in a checkpoint for reward inference (evenly spread over the buffer).
constexpr std::size_t kCheckpointTransitions = 10000;

// The checkpoint's contents; `library_version` is recorded in the metadata.
io::TensorFile agent_to_tensors(const FbAgent& agent, const std::string& library_version);

// Rebuilds an agent; throws Error(io) naming what is missing or inconsistent.
std::unique_ptr<FbAgent> agent_from_tensors(const io::TensorFile& file, const std::string& what);

// Atomic save and verified load.
void save_agent(const std::string& path, const FbAgent& agent, const std::string& library_version);
std::unique_ptr<FbAgent> load_agent(const std::string& path);

}  // namespace mofb::core
