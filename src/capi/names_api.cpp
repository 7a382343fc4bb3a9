// mofb_enum_*: the names of the C enums' values. Where the core has the enum, the name is the
// core's (core/extract/names.h, core/fb/config.h), so reports and the C API cannot disagree.
#include <string>
#include <vector>

#include "capi/guard.h"
#include "capi/marshal.h"
#include "core/extract/names.h"
#include "core/fb/config.h"
#include "mofb.h"

using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::require_arg;

namespace {

namespace core = mofb::core;

struct Entry {
  int32_t value;
  const char* name;
};

// The job's enums, named by the core: candidate strategies, phases and states.
const std::vector<Entry>& strategy_entries() {
  static const std::vector<Entry> strategies = {
      {MOFB_CANDIDATES_POOL_ONLY, core::strategy_name(core::CandidateStrategy::pool_only)},
      {MOFB_CANDIDATES_POOL_PLUS_GAUSSIAN,
       core::strategy_name(core::CandidateStrategy::pool_plus_gaussian)},
      {MOFB_CANDIDATES_POOL_PLUS_EMBEDDING,
       core::strategy_name(core::CandidateStrategy::pool_plus_embedding)},
      {MOFB_CANDIDATES_EMBEDDING_ONLY,
       core::strategy_name(core::CandidateStrategy::embedding_only)},
      {MOFB_CANDIDATES_ADAPTIVE, core::strategy_name(core::CandidateStrategy::adaptive)}};
  return strategies;
}

const std::vector<Entry>& phase_entries() {
  static const std::vector<Entry> phases = {
      {MOFB_PHASE_IDLE, core::phase_name(core::JobPhase::idle)},
      {MOFB_PHASE_POOL, core::phase_name(core::JobPhase::pool)},
      {MOFB_PHASE_PRESCORE, core::phase_name(core::JobPhase::prescore)},
      {MOFB_PHASE_ESTIMATE, core::phase_name(core::JobPhase::estimate)},
      {MOFB_PHASE_EVALUATE, core::phase_name(core::JobPhase::evaluate)},
      {MOFB_PHASE_DONE, core::phase_name(core::JobPhase::done)},
      {MOFB_PHASE_SEARCH, core::phase_name(core::JobPhase::search)}};
  return phases;
}

const std::vector<Entry>& state_entries() {
  static const std::vector<Entry> states = {
      {MOFB_JOB_IDLE, core::state_name(core::JobState::idle)},
      {MOFB_JOB_RUNNING, core::state_name(core::JobState::running)},
      {MOFB_JOB_SUCCEEDED, core::state_name(core::JobState::succeeded)},
      {MOFB_JOB_FAILED, core::state_name(core::JobState::failed)},
      {MOFB_JOB_CANCELED, core::state_name(core::JobState::canceled)}};
  return states;
}

// Each kind's values in increasing order.
const std::vector<Entry>* entries_of(int32_t kind) {
  static const std::vector<Entry> schemes = {
      {MOFB_WEIGHTS_EVENLY_SPACED, core::weight_scheme_name(core::WeightScheme::evenly_spaced)},
      {MOFB_WEIGHTS_SIMPLEX_LATTICE, core::weight_scheme_name(core::WeightScheme::simplex_lattice)},
      {MOFB_WEIGHTS_RANDOM, core::weight_scheme_name(core::WeightScheme::random)}};
  static const std::vector<Entry> protocols = {
      {MOFB_PROTOCOL_WHOLE_POOL, core::protocol_name(core::SelectionProtocol::whole_pool)},
      {MOFB_PROTOCOL_PAPER, core::protocol_name(core::SelectionProtocol::paper)}};
  static const std::vector<Entry> normalisations = {
      {MOFB_NORMALISATION_ARCHIVE, core::normalisation_name(core::ChebyshevNormalisation::archive)},
      {MOFB_NORMALISATION_ALL_CANDIDATES,
       core::normalisation_name(core::ChebyshevNormalisation::all_candidates)}};
  static const std::vector<Entry> utilities = {
      {MOFB_UTILITY_LINEAR, core::utility_kind_name(core::UtilityKind::linear)},
      {MOFB_UTILITY_CHEBYSHEV, core::utility_kind_name(core::UtilityKind::chebyshev)}};
  static const std::vector<Entry> encodings = {
      {MOFB_ENCODING_RAW, core::encoding_name(core::ObsEncoding::raw)},
      {MOFB_ENCODING_SCALED, core::encoding_name(core::ObsEncoding::scaled)},
      {MOFB_ENCODING_ONE_HOT, core::encoding_name(core::ObsEncoding::one_hot)}};
  static const std::vector<Entry> formats = {
      {MOFB_EXPORT_JSON, "json"}, {MOFB_EXPORT_CSV, "csv"}, {MOFB_EXPORT_HTML, "html"}};
  static const std::vector<Entry> agent_kinds = {{MOFB_AGENT_DISCRETE, "discrete"},
                                                 {MOFB_AGENT_CONTINUOUS, "continuous"}};
  static const std::vector<Entry> fronts = {{MOFB_FRONT_SELECTED, "selected"},
                                            {MOFB_FRONT_ARCHIVE, "archive"}};
  switch (kind) {
    case MOFB_ENUM_CANDIDATE_STRATEGY:
      return &strategy_entries();
    case MOFB_ENUM_WEIGHT_SCHEME:
      return &schemes;
    case MOFB_ENUM_UTILITY_KIND:
      return &utilities;
    case MOFB_ENUM_OBS_ENCODING:
      return &encodings;
    case MOFB_ENUM_EXPORT_FORMAT:
      return &formats;
    case MOFB_ENUM_JOB_PHASE:
      return &phase_entries();
    case MOFB_ENUM_JOB_STATE:
      return &state_entries();
    case MOFB_ENUM_AGENT_KIND:
      return &agent_kinds;
    case MOFB_ENUM_FRONT_KIND:
      return &fronts;
    case MOFB_ENUM_JOB_PROTOCOL:
      return &protocols;
    case MOFB_ENUM_NORMALISATION:
      return &normalisations;
    default:
      return nullptr;
  }
}

const std::vector<Entry>& known_kind(int32_t kind) {
  const std::vector<Entry>* entries = entries_of(kind);
  if (entries == nullptr)
    fail(MOFB_EINVAL, "kind " + std::to_string(kind) + " is not a mofb_enum_kind");
  return *entries;
}

}  // namespace

extern "C" {

size_t mofb_enum_count(int32_t kind) {
  const std::vector<Entry>* entries = entries_of(kind);
  return entries == nullptr ? 0 : entries->size();
}

mofb_status mofb_enum_entry(int32_t* value_out, const char** name_out, int32_t kind, size_t index) {
  return guarded(__func__, [&] {
    require_arg(value_out, "value_out");
    require_arg(name_out, "name_out");
    const std::vector<Entry>& entries = known_kind(kind);
    if (index >= entries.size()) {
      fail(MOFB_ERANGE, "index " + std::to_string(index) + " is not below the kind's " +
                            std::to_string(entries.size()) + " values");
    }
    *value_out = entries[index].value;
    *name_out = entries[index].name;
    return MOFB_OK;
  });
}

mofb_status mofb_enum_name(const char** out, int32_t kind, int32_t value) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    for (const Entry& e : known_kind(kind)) {
      if (e.value == value) {
        *out = e.name;
        return MOFB_OK;
      }
    }
    fail(MOFB_EINVAL,
         "value " + std::to_string(value) + " has no name in kind " + std::to_string(kind));
  });
}

mofb_status mofb_enum_value(int32_t* out, int32_t kind, const char* name) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    require_arg(name, "name");
    const std::vector<Entry>& entries = known_kind(kind);
    std::string known;
    for (const Entry& e : entries) {
      if (std::string(name) == e.name) {
        *out = e.value;
        return MOFB_OK;
      }
      known += std::string(known.empty() ? "" : ", ") + e.name;
    }
    fail(MOFB_ENOTFOUND, "'" + std::string(name) + "' is not one of " + known);
  });
}

}  // extern "C"
