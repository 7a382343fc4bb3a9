// Serialisation of an extraction job's results: JSON (everything) and CSV (one row per weight).
#pragma once

#include <string>

#include "core/extract/job.h"

namespace mofb::core {

// `library_version` names the library that wrote it (the core does not know its own version:
// the C layer passes it in).
std::string results_to_json(const ExtractionJob& job, const std::string& library_version);
std::string results_to_csv(const ExtractionJob& job);

}  // namespace mofb::core
