// The agents of `mofb-reproduce discrete`: per seed the pretrained agent and the untrained
// control of the same architecture and seed, each made (or loaded) by one task of the context.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <mofb.hpp>

#include "reproduce_context.h"
#include "reproduce_options.h"

namespace mofb_reproduce {

// The two agents of one seed, by role.
enum class AgentRole { pretrained, control };
const char* role_name(AgentRole role);
// Both, the pretrained agent first: the runs whose table always has the control's column.
inline const std::vector<AgentRole> kBothRoles = {AgentRole::pretrained, AgentRole::control};

// The roles that o asks for: the pretrained agent, then the control unless --no-control.
std::vector<AgentRole> roles(const ReproduceOptions& o);

// Throws unless `steps` (the values of `option`) is one budget or increasing budgets above 0.
void check_pretraining_budgets(const std::vector<uint64_t>& steps, const std::string& option);

// A fresh (untrained) agent of the reproduce architecture for env, encoding and seed, with o's
// --set values.
mofb::Agent new_agent(const mofb::Env& env, int32_t encoding, uint64_t seed,
                      const ReproduceOptions& o);

// The agent for (env_id, encoding, seed), trained through `steps` (increasing env-step budgets;
// {0} is the untrained control) with a checkpoint at each budget at the matching `paths` entry.
// Chunked training continues exactly, so each checkpoint is the one that budget alone gives.
// With o.reuse_agents, checkpoints at every path of the same budgets and --set values are
// loaded instead (the last one into `agent`). Returns the pretraining wall time (0 when loaded).
double make_agent_through(mofb::Agent& agent, const std::string& env_id, int32_t encoding,
                          const std::vector<uint64_t>& steps, uint64_t seed,
                          const std::vector<std::string>& paths, const ReproduceOptions& o,
                          ReproduceContext& context);

// For each seed of o: makes OUT/SUBDIR/seedN and, for each role in `roles`, makes the agent in
// a task of `context` (checkpoint agent.mofb or control.mofb there) and calls
// body(seed, role, agent, seed directory, pretraining seconds).
using SeedAgentFn = std::function<void(uint32_t seed, AgentRole role, const mofb::Agent& agent,
                                       const std::string& dir, double pretrain_seconds)>;
void for_each_seed_agent(const ReproduceOptions& o, ReproduceContext& context,
                         const std::vector<AgentRole>& roles, const std::string& subdir,
                         const std::string& env_id, int32_t encoding, uint64_t steps,
                         const SeedAgentFn& body);

// The same over several pretraining budgets (increasing): each seed's pretrained agent trains
// once through all of them and body(seed, pretrained, budget, agent, dir, seconds) runs at each,
// with the checkpoint in dir = SEED_DIR/steps<budget> (SEED_DIR itself for a single budget);
// the control runs once, as budget 0, in SEED_DIR. `seconds` is the whole pretraining's.
using SeedBudgetAgentFn =
    std::function<void(uint32_t seed, AgentRole role, uint64_t steps, const mofb::Agent& agent,
                       const std::string& dir, double pretrain_seconds)>;
void for_each_seed_agent_at(const ReproduceOptions& o, ReproduceContext& context,
                            const std::vector<AgentRole>& roles, const std::string& subdir,
                            const std::string& env_id, int32_t encoding,
                            const std::vector<uint64_t>& steps, const SeedBudgetAgentFn& body);

}  // namespace mofb_reproduce
