// Serialisation of an extraction job's results: JSON (everything) and CSV (one row per weight).
#pragma once

#include <string>

#include "core/extract/job.h"

namespace mofb::core {

// `library_version` names the library that wrote it (the core does not know its own version:
// the C layer passes it in).
std::string results_to_json(const ExtractionJob& job, const std::string& library_version);
std::string results_to_csv(const ExtractionJob& job);
// One front's metrics as a JSON object: every metric of FrontMetrics by its name, null for a
// metric without a value (NaN: no reference front). The one serialiser of metrics: reports,
// the C API (mofb_front_metrics_json) and through it the CLI and the Python package.
std::string front_metrics_to_json(const FrontMetrics& metrics);

}  // namespace mofb::core
