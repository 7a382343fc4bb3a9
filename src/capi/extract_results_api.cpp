// The C API of an extraction job's results: objectives, weights, selected latents, routes,
// fronts and their metrics, and their export as JSON, CSV or the explorer's HTML page.
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "capi/job_access.h"
#include "capi/marshal.h"
#include "core/extract/explorer.h"
#include "core/extract/report.h"
#include "core/io/atomic_file.h"

using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::job_ref;
using mofb::capi::require_arg;
using mofb::capi::require_array;
using mofb::core::ExtractionJob;

namespace {

// The 1.0 size of mofb_front_metrics.
constexpr std::size_t kFrontMetricsSize10 = mofb::capi::abi10::kFrontMetrics;

void copy_out(double* out, std::size_t out_len, const std::vector<double>& values, const char* name,
              const char* len_name) {
  if (out == nullptr && out_len == 0) return;
  require_array(out, out_len, values.size(), name, len_name);
  std::copy(values.begin(), values.end(), out);
}

const mofb::core::PointSet& front_of(const ExtractionJob::Results& r, int32_t which) {
  if (which == MOFB_FRONT_SELECTED) return r.selected_front;
  if (which == MOFB_FRONT_ARCHIVE) return r.archive_front;
  fail(MOFB_EINVAL, "which " + std::to_string(which) + " is not a mofb_front_kind");
}

}  // namespace

extern "C" {

mofb_status mofb_job_get_objectives(uint32_t* out, size_t out_len, const mofb_job* job) {
  return guarded(__func__, [&] {
    const auto& r = job_ref(job).results();
    require_array(out, out_len, r.objectives.size(), "out", "out_len");
    for (std::size_t k = 0; k < r.objectives.size(); ++k)
      out[k] = static_cast<uint32_t>(r.objectives[k]);
    return MOFB_OK;
  });
}

mofb_status mofb_job_get_weights(double* out, size_t out_len, const mofb_job* job) {
  return guarded(__func__, [&] {
    const auto& r = job_ref(job).results();
    require_array(out, out_len, r.weights.values.size(), "out", "out_len");
    std::copy(r.weights.values.begin(), r.weights.values.end(), out);
    return MOFB_OK;
  });
}

mofb_status mofb_job_get_selection(double* latents_out, size_t latents_len, double* estimated_out,
                                   size_t estimated_len, double* evaluated_out,
                                   size_t evaluated_len, const mofb_job* job) {
  return guarded(__func__, [&] {
    const auto& r = job_ref(job).results();
    copy_out(latents_out, latents_len, r.latents, "latents_out", "latents_len");
    copy_out(estimated_out, estimated_len, r.estimated, "estimated_out", "estimated_len");
    copy_out(evaluated_out, evaluated_len, r.evaluated, "evaluated_out", "evaluated_len");
    return MOFB_OK;
  });
}

mofb_status mofb_job_get_route(uint64_t* num_hops, double* latents_out, size_t latents_len,
                               double* waypoints_out, size_t waypoints_len, uint64_t* budgets_out,
                               size_t budgets_len, const mofb_job* job, uint64_t weight) {
  return guarded(__func__, [&] {
    require_arg(num_hops, "num_hops");
    const auto& r = job_ref(job).results();
    if (weight >= r.routes.size()) {
      fail(MOFB_ERANGE, "weight " + std::to_string(weight) + " is not below the " +
                            std::to_string(r.routes.size()) + " weights");
    }
    const mofb::core::CandidateRoute& route = r.routes[weight];
    *num_hops = route.hops();
    copy_out(latents_out, latents_len, route.latents, "latents_out", "latents_len");
    copy_out(waypoints_out, waypoints_len, route.waypoints, "waypoints_out", "waypoints_len");
    if (!(budgets_out == nullptr && budgets_len == 0)) {
      require_array(budgets_out, budgets_len, route.budgets.size(), "budgets_out", "budgets_len");
      std::copy(route.budgets.begin(), route.budgets.end(), budgets_out);
    }
    return MOFB_OK;
  });
}

mofb_status mofb_job_get_front(double* out, size_t out_len, size_t* num_points, const mofb_job* job,
                               int32_t which) {
  return guarded(__func__, [&] {
    require_arg(num_points, "num_points");
    const auto& r = job_ref(job).results();
    const mofb::core::PointSet& front = front_of(r, which);
    mofb::capi::write_points(out, out_len, num_points, front.values, front.dim, "out", "out_len");
    return MOFB_OK;
  });
}

mofb_status mofb_job_get_metrics(mofb_front_metrics* out, const mofb_job* job, int32_t which) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    const auto& r = job_ref(job).results();
    front_of(r, which);
    const mofb::core::FrontMetrics& m =
        which == MOFB_FRONT_SELECTED ? r.selected_metrics : r.archive_metrics;
    mofb_front_metrics c;
    std::memset(&c, 0, sizeof c);
    c.points = m.points;
    c.has_reference = m.has_reference ? 1 : 0;
    c.reference_size = m.reference_size;
    c.recovered = m.recovered;
    c.hypervolume = m.hypervolume;
    c.igd = m.igd;
    c.igd_plus = m.igd_plus;
    c.eum = m.eum;
    c.mul = m.mul;
    c.sparsity = m.sparsity;
    mofb::capi::write_versioned(out, c, kFrontMetricsSize10, "MOFB_FRONT_METRICS_INIT");
    return MOFB_OK;
  });
}

mofb_status mofb_job_get_hv_reference(double* out, size_t out_len, const mofb_job* job) {
  return guarded(__func__, [&] {
    const auto& r = job_ref(job).results();
    require_array(out, out_len, r.hv_reference.size(), "out", "out_len");
    std::copy(r.hv_reference.begin(), r.hv_reference.end(), out);
    return MOFB_OK;
  });
}

mofb_status mofb_job_export(const mofb_job* job, const char* path, int32_t format) {
  return guarded(__func__, [&] {
    const ExtractionJob& j = job_ref(job);
    require_arg(path, "path");
    if (*path == '\0') fail(MOFB_EINVAL, "path is empty");
    std::string text;
    switch (format) {
      case MOFB_EXPORT_JSON:
        text = mofb::core::results_to_json(j, MOFB_VERSION_STRING);
        break;
      case MOFB_EXPORT_CSV:
        text = mofb::core::results_to_csv(j);
        break;
      case MOFB_EXPORT_HTML: {
        mofb::core::ExplorerOptions options;
        options.library_version = MOFB_VERSION_STRING;
        std::uint64_t trace_steps = 0;
        text = mofb::core::results_to_html(j, options, trace_steps);
        break;
      }
      default:
        fail(MOFB_EINVAL, "format " + std::to_string(format) + " is not a mofb_export_format");
    }
    mofb::core::io::write_file_atomically(path, text);
    return MOFB_OK;
  });
}

}  // extern "C"
