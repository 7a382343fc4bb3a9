// A running per-coordinate normaliser: (x - mean) / sqrt(var + eps), clipped to +-5, with the
// mean and variance of every vector seen so far (Welford's update, in double, in the order
// the vectors come, so the same data give the same bits). The continuous agent's networks read
// observations and outcome features through one each ([MM]'s norm_obs; hopper's velocities
// reach +-10 where its angles stay within 0.2).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mofb::core {

class RunningNormalizer {
 public:
  RunningNormalizer() = default;
  explicit RunningNormalizer(std::size_t dim);

  std::size_t dim() const { return mean_.size(); }
  std::uint64_t count() const { return count_; }
  void add(const double* x);
  // out[j * stride] = clip((x[j] - mean[j]) / sqrt(var[j] + 1e-8), -5, 5); x itself
  // (unclipped) before the first add. A stride writes into a row of a column-major matrix.
  template <typename Out>
  void apply(const double* x, Out* out, std::ptrdiff_t stride = 1) const;

  // The state, for checkpoints: the count, the means and the sums of squared deviations.
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& squared_deviations() const { return m2_; }
  // Error out_of_range unless both have dim() values; invalid_argument for non-finite values or
  // negative sums of squares.
  void restore(std::uint64_t count, const std::vector<double>& mean,
               const std::vector<double>& squared_deviations);

 private:
  std::uint64_t count_ = 0;
  std::vector<double> mean_, m2_;
};

}  // namespace mofb::core
