// mofb_job_options_apply_protocol and mofb_front_metrics_json: the protocol presets and the
// metrics' serialisation, which the front ends take from the core instead of spelling their
// own (core/extract/protocols.h, core/extract/report.h).
#include <cstring>
#include <string>

#include "capi/guard.h"
#include "capi/marshal.h"
#include "core/extract/protocols.h"
#include "core/extract/report.h"
#include "mofb.h"

using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::require_arg;

namespace {

namespace core = mofb::core;
constexpr std::size_t kJobOptionsSize10 = mofb::capi::abi10::kJobOptions;
constexpr std::size_t kFrontMetricsSize10 = mofb::capi::abi10::kFrontMetrics;

}  // namespace

mofb_status mofb_job_options_apply_protocol(mofb_job_options* opts, int32_t protocol) {
  return guarded(__func__, [&] {
    require_arg(opts, "opts");
    core::SelectionProtocol p{};
    switch (protocol) {
      case MOFB_PROTOCOL_WHOLE_POOL:
        p = core::SelectionProtocol::whole_pool;
        break;
      case MOFB_PROTOCOL_PAPER:
        p = core::SelectionProtocol::paper;
        break;
      default:
        fail(MOFB_EINVAL, "protocol " + std::to_string(protocol) + " is not a mofb_job_protocol");
    }
    mofb_job_options o = MOFB_JOB_OPTIONS_INIT;
    mofb::capi::read_versioned(o, opts, kJobOptionsSize10, "opts");
    core::ExtractionConfig c;
    c.subset_size = o.subset_size;
    c.episodes_per_candidate = o.episodes_per_candidate;
    c.eval_episodes = o.eval_episodes;
    core::apply_protocol(c, p);
    o.subset_size = static_cast<uint32_t>(c.subset_size);
    o.episodes_per_candidate = static_cast<uint32_t>(c.episodes_per_candidate);
    o.eval_episodes = static_cast<uint32_t>(c.eval_episodes);
    mofb::capi::write_versioned(opts, o, kJobOptionsSize10, "MOFB_JOB_OPTIONS_INIT");
    return MOFB_OK;
  });
}

mofb_status mofb_front_metrics_json(char* out, size_t out_len, size_t* length_out,
                                    const mofb_front_metrics* metrics) {
  return guarded(__func__, [&] {
    require_arg(length_out, "length_out");
    require_arg(metrics, "metrics");
    if (out == nullptr && out_len != 0) fail(MOFB_EINVAL, "out is NULL and out_len is not 0");
    mofb_front_metrics m = MOFB_FRONT_METRICS_INIT;
    mofb::capi::read_versioned(m, metrics, kFrontMetricsSize10, "metrics");
    core::FrontMetrics f;
    f.points = m.points;
    f.has_reference = m.has_reference != 0;
    f.reference_size = m.reference_size;
    f.recovered = m.recovered;
    f.hypervolume = m.hypervolume;
    f.igd = m.igd;
    f.igd_plus = m.igd_plus;
    f.eum = m.eum;
    f.mul = m.mul;
    f.sparsity = m.sparsity;
    const std::string text = core::front_metrics_to_json(f);
    *length_out = text.size();
    if (out == nullptr) return MOFB_OK;
    if (out_len <= text.size()) {
      fail(MOFB_ERANGE, "out_len is " + std::to_string(out_len) + ", the JSON needs " +
                            std::to_string(text.size() + 1) + " bytes with its NUL");
    }
    std::memcpy(out, text.c_str(), text.size() + 1);
    return MOFB_OK;
  });
}
