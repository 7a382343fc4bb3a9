// What the extraction job's source files (job.cpp, job_search.cpp, job_shard.cpp,
// job_waypoints.cpp) share.
// Internal to the extract module.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace mofb::core::job_detail {

constexpr std::uint64_t kDefaultHorizon = 1000;
constexpr std::size_t kNone = static_cast<std::size_t>(-1);
// Reset-seed streams of the four kinds of rollouts (RolloutSpec::seed_purpose_index).
constexpr std::uint64_t kEstimationSeeds = 0, kEvaluationSeeds = 1, kPrescoreSeeds = 2,
                        kWaypointCheckSeeds = 3;

inline double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace mofb::core::job_detail
