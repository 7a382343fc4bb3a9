// Single-precision GEMM throughput through the library's own path: Eigen products of
// column-major float matrices with EIGEN_USE_BLAS (defined for every target linking
// mofb_core), i.e. OpenBLAS sgemm. Square sizes 256..2048 with 1 and 2 OpenBLAS threads.
//
// Usage: mofb_bench_gemm_peak [seconds_per_batch=0.4] [batches=5]
//
// For each (size, threads) the product C = A * B (C.noalias() = A * B, which Eigen hands to
// sgemm with beta = 0) is repeated in `batches` timed batches of at least seconds_per_batch
// each; the table prints the median and the best batch in GFLOP/s (2 n^3 flops per product).
// The last lines are machine-readable:
//   peak threads=1 gflops=<best over sizes> size=<n>
//   peak threads=2 gflops=<best over sizes> size=<n>
// "best" is the fastest batch, so a busy machine lowers it and the share of peak computed
// against it is conservative (a too-low peak would flatter the ratio).
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

extern "C" {
void openblas_set_num_threads(int num_threads);
int openblas_get_num_threads(void);
char* openblas_get_config(void);
char* openblas_get_corename(void);
}

namespace {

using Clock = std::chrono::steady_clock;

struct Result {
  double median = 0, best = 0;
};

Result measure(int n, double seconds_per_batch, int batches) {
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n);
  Eigen::MatrixXf b = Eigen::MatrixXf::Random(n, n);
  Eigen::MatrixXf c(n, n);
  const double flops = 2.0 * n * static_cast<double>(n) * n;
  // Warm up (thread start-up, page faults, OpenBLAS buffers).
  for (int i = 0; i < 2; ++i) c.noalias() = a * b;
  std::vector<double> rates;
  for (int batch = 0; batch < batches; ++batch) {
    long reps = 0;
    const auto start = Clock::now();
    double elapsed = 0;
    do {
      c.noalias() = a * b;
      ++reps;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    } while (elapsed < seconds_per_batch || reps < 2);
    rates.push_back(flops * reps / elapsed / 1e9);
  }
  // Keep the result alive.
  volatile float sink = c(0, 0);
  (void)sink;
  std::sort(rates.begin(), rates.end());
  return {rates[rates.size() / 2], rates.back()};
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 0.4;
  const int batches = argc > 2 ? std::atoi(argv[2]) : 5;
  const int sizes[] = {256, 384, 512, 768, 1024, 1536, 2048};
  const int previous = openblas_get_num_threads();
  std::printf("OpenBLAS: %s (core %s), default threads %d\n", openblas_get_config(),
              openblas_get_corename(), previous);
  std::printf(
      "sgemm through Eigen (EIGEN_USE_BLAS), GFLOP/s, median / best of %d batches of >= %.2f s\n",
      batches, seconds);
  std::printf("%6s %20s %20s\n", "n", "1 thread", "2 threads");
  double peak[3] = {0, 0, 0};
  int peak_size[3] = {0, 0, 0};
  for (int n : sizes) {
    Result r[3];
    for (int threads = 1; threads <= 2; ++threads) {
      openblas_set_num_threads(threads);
      r[threads] = measure(n, seconds, batches);
      if (r[threads].best > peak[threads]) {
        peak[threads] = r[threads].best;
        peak_size[threads] = n;
      }
    }
    std::printf("%6d %9.1f / %8.1f %9.1f / %8.1f\n", n, r[1].median, r[1].best, r[2].median,
                r[2].best);
    std::fflush(stdout);
  }
  openblas_set_num_threads(previous);
  for (int threads = 1; threads <= 2; ++threads) {
    std::printf("peak threads=%d gflops=%.1f size=%d\n", threads, peak[threads],
                peak_size[threads]);
  }
  return 0;
}
