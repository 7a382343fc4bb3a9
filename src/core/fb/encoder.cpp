#include "core/fb/encoder.h"

#include <cmath>
#include <string>

#include "core/util/error.h"

namespace mofb::core {

ObsEncoder::ObsEncoder(const FbArchitecture& arch)
    : encoding_(arch.encoding),
      raw_dim_(arch.obs_dim),
      out_dim_(encoded_dim(arch)),
      low_(arch.obs_low),
      high_(arch.obs_high) {
  if (encoding_ == ObsEncoding::one_hot) {
    stride_.assign(raw_dim_, 1);
    for (std::size_t i = raw_dim_; i-- > 1;) {
      stride_[i - 1] = stride_[i] * static_cast<std::size_t>(high_[i] - low_[i] + 1);
    }
  }
}

// `what` is a plain label so that the per-step check in training builds no string unless it
// fails.
void ObsEncoder::check(const double* obs, std::size_t count, const char* what) const {
  for (std::size_t i = 0; i < count * raw_dim_; ++i) {
    if (!std::isfinite(obs[i])) {
      throw Error(ErrorKind::invalid_argument,
                  std::string(what) + "[" + std::to_string(i) + "] is not finite");
    }
  }
  if (encoding_ != ObsEncoding::one_hot) return;
  for (std::size_t r = 0; r < count; ++r) {
    for (std::size_t i = 0; i < raw_dim_; ++i) {
      const double v = obs[r * raw_dim_ + i];
      if (!(v >= low_[i] && v <= high_[i]) || v != std::round(v)) {
        throw Error(ErrorKind::out_of_range,
                    std::string(what) + "[" + std::to_string(r) + "]: coordinate " +
                        std::to_string(i) + " = " + std::to_string(v) +
                        " is not an integer cell in [" + std::to_string(low_[i]) + ", " +
                        std::to_string(high_[i]) + "] of the agent's one-hot layout");
      }
    }
  }
}

bool ObsEncoder::covers(const std::vector<double>& low, const std::vector<double>& high) const {
  if (encoding_ != ObsEncoding::one_hot) return true;
  for (std::size_t i = 0; i < raw_dim_; ++i) {
    if (low[i] < low_[i] || high[i] > high_[i]) return false;
  }
  return true;
}

void ObsEncoder::encode(const double* obs, std::size_t count, nn::Matrix<float>& out,
                        std::size_t first_row) const {
  for (std::size_t r = 0; r < count; ++r) {
    const double* o = obs + r * raw_dim_;
    const auto row = static_cast<Eigen::Index>(first_row + r);
    switch (encoding_) {
      case ObsEncoding::raw:
        for (std::size_t i = 0; i < raw_dim_; ++i) out(row, i) = static_cast<float>(o[i]);
        break;
      case ObsEncoding::scaled:
        for (std::size_t i = 0; i < raw_dim_; ++i) {
          out(row, i) = static_cast<float>((o[i] - low_[i]) / (high_[i] - low_[i]));
        }
        break;
      case ObsEncoding::one_hot: {
        std::size_t cell = 0;
        for (std::size_t i = 0; i < raw_dim_; ++i) {
          const double k = std::round(o[i]);
          if (!(k >= low_[i] && k <= high_[i]) || k != o[i]) {
            throw Error(ErrorKind::out_of_range,
                        "observation coordinate " + std::to_string(i) + " = " +
                            std::to_string(o[i]) + " is not an integer cell in [" +
                            std::to_string(low_[i]) + ", " + std::to_string(high_[i]) +
                            "] of the one-hot layout the agent was trained on");
          }
          cell += static_cast<std::size_t>(k - low_[i]) * stride_[i];
        }
        out.row(row).setZero();
        out(row, static_cast<Eigen::Index>(cell)) = 1.0f;
        break;
      }
    }
  }
}

}  // namespace mofb::core
