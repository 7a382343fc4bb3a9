// The options of `mofb-reproduce discrete` (discrete_command.cpp registers them): which parts
// run, their pretraining budgets, the extraction protocol and the candidate budgets.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace mofb_reproduce {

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
  bool harder = false;        // the harder benchmarks (harder.cpp) instead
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
  bool explorer = true;  // a front explorer page per extraction, and index.html

  bool wants(const std::string& part) const {
    return std::find(only.begin(), only.end(), part) != only.end();
  }
};

}  // namespace mofb_reproduce
