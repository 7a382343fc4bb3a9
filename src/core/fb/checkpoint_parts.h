// What the two agents' checkpoints share (fb/checkpoint.cpp, actor/actor_checkpoint.cpp): a
// network's tensors under a name prefix, and the "environment" and "counters" parts of the
// configuration JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/safetensors.h"
#include "core/nn/mlp.h"

namespace mofb::core::checkpoint {

// The network's parameters as tensors named prefix + each TensorInfo's name (F32).
inline void write_network(io::TensorFile& file, const std::string& prefix,
                          const nn::Mlp<float>& mlp) {
  for (const nn::TensorInfo& t : mlp.tensors()) {
    io::add_tensor(file, prefix + t.name, t.shape, mlp.parameters() + t.offset, t.size);
  }
}

// The inverse; Error(io) naming a tensor that is missing or of another dtype or shape.
inline void read_network(const io::TensorFile& file, const std::string& prefix,
                         nn::Mlp<float>& mlp) {
  for (const nn::TensorInfo& t : mlp.tensors()) {
    const io::Tensor& tensor = io::require_tensor(file, prefix + t.name, io::kDtypeF32, t.shape);
    io::copy_tensor_values(tensor, mlp.parameters() + t.offset, t.size);
  }
}

// Agent: FbAgent or ActorFbAgent.
template <class Agent>
nlohmann::json environment_json(const Agent& agent, std::size_t reward_dim) {
  return {{"name", agent.environment_name()},
          {"reward_dim", reward_dim},
          {"objective_names", agent.objective_names()}};
}

template <class Agent>
nlohmann::json counters_json(const Agent& agent) {
  return {{"env_steps", agent.env_steps()},
          {"updates", agent.updates()},
          {"episodes", agent.episodes()}};
}

inline std::size_t reward_dim(const nlohmann::json& config) {
  return config.at("environment").at("reward_dim").get<std::size_t>();
}

// The environment's name and objectives and the counters, from the configuration.
template <class Agent>
void restore_environment_and_counters(const nlohmann::json& config, Agent& agent) {
  const nlohmann::json& env = config.at("environment");
  agent.set_environment_info(env.at("name").get<std::string>(),
                             env.at("objective_names").get<std::vector<std::string>>());
  const nlohmann::json& counters = config.at("counters");
  agent.set_counters(counters.at("env_steps").get<std::uint64_t>(),
                     counters.at("updates").get<std::uint64_t>(),
                     counters.at("episodes").get<std::uint64_t>());
}

}  // namespace mofb::core::checkpoint
