// Observation encoders: raw observations (double) to network inputs (float).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/fb/config.h"
#include "core/nn/mlp.h"

namespace mofb::core {

class ObsEncoder {
 public:
  ObsEncoder() = default;
  explicit ObsEncoder(const FbArchitecture& arch);

  std::size_t input_dim() const { return raw_dim_; }
  std::size_t output_dim() const { return out_dim_; }

  // Encodes `count` observations (raw_dim doubles each, row by row) into rows of `out`
  // starting at row `first_row`; `out` must have output_dim() columns. Throws
  // Error(out_of_range) when a one-hot coordinate falls outside the training layout.
  void encode(const double* obs, std::size_t count, nn::Matrix<float>& out,
              std::size_t first_row = 0) const;

  // Throws Error naming the value if a row of `obs` cannot be encoded: invalid_argument for a
  // value that is not finite (`what`[i], i the flat index), out_of_range for a one-hot
  // coordinate outside the layout (`what`[row]); writes nothing.
  void check(const double* obs, std::size_t count, const char* what) const;

  // Whether every observation inside the box [low, high] can be encoded.
  bool covers(const std::vector<double>& low, const std::vector<double>& high) const;

 private:
  ObsEncoding encoding_ = ObsEncoding::raw;
  std::size_t raw_dim_ = 0;
  std::size_t out_dim_ = 0;
  std::vector<double> low_, high_;
  std::vector<std::size_t> stride_;  // one-hot: cell index = sum (coord - low) * stride
};

}  // namespace mofb::core
