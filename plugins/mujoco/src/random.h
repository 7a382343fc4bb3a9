// The reset noise's generator: SplitMix64 (Steele, Lea and Flood 2014), so that an episode
// depends on its seed alone, bit for bit, whatever else the process draws. It is not numpy's
// generator: MO-Gymnasium's episodes are matched in distribution, not draw for draw.
#pragma once

#include <cmath>
#include <cstdint>

namespace mofb::mujoco {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  // In [0, 1), on the grid of multiples of 2^-53 (the top 53 bits of one draw).
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  // low + (high - low) * U[0, 1), as numpy's uniform(low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform01(); }

  // N(0, 1) by Box-Muller; each pair of uniforms gives two normals, the second kept for the
  // next call.
  double standard_normal() {
    if (has_spare_normal_) {
      has_spare_normal_ = false;
      return spare_normal_;
    }
    const double u1 = 1.0 - uniform01();  // in (0, 1]: the logarithm stays finite
    const double u2 = uniform01();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = kTwoPi * u2;
    spare_normal_ = radius * std::sin(angle);
    has_spare_normal_ = true;
    return radius * std::cos(angle);
  }

 private:
  static constexpr double kTwoPi = 6.283185307179586476925286766559;

  std::uint64_t state_;
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace mofb::mujoco
