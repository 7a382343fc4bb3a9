// The extraction jobs of `mofb-reproduce discrete`: how each extracts (recipes, by protocol),
// making them for an agent, and running them as the context's running task says (run here and
// record, or return another process's recorded outcome).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <mofb.hpp>

#include "agents.h"
#include "outcome.h"
#include "reproduce_context.h"
#include "reproduce_options.h"

namespace mofb_reproduce {

// How a job extracts: its options (pool, candidates, selection, episodes) and its utility. The
// seed, the threads and the control's flag are set per job by create_job.
struct Recipe {
  std::string name;  // a column label
  mofb_job_options options = mofb::job_options();
  bool chebyshev = true;  // the automatic Chebyshev utility, else the linear one
};

// Whole-pool Chebyshev selection over the pool and `gaussians` Gaussian latents (0: the pool
// alone).
Recipe whole_pool_recipe(uint32_t pool_episodes, uint32_t pool_size, uint32_t gaussians);

// The recipes of o.protocol for a job whose adaptive search may take `search_budget` steps:
// whole-pool: one; paper: pool only and pool + o.gaussians, each with per-weight subsets of
// 96 candidates, 3 estimation and 20 evaluation episodes and the linear utility; adaptive: the
// curve's small pool (uniform-random actions), 256 Gaussians and the search (first step 0.6).
std::vector<Recipe> protocol_recipes(const ReproduceOptions& o, uint64_t search_budget);

// A job of `agent` on env_id by `recipe`; the control's agent is allowed untrained, and so is
// the stand-in agent of a task that does not run here.
mofb::Job create_job(const ReproduceContext& context, const mofb::Agent& agent, AgentRole role,
                     const std::string& env_id, uint64_t seed, const Recipe& recipe,
                     uint32_t threads);

// Runs the job's current preferences; writes its JSON to export_path unless empty, and, if
// explorer_page, its front explorer page beside it (NAME.html). In a task that does not run
// here, runs nothing and returns the recorded outcome (zero in a skipped task).
Outcome run_job(ReproduceContext& context, mofb::Job& job, const std::string& export_path,
                bool explorer_page);

// For every pair i < j of the job's first `num_objectives` objectives: selects that pair and
// `num_weights` evenly spaced weights on the job, then calls body(i, j), which runs it.
void for_each_objective_pair(mofb::Job& job, uint32_t num_objectives, uint32_t num_weights,
                             const std::function<void(uint32_t i, uint32_t j)>& body);

}  // namespace mofb_reproduce
