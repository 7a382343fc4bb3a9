// What a user asks of an extraction run, late-bound (docs/extraction.md, "Late binding"): the
// objectives, the weights over them, the utility and the hypervolume reference point. The
// rules of what the values may be are here, so that every front end gets the same checks.
#pragma once

#include <cstddef>
#include <vector>

#include "core/extract/utility.h"
#include "core/pareto/point_set.h"

namespace mofb::core {

struct Preferences {
  std::vector<std::size_t> objectives;  // indices into the environment's objectives
  PointSet weights;                     // over `objectives`
  Utility utility;
  // objectives.size() values, or empty for the default (the environment's, else the
  // coordinate-wise minimum of every estimated discounted return minus 1).
  std::vector<double> hv_reference;
};

// The default weights for a number of objectives: 11 evenly spaced for two, the simplex
// lattice with 4 divisions otherwise.
PointSet default_weights(std::size_t num_objectives);

// Objective indices below reward_dim with no repeats (Error out_of_range / invalid_argument
// naming the index); empty means all of them, and is returned filled in.
std::vector<std::size_t> checked_objectives(std::vector<std::size_t> objectives,
                                            std::size_t reward_dim);

// Error unless `weights` has num_objectives columns, at least one row, every value finite and
// >= 0 and no row all zeros (the message names weights[i]).
void check_weights(const PointSet& weights, std::size_t num_objectives);

// Error(invalid_argument) naming ref[i] unless every value is finite.
void check_hv_reference(const std::vector<double>& ref);

}  // namespace mofb::core
