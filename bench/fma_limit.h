// The arithmetic limit of the cores: register-only loops of independent fused multiply-adds
// (AVX2 and AVX-512, FP32) and of AVX-512 BF16 dot products, on 1..N threads at once. No
// memory traffic, no dependences between the accumulators beyond each one's own chain, so the
// loops run at the FMA units' throughput: what no GEMM can beat, and what every other figure
// of bench/README.md is a share of. Shared by mofb_bench_gemm_peak and mofb_bench_fb_updates.
//
// Each kernel is compiled for its instruction set with a target attribute and run only when
// the CPU reports it (__builtin_cpu_supports), so the benchmark itself runs on any x86-64.
#pragma once

#include <immintrin.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

namespace mofb_bench {

enum class LimitKind { avx2_fma_fp32, avx512_fma_fp32, avx512_bf16_dot };

inline const char* limit_name(LimitKind kind) {
  switch (kind) {
    case LimitKind::avx2_fma_fp32:
      return "avx2_fma_fp32";
    case LimitKind::avx512_fma_fp32:
      return "avx512_fma_fp32";
    case LimitKind::avx512_bf16_dot:
      return "avx512_bf16_dot";
  }
  return "?";
}

inline bool limit_supported(LimitKind kind) {
  __builtin_cpu_init();
  switch (kind) {
    case LimitKind::avx2_fma_fp32:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case LimitKind::avx512_fma_fp32:
      return __builtin_cpu_supports("avx512f");
    case LimitKind::avx512_bf16_dot:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bf16");
  }
  return false;
}

// Ten (AVX2: 16 registers) or sixteen (AVX-512: 32 registers) accumulators: more chains than
// FMA latency x ports on current cores, so the loop is throughput-bound. Returns the FLOPs.
__attribute__((target("avx2,fma"))) inline double avx2_fma_loop(std::int64_t iterations,
                                                                float* sink) {
  __m256 acc[10];
  for (int j = 0; j < 10; ++j) acc[j] = _mm256_set1_ps(0.001f * static_cast<float>(j));
  const __m256 a = _mm256_set1_ps(0.999999f), b = _mm256_set1_ps(1e-7f);
  for (std::int64_t i = 0; i < iterations; ++i) {
    // Unrolled, so that the accumulators live in registers rather than in memory.
#pragma GCC unroll 16
    for (int j = 0; j < 10; ++j) acc[j] = _mm256_fmadd_ps(acc[j], a, b);
  }
  __m256 total = acc[0];
  for (int j = 1; j < 10; ++j) total = _mm256_add_ps(total, acc[j]);
  _mm256_storeu_ps(sink, total);
  return static_cast<double>(iterations) * 10 * 8 * 2;
}

__attribute__((target("avx512f"))) inline double avx512_fma_loop(std::int64_t iterations,
                                                                 float* sink) {
  __m512 acc[16];
  for (int j = 0; j < 16; ++j) acc[j] = _mm512_set1_ps(0.001f * static_cast<float>(j));
  const __m512 a = _mm512_set1_ps(0.999999f), b = _mm512_set1_ps(1e-7f);
  for (std::int64_t i = 0; i < iterations; ++i) {
    // Unrolled, so that the accumulators live in registers rather than in memory.
#pragma GCC unroll 16
    for (int j = 0; j < 16; ++j) acc[j] = _mm512_fmadd_ps(acc[j], a, b);
  }
  __m512 total = acc[0];
  for (int j = 1; j < 16; ++j) total = _mm512_add_ps(total, acc[j]);
  _mm512_storeu_ps(sink, total);
  return static_cast<double>(iterations) * 16 * 16 * 2;
}

// vdpbf16ps: per FP32 lane, two BF16 products added to the accumulator (4 FLOPs per lane).
__attribute__((target("avx512f,avx512bf16"))) inline double avx512_bf16_loop(
    std::int64_t iterations, float* sink) {
  __m512 acc[16];
  for (int j = 0; j < 16; ++j) acc[j] = _mm512_set1_ps(0.001f * static_cast<float>(j));
  const __m512bh a = _mm512_cvtne2ps_pbh(_mm512_set1_ps(0.5f), _mm512_set1_ps(0.25f));
  const __m512bh b = _mm512_cvtne2ps_pbh(_mm512_set1_ps(1e-3f), _mm512_set1_ps(2e-3f));
  for (std::int64_t i = 0; i < iterations; ++i) {
    // Unrolled, so that the accumulators live in registers rather than in memory.
#pragma GCC unroll 16
    for (int j = 0; j < 16; ++j) acc[j] = _mm512_dpbf16_ps(acc[j], a, b);
  }
  __m512 total = acc[0];
  for (int j = 1; j < 16; ++j) total = _mm512_add_ps(total, acc[j]);
  _mm512_storeu_ps(sink, total);
  return static_cast<double>(iterations) * 16 * 16 * 4;
}

inline double run_limit_loop(LimitKind kind, std::int64_t iterations, float* sink) {
  switch (kind) {
    case LimitKind::avx2_fma_fp32:
      return avx2_fma_loop(iterations, sink);
    case LimitKind::avx512_fma_fp32:
      return avx512_fma_loop(iterations, sink);
    case LimitKind::avx512_bf16_dot:
      return avx512_bf16_loop(iterations, sink);
  }
  return 0;
}

// GFLOP/s of `threads` threads running the loop at once for about `seconds`, best of
// `batches`; 0 when the CPU lacks the instructions.
inline double measure_limit(LimitKind kind, int threads, double seconds, int batches) {
  if (!limit_supported(kind)) return 0;
  using Clock = std::chrono::steady_clock;
  // Calibrate the iteration count on one thread.
  std::int64_t iterations = 1 << 16;
  float sink[16];
  for (;;) {
    const auto start = Clock::now();
    run_limit_loop(kind, iterations, sink);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (elapsed > seconds / 8) {
      iterations = static_cast<std::int64_t>(static_cast<double>(iterations) * seconds / elapsed);
      break;
    }
    iterations *= 2;
  }
  double best = 0;
  for (int batch = 0; batch < batches; ++batch) {
    std::atomic<int> ready{0};
    std::atomic<bool> go{false};
    std::vector<double> flops(static_cast<std::size_t>(threads), 0.0);
    std::vector<std::vector<float>> sinks(static_cast<std::size_t>(threads),
                                          std::vector<float>(16));
    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t) {
      workers.emplace_back([&, t] {
        ready.fetch_add(1);
        while (!go.load()) {
        }
        flops[t] = run_limit_loop(kind, iterations, sinks[t].data());
      });
    }
    while (ready.load() < threads) {
    }
    const auto start = Clock::now();
    go.store(true);
    for (auto& w : workers) w.join();
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    double total = 0;
    for (const double f : flops) total += f;
    if (total / elapsed / 1e9 > best) best = total / elapsed / 1e9;
  }
  return best;
}

}  // namespace mofb_bench
