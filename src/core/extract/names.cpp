#include "core/extract/names.h"

namespace mofb::core {

const char* strategy_name(CandidateStrategy s) {
  switch (s) {
    case CandidateStrategy::pool_only:
      return "pool_only";
    case CandidateStrategy::pool_plus_gaussian:
      return "pool_plus_gaussian";
    case CandidateStrategy::pool_plus_embedding:
      return "pool_plus_embedding";
    case CandidateStrategy::embedding_only:
      return "embedding_only";
    case CandidateStrategy::adaptive:
      return "adaptive";
  }
  return "?";
}

const char* utility_kind_name(UtilityKind k) {
  switch (k) {
    case UtilityKind::linear:
      return "linear";
    case UtilityKind::chebyshev:
      return "chebyshev";
    case UtilityKind::callback:
      return "callback";
  }
  return "?";
}

const char* normalisation_name(ChebyshevNormalisation n) {
  return n == ChebyshevNormalisation::archive ? "archive" : "all_candidates";
}

const char* phase_name(JobPhase p) {
  switch (p) {
    case JobPhase::idle:
      return "idle";
    case JobPhase::pool:
      return "pool";
    case JobPhase::prescore:
      return "prescore";
    case JobPhase::estimate:
      return "estimate";
    case JobPhase::evaluate:
      return "evaluate";
    case JobPhase::done:
      return "done";
    case JobPhase::search:
      return "search";
  }
  return "?";
}

const char* state_name(JobState s) {
  switch (s) {
    case JobState::idle:
      return "idle";
    case JobState::running:
      return "running";
    case JobState::succeeded:
      return "succeeded";
    case JobState::failed:
      return "failed";
    case JobState::canceled:
      return "canceled";
  }
  return "?";
}

const char* weight_scheme_name(WeightScheme s) {
  switch (s) {
    case WeightScheme::evenly_spaced:
      return "even";
    case WeightScheme::simplex_lattice:
      return "lattice";
    case WeightScheme::random:
      return "random";
  }
  return "?";
}

const char* protocol_name(SelectionProtocol p) {
  return p == SelectionProtocol::paper ? "paper" : "whole_pool";
}

}  // namespace mofb::core
