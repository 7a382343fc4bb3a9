#include "core/extract/job_config.h"

#include <cmath>
#include <string>

#include "core/util/error.h"

namespace mofb::core {

void validate(const ExtractionConfig& c) {
  const bool uses_pool = c.strategy != CandidateStrategy::embedding_only;
  require(!uses_pool || c.pool.pool_size != 0, ErrorKind::out_of_range,
          "pool_size is 0: the candidate pool would be empty");
  require(c.pool.episodes != 0, ErrorKind::out_of_range, "pool_episodes is 0");
  require(c.episodes_per_candidate != 0, ErrorKind::out_of_range, "episodes_per_candidate is 0");
  require(c.eval_episodes != 0, ErrorKind::out_of_range, "eval_episodes is 0");
  require(c.prescore_horizon == 0 || c.top_k != 0, ErrorKind::out_of_range,
          "top_k is 0 with two-stage prescoring");
  require(std::isfinite(c.pool.epsilon) && c.pool.epsilon >= 0.0 && c.pool.epsilon <= 1.0,
          ErrorKind::invalid_argument, "pool_epsilon must be in [0, 1]");
  require(std::isfinite(c.gamma) && c.gamma > 0.0 && c.gamma <= 1.0, ErrorKind::invalid_argument,
          "gamma must be in (0, 1]");
  require(std::isfinite(c.tolerance) && c.tolerance >= 0.0, ErrorKind::invalid_argument,
          "match_tolerance must be finite and >= 0");
  // The search's settings are checked whatever the strategy, so that a bad value never passes
  // silently; only the adaptive strategy uses them.
  const AdaptiveSearchSpec& a = c.search;
  require(a.parents >= 1 && a.children >= 1, ErrorKind::out_of_range,
          "the adaptive search needs at least one parent per weight (search_parents) and one "
          "child per parent (search_children)");
  require(std::isfinite(a.initial_step) && std::isfinite(a.min_step) && a.min_step > 0.0 &&
              a.initial_step >= a.min_step,
          ErrorKind::invalid_argument, [&] {
            return "the adaptive search's step sizes (search_initial_step " +
                   std::to_string(a.initial_step) + ", search_min_step " +
                   std::to_string(a.min_step) +
                   ") must be finite with 0 < min_step <= initial_step";
          });
  require(std::isfinite(a.grow) && a.grow >= 1.0 && std::isfinite(a.shrink) && a.shrink > 0.0 &&
              a.shrink < 1.0,
          ErrorKind::invalid_argument,
          "the adaptive search's step factors must be grow >= 1 and 0 < shrink < 1");
  const WaypointSpec& w = c.waypoints;
  require(std::isfinite(w.max_hop) && w.max_hop >= 0.0, ErrorKind::invalid_argument,
          "waypoint_max_hop must be finite and >= 0 (0 = no waypoint candidates)");
  require(std::isfinite(w.radius) && w.radius >= 0.0, ErrorKind::invalid_argument,
          "waypoint_radius must be finite and >= 0 (0 = observations equal)");
  const double restarts = c.pool.restart_ratio;
  require(std::isfinite(restarts) && restarts >= 0.0 && restarts <= 1.0,
          ErrorKind::invalid_argument, "pool_restart_ratio must be in [0, 1]");
  if (c.strategy == CandidateStrategy::adaptive) {
    require(c.subset_size == 0, ErrorKind::invalid_argument,
            "subset_size (the paper's per-weight subsets) does not combine with the adaptive "
            "strategy, which searches around every weight's best candidates");
    require(c.prescore_horizon == 0, ErrorKind::invalid_argument,
            "prescore_horizon (two-stage estimation) does not combine with the adaptive strategy");
  }
}

}  // namespace mofb::core
