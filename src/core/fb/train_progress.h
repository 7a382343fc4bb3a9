// What a training call reports while it runs, for both agents (FbAgent, ActorFbAgent).
#pragma once

#include <cstdint>
#include <functional>

#include "core/fb/fb_loss.h"

namespace mofb::core {

struct TrainProgress {
  std::uint64_t env_steps = 0;   // total over the agent's life
  std::uint64_t updates = 0;     // total gradient updates
  std::uint64_t episodes = 0;    // total finished episodes
  std::uint64_t chunk_done = 0;  // steps (online) or updates (offline) done in this call
  std::uint64_t chunk_total = 0;
  double elapsed_seconds = 0;  // in this call
  FbLossTerms loss;            // mean over the updates since the last report
  double actor_loss = 0;       // the same mean of the actor's loss (continuous agents)
};

// Called every `report_every` steps or updates and at the end; returning false stops early.
using ProgressFn = std::function<bool(const TrainProgress&)>;

}  // namespace mofb::core
