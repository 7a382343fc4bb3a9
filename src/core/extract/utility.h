// Utilities that score a vector return under a preference weight: how an extraction job picks,
// for each weight, the candidate latent whose estimated return it values most.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "core/pareto/point_set.h"

namespace mofb::core {

enum class UtilityKind {
  linear,     // w . R
  chebyshev,  // -max_i w_i |z*_i - R_i| / s_i with a reference (utopia) point z* and scales s
  callback    // the caller's function
};

// What an automatic Chebyshev utility is normalised over (ExtractionConfig::normalisation).
enum class ChebyshevNormalisation {
  archive,        // the ideal and nadir of the non-dominated returns (default)
  all_candidates  // the best and worst of every return (1.0)
};

// returns[objectives[k]] for each k: a return over every reward component, seen over the
// objectives a job scores.
std::vector<double> project(const std::vector<double>& returns,
                            const std::vector<std::size_t>& objectives);

// The per-objective best and worst values that Utility::resolved normalises with, over the
// returns (one row per candidate, duplicates allowed) by `normalisation`.
void normalisation_bounds(const PointSet& returns, ChebyshevNormalisation normalisation,
                          std::vector<double>& best, std::vector<double>& worst);

// f(returns, weight, dim): both arrays hold dim values over the job's objectives. Must be
// thread-safe if the job runs on several threads (it is only called from the selecting
// thread; see ExtractionJob).
using UtilityFn =
    std::function<double(const double* returns, const double* weight, std::size_t dim)>;

class Utility {
 public:
  Utility() = default;  // linear
  static Utility linear();
  // reference.size() must be the number of objectives scored, or 0 for the automatic
  // reference: the utopia point of the candidates (see resolved()). Every value must be finite
  // (Error invalid_argument naming reference[i]).
  static Utility chebyshev(std::vector<double> reference);
  static Utility callback(UtilityFn fn);

  UtilityKind kind() const { return kind_; }
  // A Chebyshev utility without a reference point becomes the normalised one over the returns
  // it will compare: z* = their best value of each objective plus 1% of its range (so that no
  // return sits on it), s_i = the range (best minus worst, or 1 if they are equal), so that a
  // weight trades objectives in proportion to their spread, whatever their units. Any other
  // utility is returned unchanged.
  Utility resolved(const std::vector<double>& best, const std::vector<double>& worst) const;
  const std::vector<double>& reference() const { return reference_; }
  // The resolved automatic reference's per-objective scales (empty = 1).
  const std::vector<double>& scale() const { return scale_; }

  // Throws Error(out_of_range) unless a Chebyshev reference point has dim values.
  void check(std::size_t dim) const;
  // The utility of `returns` (after check(dim)); Error(callback) if a callback returns a
  // non-finite value.
  double operator()(const double* returns, const double* weight, std::size_t dim) const;

 private:
  UtilityKind kind_ = UtilityKind::linear;
  std::vector<double> reference_;
  std::vector<double> scale_;  // empty = 1
  UtilityFn fn_;
};

}  // namespace mofb::core
