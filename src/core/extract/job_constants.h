// What the extraction job's source files (job.cpp, job_shard.cpp) share.
// Internal to the extract module.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace mofb::core::job_detail {

constexpr std::uint64_t kDefaultHorizon = 1000;

inline double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace mofb::core::job_detail
