#include "extraction_jobs.h"

#include <stdexcept>

#include "explorer_index.h"

namespace mofb_reproduce {

using mofb::Agent;
using mofb::Env;
using mofb::Job;

Recipe whole_pool_recipe(uint32_t pool_episodes, uint32_t pool_size, uint32_t gaussians) {
  Recipe r;
  r.name = gaussians == 0 ? "pool only" : "pool + " + std::to_string(gaussians);
  r.options.strategy =
      gaussians == 0 ? MOFB_CANDIDATES_POOL_ONLY : MOFB_CANDIDATES_POOL_PLUS_GAUSSIAN;
  r.options.pool_episodes = pool_episodes;
  r.options.pool_size = pool_size;
  r.options.gaussian_count = gaussians;
  return r;
}

std::vector<Recipe> protocol_recipes(const ReproduceOptions& o, uint64_t search_budget) {
  if (o.protocol == "whole-pool")
    return {whole_pool_recipe(o.pool_episodes, o.pool_size, o.gaussians)};
  if (o.protocol == "paper") {
    std::vector<Recipe> recipes = {whole_pool_recipe(o.pool_episodes, o.pool_size, 0),
                                   whole_pool_recipe(o.pool_episodes, o.pool_size, o.gaussians)};
    for (Recipe& r : recipes) {
      // The library's preset: per-weight subsets of 96, 3 estimation and 20 evaluation episodes.
      mofb::check(mofb_job_options_apply_protocol(&r.options, MOFB_PROTOCOL_PAPER));
      r.chebyshev = false;
    }
    return recipes;
  }
  if (o.protocol == "adaptive") {
    // The best of the settings measured for the pretrained agent (docs/RESULTS.md, "Adaptive
    // search"): a uniform-random pool (epsilon 1, wider coverage than the agent's own
    // policies) and a first step of 0.6.
    Recipe r = whole_pool_recipe(o.curve_pool_episodes, o.curve_pool_size, 256);
    r.name = "adaptive";
    r.options.strategy = MOFB_CANDIDATES_ADAPTIVE;
    r.options.search_budget = search_budget;
    r.options.pool_epsilon = 1.0;
    r.options.search_initial_step = 0.6;
    return {r};
  }
  throw std::runtime_error("--protocol must be whole-pool, paper or adaptive, not '" + o.protocol +
                           "'");
}

Job create_job(const ReproduceContext& context, const Agent& agent, AgentRole role,
               const std::string& env_id, uint64_t seed, const Recipe& recipe, uint32_t threads) {
  Env env(env_id);
  mofb_job_options jo = recipe.options;
  jo.seed = seed;
  jo.num_threads = threads;
  // The control is untrained; so is the stand-in agent of a task that runs elsewhere.
  if (role == AgentRole::control || context.mode() != TaskMode::run) {
    jo.flags |= MOFB_JOB_ALLOW_UNTRAINED;
  }
  Job job(agent, env, jo);
  if (recipe.chebyshev) job.set_utility(MOFB_UTILITY_CHEBYSHEV);
  return job;
}

Outcome run_job(ReproduceContext& context, Job& job, const std::string& export_path,
                bool explorer_page) {
  // A task that runs in another process: its outcome is recorded there (or not needed here).
  if (context.mode() != TaskMode::run) return context.next_replayed_outcome();
  job.run();
  const mofb_front_metrics selected = job.metrics(MOFB_FRONT_SELECTED);
  const mofb_front_metrics archive = job.metrics(MOFB_FRONT_ARCHIVE);
  const mofb_job_info info = job.info();
  if (!export_path.empty()) {
    job.export_to(export_path, MOFB_EXPORT_JSON);
    if (explorer_page) job.export_to(explorer_path_for(export_path), MOFB_EXPORT_HTML);
  }
  Outcome out;
  out.recovered = selected.recovered;
  out.archive_recovered = archive.recovered;
  out.reference_size = selected.reference_size;
  out.candidates = info.num_candidates;
  out.hypervolume = selected.hypervolume;
  out.archive_hypervolume = archive.hypervolume;
  out.seconds = info.last_run_seconds;
  out.env_steps = info.last_run_env_steps;
  out.hv_reference = job.hv_reference();
  context.record_outcome(out);
  return out;
}

void for_each_objective_pair(Job& job, uint32_t num_objectives, uint32_t num_weights,
                             const std::function<void(uint32_t i, uint32_t j)>& body) {
  for (uint32_t i = 0; i < num_objectives; ++i) {
    for (uint32_t j = i + 1; j < num_objectives; ++j) {
      job.set_objectives({i, j});
      job.generate_weights(MOFB_WEIGHTS_EVENLY_SPACED, num_weights);
      body(i, j);
    }
  }
}

}  // namespace mofb_reproduce
