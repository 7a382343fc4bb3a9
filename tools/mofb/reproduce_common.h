// What `mofb reproduce` and its budget curve share: options, agents (pretrained and the
// untrained control of the same architecture and seed), extraction runs and their outcomes,
// and small helpers for the result files.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "output.h"

namespace mofb_cli {

// Fresh episodes that evaluate each selected latent of the harder benchmarks on stochastic
// environments (the estimation episodes are ReproduceOptions::harder_episodes).
constexpr uint32_t kHarderEvalEpisodes = 16;

struct ReproduceOptions {
  std::string out = "reproduce";
  uint32_t seeds = 5;
  // Pretraining env steps per seed; several (increasing) give the recovery against pretraining
  // steps, from one pretraining per seed with a checkpoint at each budget.
  std::vector<uint64_t> dst_steps = {100000};
  std::vector<uint64_t> ftn_steps = {50000};
  uint32_t threads = 0;
  uint32_t gaussians = 16384;
  uint32_t pool_episodes = 512;
  uint32_t pool_size = 1000;
  std::vector<std::string> only = {"dst", "ftn"};
  bool control = true;        // the untrained-network control beside every pretrained row
  bool budget_curve = false;  // recovery against the number of candidates instead
  bool harder = false;        // the harder benchmarks (reproduce_harder.cpp) instead
  std::vector<std::string> harder_envs = {
      "four-room",      "resource-gathering", "mo-mountaincar",   "minecart-deterministic",
      "maze-8x8-k2-s1", "maze-16x16-k2-s1",   "maze-32x32-k2-s1", "maze-64x64-k2-s1"};
  uint64_t harder_steps = 100000;  // pretraining env steps per seed of the harder benchmarks
  // Estimation episodes per candidate of the harder benchmarks on stochastic environments
  // (Resource Gathering's enemies, Mountain Car's start); deterministic ones use one.
  uint32_t harder_episodes = 4;
  std::vector<uint32_t> budgets = {0, 256, 1024, 4096, 16384};  // Gaussian latents added
  uint32_t curve_pool_episodes = 128;  // the budget curve's pool: small on purpose
  uint32_t curve_pool_size = 256;
  // The budget curve's and --harder's pools: Go-Explore restarts (deterministic environments)
  // and composite candidates through waypoints (docs/extraction.md, "Waypoints"); 0 = none.
  double pool_restarts = 0.0;
  double waypoint_hop = 0.0;
  uint32_t waypoint_checks = 6;
  std::vector<std::string> agent_params;  // --set name=value for every agent (both roles)
  bool reuse_agents = false;              // load a seed's checkpoint from --out when it is there
  // How rows extract: whole-pool (Chebyshev over the pool and `gaussians` Gaussians), paper
  // (per-weight subsets of 96, linear, pool only and pool + Gaussians) or adaptive.
  std::string protocol = "whole-pool";
  uint64_t search_budget = 100000;     // adaptive: env steps per DST job
  uint64_t ftn_search_budget = 10000;  // adaptive: env steps per Fruit Tree job
  bool quiet = false;
  bool plots = true;

  bool wants(const std::string& part) const;
  void log(const std::string& line) const;
};

// The two agents of one seed, by role.
enum class AgentRole { pretrained, control };
const char* role_name(AgentRole role);

// The agent for (env_id, encoding, seed), trained through `steps` (increasing env-step budgets;
// {0} is the untrained control) with a checkpoint at each budget at the matching `paths` entry.
// Chunked training continues exactly, so each checkpoint is the one that budget alone gives.
// With o.reuse_agents, checkpoints at every path of the same budgets and --set values are
// loaded instead (the last one into `agent`). Returns the pretraining wall time (0 when loaded).
double make_agent_through(Agent& agent, const std::string& env_id, int32_t encoding,
                          const std::vector<uint64_t>& steps, uint64_t seed,
                          const std::vector<std::string>& paths, const ReproduceOptions& o);

// Throws unless `steps` (the values of `option`) is one budget or increasing budgets above 0.
void check_pretraining_budgets(const std::vector<uint64_t>& steps, const std::string& option);

// A fresh (untrained) agent of the reproduce architecture for env, encoding and seed, with o's
// --set values.
Agent new_agent(const Env& env, int32_t encoding, uint64_t seed, const ReproduceOptions& o);

// The roles that o asks for: the pretrained agent, then the control unless --no-control.
std::vector<AgentRole> roles(const ReproduceOptions& o);

// For each seed of o: makes OUT/SUBDIR/seedN and, for each role in `roles`, makes the agent
// (make_agent, checkpoint agent.mofb or control.mofb there) and calls
// body(seed, role, agent, seed directory, pretraining seconds).
using SeedAgentFn = std::function<void(uint32_t seed, AgentRole role, const Agent& agent,
                                       const std::string& dir, double pretrain_seconds)>;
void for_each_seed_agent(const ReproduceOptions& o, const std::vector<AgentRole>& roles,
                         const std::string& subdir, const std::string& env_id, int32_t encoding,
                         uint64_t steps, const SeedAgentFn& body);

// The same over several pretraining budgets (increasing): each seed's pretrained agent trains
// once through all of them and body(seed, pretrained, budget, agent, dir, seconds) runs at each,
// with the checkpoint in dir = SEED_DIR/steps<budget> (SEED_DIR itself for a single budget);
// the control runs once, as budget 0, in SEED_DIR. `seconds` is the whole pretraining's.
using SeedBudgetAgentFn =
    std::function<void(uint32_t seed, AgentRole role, uint64_t steps, const Agent& agent,
                       const std::string& dir, double pretrain_seconds)>;
void for_each_seed_agent_at(const ReproduceOptions& o, const std::vector<AgentRole>& roles,
                            const std::string& subdir, const std::string& env_id, int32_t encoding,
                            const std::vector<uint64_t>& steps, const SeedBudgetAgentFn& body);

// For every pair i < j of the job's first `num_objectives` objectives: selects that pair and
// `num_weights` evenly spaced weights on the job, then calls body(i, j), which runs it.
void for_each_objective_pair(Job& job, uint32_t num_objectives, uint32_t num_weights,
                             const std::function<void(uint32_t i, uint32_t j)>& body);

// One extraction's outcome.
struct Outcome {
  uint64_t recovered = 0, archive_recovered = 0, reference_size = 0, candidates = 0;
  double hypervolume = 0, archive_hypervolume = 0, seconds = 0;
  uint64_t env_steps = 0;
  std::vector<double> hv_reference;           // the job's hypervolume reference point
  Outcome& operator+=(const Outcome& other);  // sums (objective pairs of one job)
};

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

// A job of `agent` on env_id by `recipe`; the control's agent is allowed untrained.
Job create_job(const Agent& agent, AgentRole role, const std::string& env_id, uint64_t seed,
               const Recipe& recipe, uint32_t threads);

// Runs the job's current preferences; writes its JSON to export_path unless empty, and its
// front explorer page beside it (NAME.html).
Outcome run_job(Job& job, const std::string& export_path);

nlohmann::json outcome_json(const Outcome& o);

// Mean and sample standard deviation.
std::pair<double, double> mean_std(const std::vector<double>& v);
std::string fixed(double v, int digits);
double seconds_since(std::chrono::steady_clock::time_point t);
void make_dir(const std::string& path);

// Runs /usr/bin/python3 SCRIPT ARGS (a plotting script found next to the sources or where
// `make install` put it); a missing interpreter or matplotlib only skips the plots.
void run_plot_script(const std::string& script_name, const std::string& args, bool quiet);

// Writes OUT/STEM.json and OUT/STEM.md atomically, prints the table, draws the plots with
// plot_script (unless o.plots is off) and prints the wall time since `start`.
void finish_results(const ReproduceOptions& o, const std::string& stem, nlohmann::json& doc,
                    const std::string& markdown, const std::string& plot_script,
                    const std::string& plot_args, const std::string& plot_note,
                    std::chrono::steady_clock::time_point start);

// The budget curve (reproduce_budget.cpp).
void run_budget_curve(const ReproduceOptions& o);

// The harder benchmarks: Four-Room and the maze ladder (reproduce_harder.cpp).
void run_harder(const ReproduceOptions& o);

}  // namespace mofb_cli
