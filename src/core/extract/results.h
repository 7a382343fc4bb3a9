// What an extraction run produces: each weight's choice, the fronts and their metrics.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/extract/waypoints.h"
#include "core/pareto/point_set.h"

namespace mofb::core {

// Quality of one front against the environment's reference front (undiscounted returns for
// recovery, IGD, EUM and MUL; gamma-discounted returns for the hypervolume).
struct FrontMetrics {
  std::size_t points = 0;
  bool has_reference = false;
  std::size_t reference_size = 0;
  std::size_t recovered = 0;
  double hypervolume = 0.0;
  double igd = 0.0, igd_plus = 0.0;  // against the reference front (NaN without one)
  double eum = 0.0;                  // mean over the job's weights of max_front w . R
  double mul = 0.0;                  // maximum utility loss against the reference (NaN without)
  double sparsity = 0.0;
};

struct ExtractionResults {
  PointSet weights;  // over objectives
  std::vector<std::size_t> objectives;
  std::vector<std::size_t> selected;   // candidate index per weight
  std::vector<double> latents;         // weights x d (a composite's: its last hop's)
  std::vector<CandidateRoute> routes;  // per weight: the hops before it (empty: pi_z alone)
  std::vector<double> estimated;       // weights x reward_dim, undiscounted estimates
  std::vector<double> evaluated;       // weights x reward_dim, undiscounted evaluations
  std::vector<double> evaluated_discounted;
  PointSet selected_front, archive_front;  // undiscounted, over objectives
  FrontMetrics selected_metrics, archive_metrics;
  std::vector<double> hv_reference;
  PointSet reference_front;     // the environment's (undiscounted), if it has one
  std::uint64_t env_steps = 0;  // of that run
  double seconds = 0.0;
  // When every weight chose from one list: its candidates, one per distinct estimate (the
  // lowest index), ascending; empty when each weight had its own list (per-weight reward
  // embeddings, subsets, two-stage top-k).
  std::vector<std::size_t> shared_choices;
};

}  // namespace mofb::core
