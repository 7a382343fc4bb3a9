// Several environments reset or stepped in one call (the C API's mofb_env_reset_batch and
// mofb_env_step_batch). Every rule is checked before any environment changes, so a bad
// argument in the middle of a batch leaves all of them as they were.
#pragma once

#include <cstdint>
#include <vector>

#include "core/env/environment.h"

namespace mofb::core {

// Every environment has envs[0]'s dimensions and appears once (Error invalid_argument naming
// envs[i]). Found by sorting a copy of the pointers: O(n log n) for any batch size.
void check_batch(const std::vector<Environment*>& envs);

// Resets envs[i] with seed + i; its observation is row i of obs (n x obs_dim).
void reset_batch(const std::vector<Environment*>& envs, std::uint64_t seed, double* obs);

// Steps envs[i] with actions[i]; its observation and reward are row i of obs (n x obs_dim) and
// rewards (n x reward_dim), its outcome outcomes[i]. Each environment must have a running
// episode (Error bad_state) and each action must be in [0, num_actions) (Error out_of_range),
// both naming the index.
void step_batch(const std::vector<Environment*>& envs, const std::int32_t* actions, double* obs,
                double* rewards, std::vector<StepOutcome>& outcomes);

// step_batch for continuous environments: row i of actions (n x action_dim) is envs[i]'s, each
// value finite and in its bounds (Error invalid_argument / out_of_range naming actions[k]). Error
// invalid_argument for a batch of discrete environments (and step_batch refuses continuous ones).
void step_batch_continuous(const std::vector<Environment*>& envs, const double* actions,
                           double* obs, double* rewards, std::vector<StepOutcome>& outcomes);

}  // namespace mofb::core
