// Checkpoints of the continuous FB agent: its networks (F, B and the actor), normalisers,
// configuration, counters, environment and a sample of transitions for reward inference, in
// the safetensors container of core/io (docs/checkpoint-format.md, "Continuous agent contents").
// The metadata key "mofb.actor_agent" tells these files from the discrete agent's.
#pragma once

#include <memory>
#include <string>

#include "core/actor/actor_agent.h"
#include "core/io/safetensors.h"

namespace mofb::core {

// True if `file` holds a continuous agent (its "mofb.actor_agent" metadata).
bool is_actor_checkpoint(const io::TensorFile& file);

io::TensorFile actor_agent_to_tensors(const ActorFbAgent& agent,
                                      const std::string& library_version);
// Rebuilds an agent; throws Error(io) naming what is missing or inconsistent.
std::unique_ptr<ActorFbAgent> actor_agent_from_tensors(const io::TensorFile& file,
                                                       const std::string& what);

}  // namespace mofb::core
