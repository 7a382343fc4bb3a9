#include "core/extract/utility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/pareto/dominance.h"
#include "core/util/error.h"

namespace mofb::core {

Utility Utility::linear() { return Utility(); }

Utility Utility::chebyshev(std::vector<double> reference) {
  for (std::size_t i = 0; i < reference.size(); ++i) {
    require(std::isfinite(reference[i]), ErrorKind::invalid_argument,
            "reference[" + std::to_string(i) + "] is not finite");
  }
  Utility u;
  u.kind_ = UtilityKind::chebyshev;
  u.reference_ = std::move(reference);
  return u;
}

Utility Utility::callback(UtilityFn fn) {
  Utility u;
  u.kind_ = UtilityKind::callback;
  u.fn_ = std::move(fn);
  return u;
}

Utility Utility::resolved(const std::vector<double>& best, const std::vector<double>& worst) const {
  if (kind_ != UtilityKind::chebyshev || !reference_.empty()) return *this;
  Utility u;  // not chebyshev(best): that checks a caller's point, this one is derived
  u.kind_ = UtilityKind::chebyshev;
  u.reference_ = best;
  u.scale_.resize(best.size());
  for (std::size_t i = 0; i < best.size(); ++i) {
    const double range = best[i] - worst[i];
    u.scale_[i] = range > 0 ? range : 1.0;
    u.reference_[i] = best[i] + 0.01 * u.scale_[i];
  }
  return u;
}

void normalisation_bounds(const PointSet& returns, ChebyshevNormalisation normalisation,
                          std::vector<double>& best, std::vector<double>& worst) {
  const std::size_t dim = returns.dim;
  // Candidates often share returns (many latents, few distinct policies): the distinct rows
  // keep the non-dominated filter, quadratic in its input, cheap.
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < returns.size(); ++i)
    rows.emplace_back(returns.point(i), returns.point(i) + dim);
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  PointSet basis(dim);
  for (const auto& p : rows) basis.push_back(p.data());
  if (normalisation == ChebyshevNormalisation::archive) basis = nondominated(basis);
  best.assign(dim, -std::numeric_limits<double>::infinity());
  worst.assign(dim, std::numeric_limits<double>::infinity());
  for (std::size_t j = 0; j < basis.size(); ++j) {
    for (std::size_t k = 0; k < dim; ++k) {
      best[k] = std::max(best[k], basis.point(j)[k]);
      worst[k] = std::min(worst[k], basis.point(j)[k]);
    }
  }
}

void Utility::check(std::size_t dim) const {
  if (kind_ == UtilityKind::chebyshev && !reference_.empty() && reference_.size() != dim) {
    throw Error(ErrorKind::out_of_range, "the Chebyshev reference point has " +
                                             std::to_string(reference_.size()) + " values for " +
                                             std::to_string(dim) + " objectives");
  }
  if (kind_ == UtilityKind::callback && !fn_) {
    throw Error(ErrorKind::invalid_argument, "the utility callback is empty");
  }
}

double Utility::operator()(const double* returns, const double* weight, std::size_t dim) const {
  switch (kind_) {
    case UtilityKind::linear: {
      double sum = 0.0;
      for (std::size_t i = 0; i < dim; ++i) sum += weight[i] * returns[i];
      return sum;
    }
    case UtilityKind::chebyshev: {
      double worst = 0.0;
      for (std::size_t i = 0; i < dim; ++i) {
        const double gap = std::fabs(reference_[i] - returns[i]);
        worst = std::max(worst, weight[i] * (scale_.empty() ? gap : gap / scale_[i]));
      }
      return -worst;
    }
    case UtilityKind::callback: {
      const double value = fn_(returns, weight, dim);
      if (!std::isfinite(value)) {
        throw Error(ErrorKind::callback, "the utility callback returned a non-finite value");
      }
      return value;
    }
  }
  throw Error(ErrorKind::internal, "unknown utility kind");
}

std::vector<double> project(const std::vector<double>& returns,
                            const std::vector<std::size_t>& objectives) {
  std::vector<double> out(objectives.size());
  for (std::size_t k = 0; k < objectives.size(); ++k) out[k] = returns[objectives[k]];
  return out;
}

}  // namespace mofb::core
