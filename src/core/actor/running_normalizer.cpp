#include "core/actor/running_normalizer.h"

#include <algorithm>
#include <cmath>

#include "core/util/error.h"

namespace mofb::core {

namespace {
constexpr double kEpsilon = 1e-8;
constexpr double kClip = 5.0;
}  // namespace

RunningNormalizer::RunningNormalizer(std::size_t dim) : mean_(dim, 0.0), m2_(dim, 0.0) {}

void RunningNormalizer::add(const double* x) {
  ++count_;
  const double inverse = 1.0 / static_cast<double>(count_);
  for (std::size_t j = 0; j < mean_.size(); ++j) {
    const double delta = x[j] - mean_[j];
    mean_[j] += delta * inverse;
    m2_[j] += delta * (x[j] - mean_[j]);
  }
}

template <typename Out>
void RunningNormalizer::apply(const double* x, Out* out, std::ptrdiff_t stride) const {
  if (count_ == 0) {
    for (std::size_t j = 0; j < mean_.size(); ++j) out[j * stride] = static_cast<Out>(x[j]);
    return;
  }
  const double inverse = 1.0 / static_cast<double>(count_);
  for (std::size_t j = 0; j < mean_.size(); ++j) {
    const double scaled = (x[j] - mean_[j]) / std::sqrt(m2_[j] * inverse + kEpsilon);
    out[j * stride] = static_cast<Out>(std::clamp(scaled, -kClip, kClip));
  }
}

void RunningNormalizer::restore(std::uint64_t count, const std::vector<double>& mean,
                                const std::vector<double>& squared_deviations) {
  require(mean.size() == dim() && squared_deviations.size() == dim(), ErrorKind::out_of_range,
          "normaliser state of the wrong dimension");
  for (std::size_t j = 0; j < dim(); ++j) {
    require(std::isfinite(mean[j]) && std::isfinite(squared_deviations[j]) &&
                squared_deviations[j] >= 0,
            ErrorKind::invalid_argument, "normaliser state is not finite and non-negative");
  }
  count_ = count;
  mean_ = mean;
  m2_ = squared_deviations;
}

template void RunningNormalizer::apply<float>(const double*, float*, std::ptrdiff_t) const;
template void RunningNormalizer::apply<double>(const double*, double*, std::ptrdiff_t) const;

}  // namespace mofb::core
