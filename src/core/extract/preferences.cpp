#include "core/extract/preferences.h"

#include <cmath>
#include <string>
#include <utility>

#include "core/pareto/weights.h"
#include "core/util/error.h"

namespace mofb::core {

PointSet default_weights(std::size_t num_objectives) {
  if (num_objectives == 1) return PointSet(1, {1.0});
  if (num_objectives == 2) return evenly_spaced_weights(11);
  return simplex_lattice(num_objectives, 4);
}

std::vector<std::size_t> checked_objectives(std::vector<std::size_t> objectives,
                                            std::size_t reward_dim) {
  if (objectives.empty()) {
    for (std::size_t j = 0; j < reward_dim; ++j) objectives.push_back(j);
  }
  for (std::size_t k = 0; k < objectives.size(); ++k) {
    require(objectives[k] < reward_dim, ErrorKind::out_of_range,
            "objective index " + std::to_string(objectives[k]) + " (position " + std::to_string(k) +
                ") is not below the environment's " + std::to_string(reward_dim) + " objectives");
    for (std::size_t m = 0; m < k; ++m) {
      require(objectives[m] != objectives[k], ErrorKind::invalid_argument,
              "objective index " + std::to_string(objectives[k]) + " is repeated");
    }
  }
  return objectives;
}

void check_weights(const PointSet& weights, std::size_t num_objectives) {
  require(weights.dim == num_objectives, ErrorKind::out_of_range,
          "the weights have " + std::to_string(weights.dim) + " columns for " +
              std::to_string(num_objectives) + " objectives");
  require(!weights.empty(), ErrorKind::out_of_range, "no weights");
  for (std::size_t i = 0; i < weights.size(); ++i) {
    double sum = 0.0;
    for (std::size_t k = 0; k < weights.dim; ++k) {
      const double w = weights.point(i)[k];
      if (!std::isfinite(w) || w < 0.0) {
        throw Error(ErrorKind::invalid_argument,
                    "weights[" + std::to_string(i * weights.dim + k) + "] is " +
                        (std::isfinite(w) ? "negative" : "not finite") + " (weight " +
                        std::to_string(i) + ", objective " + std::to_string(k) + ")");
      }
      sum += w;
    }
    require(sum > 0.0, ErrorKind::invalid_argument,
            "weight " + std::to_string(i) + " is all zeros");
  }
}

void check_hv_reference(const std::vector<double>& ref) {
  for (std::size_t i = 0; i < ref.size(); ++i) {
    require(std::isfinite(ref[i]), ErrorKind::invalid_argument,
            "ref[" + std::to_string(i) + "] is not finite (the hypervolume reference point)");
  }
}

}  // namespace mofb::core
