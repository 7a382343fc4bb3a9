// What the C API's job functions (extract_api.cpp, extract_results_api.cpp, shard_api.cpp)
// share: the checked handle and the adapter of C progress callbacks.
#pragma once

#include <cstring>

#include "capi/job_handle.h"
#include "capi/marshal.h"

namespace mofb::capi {

inline mofb::core::ExtractionJob& job_ref(mofb_job* job) {
  require_arg(job, "job");
  return *job->impl;
}

inline const mofb::core::ExtractionJob& job_ref(const mofb_job* job) {
  require_arg(job, "job");
  return *job->impl;
}

// A C progress callback as the core's (nullptr for NULL); non-zero from it cancels.
inline mofb::core::ExtractionJob::ProgressFn progress_function(mofb_job_progress_fn fn,
                                                               void* user_data) {
  if (fn == nullptr) return nullptr;
  return [fn, user_data](const mofb::core::JobProgress& p) {
    mofb_job_progress c;
    std::memset(&c, 0, sizeof c);
    c.struct_size = sizeof c;
    c.phase = static_cast<int32_t>(p.phase);
    c.done = p.done;
    c.total = p.total;
    c.env_steps = p.env_steps;
    c.elapsed_seconds = p.elapsed_seconds;
    return fn(&c, user_data) == 0;
  };
}

}  // namespace mofb::capi
