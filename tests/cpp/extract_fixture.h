// What the extraction tests share: a briefly trained DST agent and a small job configuration.
#pragma once

#include <memory>

#include "cached_agent.h"
#include "core/env/registry.h"
#include "core/extract/job.h"
#include "env_architecture.h"

namespace mofb::core {

// A briefly trained DST agent.
inline std::unique_ptr<FbAgent> train_dst_agent() {
  auto env = make_builtin("dst-convex", {});
  const FbArchitecture arch = architecture_for(*env, 32, 64, /*seed=*/3);
  FbHyperparameters hp;
  hp.batch_size = 64;
  hp.random_steps = 500;
  auto a = std::make_unique<FbAgent>(arch, hp, env->spec().reward_dim);
  a->train_online(*env, 3000, nullptr, 0);
  return a;
}

// That agent, trained once per build (training dominates the tests' cost; cached_agent.h).
inline const FbAgent& dst_agent() {
  static const std::unique_ptr<FbAgent> agent = cached_agent("dst-convex-3000", train_dst_agent);
  return *agent;
}

// A small pool (16 episodes, 64 observations) plus 64 Gaussian latents.
inline ExtractionConfig small_config(int threads = 1) {
  ExtractionConfig c;
  c.pool.pool_size = 64;
  c.pool.episodes = 16;
  c.gaussian_count = 64;
  c.threads = threads;
  c.seed = 11;
  return c;
}

}  // namespace mofb::core
