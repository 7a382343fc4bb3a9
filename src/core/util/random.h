// Deterministic, counter-based random numbers.
//
// Every random stream in libmofb is derived from (seed, purpose, index), so results do not
// depend on the order in which work is scheduled or on the thread count. The standard
// library's distributions are implementation-defined (libstdc++ and libc++ differ), so bit
// reproducibility across platforms needs our own: a SplitMix64 finaliser used as a keyed hash
// of a 64-bit counter (the "counter-based" construction of Salmon et al., SC'11, with
// SplitMix64's mixer standing in for Philox's rounds). It is small, fast and passes BigCrush
// when used this way (Steele, Lea & Flood, OOPSLA'14).
#pragma once

#include <cmath>
#include <cstdint>

namespace mofb::core {

// SplitMix64's output function: a bijective 64-bit mixer.
inline std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// A stream of random numbers identified by (seed, purpose, index). Copyable; two streams with
// the same identity produce the same values.
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::uint64_t purpose, std::uint64_t index = 0) noexcept
      : key_(mix64(mix64(mix64(seed) ^ purpose) ^ index)) {}

  // The next uniformly distributed 64-bit value.
  std::uint64_t next_u64() noexcept { return mix64(key_ ^ mix64(counter_++)); }

  // Uniform on [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  // Uniform on (0, 1]: safe to take the logarithm of.
  double uniform_open_zero() noexcept { return 1.0 - uniform(); }

  // Exponential(1).
  double exponential() noexcept { return -std::log(uniform_open_zero()); }

  // Standard normal (Box-Muller; one value per call, so the stream position is predictable).
  double normal() noexcept {
    const double r = std::sqrt(-2.0 * std::log(uniform_open_zero()));
    return r * std::cos(2.0 * 3.14159265358979323846 * uniform());
  }

  // Uniform integer in [0, n) for n >= 1 (Lemire's multiply-shift; bias below 2^-64 * n).
  std::uint64_t below(std::uint64_t n) noexcept {
    return static_cast<std::uint64_t>((static_cast<unsigned __int128>(next_u64()) * n) >> 64);
  }

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

// Purposes of random streams; each subsystem uses its own so that streams never collide.
enum RandomPurpose : std::uint64_t {
  kPurposeWeights = 1,
  kPurposeNetworkInit = 2,        // index: which network
  kPurposeReplaySample = 3,       // index: update number
  kPurposeTrainingLatent = 4,     // index: update number
  kPurposeCollection = 5,         // index: 0 (one stream for the whole collection loop)
  kPurposePoolRollout = 6,        // index: pool rollout episode
  kPurposeGaussianCandidate = 7,  // index: 0
  kPurposeEpisodeSeed = 8,        // index: 0 estimation, 1 evaluation, 2 prescoring
  kPurposeSelectionSubset = 9,    // index: weight (the paper's per-weight candidate subsets)
  kPurposeAdaptiveSearch = 10,    // index: search generation
  kPurposeMazeLayout = 11,        // index: generation attempt (core/env/maze.h)
  kPurposeEnvReset = 12,          // seed: the reset's; index 0 Mountain Car's start, 1 Resource
                                  // Gathering's enemy encounters
  kPurposeHindsightGoal = 13,     // index: update number (which rows, and their offsets)
  kPurposeRestart = 14,           // index: episode number (whether it returns, and where)
  kPurposePoolRestart = 15,       // index: pool rollout episode (whether it returns, and where)
  kPurposeTargetNoise = 16,       // index: update number (the continuous agent's TD3 noise)
};

}  // namespace mofb::core
