// The one spelling of every enumerated extraction option and state: reports (report.h), the
// front explorer and, through the C API's mofb_enum_name / mofb_enum_value, the CLI and the
// Python package all use these, so that a name one of them writes is a name the others read.
#pragma once

#include "core/extract/candidates.h"
#include "core/extract/job.h"
#include "core/extract/protocols.h"
#include "core/extract/utility.h"
#include "core/pareto/weights.h"

namespace mofb::core {

const char* strategy_name(CandidateStrategy s);            // "pool_only", "pool_plus_gaussian", ...
const char* utility_kind_name(UtilityKind k);              // "linear", "chebyshev", "callback"
const char* normalisation_name(ChebyshevNormalisation n);  // "archive", "all_candidates"
const char* phase_name(JobPhase p);                        // "idle", "pool", ..., "search"
const char* state_name(JobState s);                        // "idle", "running", ..., "canceled"
const char* weight_scheme_name(WeightScheme s);            // "even", "lattice", "random"
const char* protocol_name(SelectionProtocol p);            // "whole_pool", "paper"

}  // namespace mofb::core
