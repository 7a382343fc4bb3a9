// The C API of sharded extraction (include/mofb/extract.h, "Sharding"): thin checked shims
// over ExtractionJob's plan, shard_range, evaluate_planned, export_planned, import_planned and
// planned_latents.
#include <cstdint>
#include <string>

#include "capi/job_access.h"

using mofb::capi::checked_product;
using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::job_ref;
using mofb::capi::progress_function;
using mofb::capi::require_arg;
using mofb::capi::require_array;

namespace {

// A range of the plan as the core's sizes; a range past size_t is out of any plan.
void check_range(const mofb::core::ExtractionJob& job, std::uint64_t first, std::uint64_t count) {
  if (!job.has_plan()) {
    fail(MOFB_ESTATE,
         "the job has no plan: call mofb_job_plan after the last change of preferences and run");
  }
  const std::uint64_t n = job.plan_size();
  if (first > n || count > n - first) {
    fail(MOFB_ERANGE, "first + count = " + std::to_string(first) + " + " + std::to_string(count) +
                          " is beyond the plan's " + std::to_string(n) + " candidates");
  }
}

}  // namespace

extern "C" {

mofb_status mofb_job_plan(uint64_t* num_candidates_out, uint64_t* chunk_size_out,
                          uint64_t* values_per_candidate_out, mofb_job* job,
                          mofb_job_progress_fn progress, void* user_data) {
  return guarded(__func__, [&] {
    mofb::core::ExtractionJob& j = job_ref(job);
    const auto& plan = j.plan(progress_function(progress, user_data));
    if (num_candidates_out != nullptr) *num_candidates_out = plan.candidates.size();
    if (chunk_size_out != nullptr) *chunk_size_out = plan.chunk_size;
    if (values_per_candidate_out != nullptr) *values_per_candidate_out = j.values_per_candidate();
    return MOFB_OK;
  });
}

mofb_status mofb_job_shard_range(uint64_t* first_out, uint64_t* count_out, const mofb_job* job,
                                 uint64_t shard, uint64_t num_shards) {
  return guarded(__func__, [&] {
    require_arg(first_out, "first_out");
    require_arg(count_out, "count_out");
    const mofb::core::ExtractionJob& j = job_ref(job);
    if (num_shards == 0) fail(MOFB_EINVAL, "num_shards is 0");
    if (shard >= num_shards) {
      fail(MOFB_ERANGE, "shard " + std::to_string(shard) + " is not below num_shards " +
                            std::to_string(num_shards));
    }
    check_range(j, 0, 0);
    const auto [first, count] = j.shard_range(shard, num_shards);
    *first_out = first;
    *count_out = count;
    return MOFB_OK;
  });
}

mofb_status mofb_job_evaluate_range(mofb_job* job, uint64_t first, uint64_t count,
                                    mofb_job_progress_fn progress, void* user_data) {
  return guarded(__func__, [&] {
    mofb::core::ExtractionJob& j = job_ref(job);
    check_range(j, first, count);
    j.evaluate_planned(first, count, progress_function(progress, user_data));
    return MOFB_OK;
  });
}

mofb_status mofb_job_export_range(double* values_out, size_t values_len, const mofb_job* job,
                                  uint64_t first, uint64_t count) {
  return guarded(__func__, [&] {
    const mofb::core::ExtractionJob& j = job_ref(job);
    check_range(j, first, count);
    require_array(values_out, values_len,
                  checked_product(count, j.values_per_candidate(), "values_len"), "values_out",
                  "values_len");
    j.export_planned(first, count, values_out);
    return MOFB_OK;
  });
}

mofb_status mofb_job_import_range(mofb_job* job, uint64_t first, uint64_t count,
                                  const double* values, size_t values_len) {
  return guarded(__func__, [&] {
    mofb::core::ExtractionJob& j = job_ref(job);
    check_range(j, first, count);
    require_array(values, values_len,
                  checked_product(count, j.values_per_candidate(), "values_len"), "values",
                  "values_len");
    j.import_planned(first, count, values);
    return MOFB_OK;
  });
}

mofb_status mofb_job_get_plan_latents(double* z_out, size_t z_len, const mofb_job* job,
                                      uint64_t first, uint64_t count) {
  return guarded(__func__, [&] {
    const mofb::core::ExtractionJob& j = job_ref(job);
    check_range(j, first, count);
    require_array(z_out, z_len, checked_product(count, j.z_dim(), "z_len"), "z_out", "z_len");
    j.planned_latents(first, count, z_out);
    return MOFB_OK;
  });
}

}  // extern "C"
