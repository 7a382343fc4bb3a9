// The machine's arithmetic limit, and what each GEMM backend of the library reaches at the FB
// update's shapes.
//
// Usage: mofb_bench_gemm_peak [seconds_per_batch=0.4] [batches=5] [threads=1,2]
//
// 1. The limit (fma_limit.h): register-only loops of AVX2 and AVX-512 FP32 FMAs and of AVX-512
//    BF16 dot products on 1 and 2 threads at once, best of the batches. Every figure of
//    bench/README.md is a share of the FP32 limit of the widest vector unit the CPU has.
// 2. sgemm through the library's own seam (src/core/nn/gemm.h: product_by_rows in fixed row
//    blocks, one backend call per block, OpenBLAS held at one thread as the library holds it)
//    for each backend this build contains (and oneDNN's BF16 products, FP32 accumulation, the
//    operands' conversion included), at the shapes of the update's products, on 1 and 2 library
//    threads; the median and the best of the batches in GFLOP/s (2 m n k per product).
//
// The last lines are machine-readable:
//   limit threads=<t> kind=<avx2_fma_fp32|avx512_fma_fp32|avx512_bf16_dot> gflops=<best>
//   peak threads=<t> gflops=<the FP32 limit of the widest unit> kind=<...>
//   gemm backend=<name> precision=<fp32|bf16> threads=<t> shape=<name> m= n= k= median= best=
// "best" is the fastest batch: a busy machine lowers it, so a share of it is conservative.
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "core/nn/gemm.h"
#include "core/util/blas_threads.h"
#include "core/util/parallel.h"
#include "fma_limit.h"

namespace {

using Clock = std::chrono::steady_clock;
using Matrix = Eigen::MatrixXf;
using RowMajorMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
namespace nn = mofb::core::nn;

// One product of the update as mlp_forward.cpp, mlp_backward.cpp and fb_loss.cpp issue it.
enum class Form {
  forward,          // y (N x out) += x (N x in) * W^T, W row-major {out, in}
  weight_gradient,  // dW (row-major {out, in}) += dy^T (out x N) * x (N x in)
  input_gradient,   // dx (N x in) = dy (N x out) * W
  latent_gram,      // M (N x N) = F (N x d) * B^T
};

struct Shape {
  const char* name;
  Form form;
  int batch, in, out;  // latent_gram: batch N, in = d
};

struct Result {
  double median = 0, best = 0;
  double m = 0, n = 0, k = 0;
};

Result measure(const Shape& s, int threads, double seconds_per_batch, int batches) {
  const mofb::core::ScopedParallelism parallelism(threads);
  const mofb::core::ScopedSingleThreadedBlas single_blas;
  Matrix x = Matrix::Random(s.batch, s.in);
  Matrix dy = Matrix::Random(s.batch, s.out);
  RowMajorMatrix w = RowMajorMatrix::Random(s.out, s.in);
  RowMajorMatrix dw = RowMajorMatrix::Zero(s.out, s.in);
  Matrix y(s.batch, s.out), dx(s.batch, s.in), gram(s.batch, s.batch);
  Matrix f = Matrix::Random(s.batch, s.in), b = Matrix::Random(s.batch, s.in);
  Result r;
  auto run = [&] {
    switch (s.form) {
      case Form::forward:
        nn::product_by_rows(y, x, w.transpose(), true);
        break;
      case Form::weight_gradient:
        nn::product_by_rows(dw, dy.transpose(), x, true);
        break;
      case Form::input_gradient:
        nn::product_by_rows(dx, dy, w, false);
        break;
      case Form::latent_gram:
        nn::product_by_rows(gram, f, b.transpose(), false);
        break;
    }
  };
  switch (s.form) {
    case Form::forward:
      r = {0, 0, double(s.batch), double(s.out), double(s.in)};
      break;
    case Form::weight_gradient:
      r = {0, 0, double(s.out), double(s.in), double(s.batch)};
      break;
    case Form::input_gradient:
      r = {0, 0, double(s.batch), double(s.in), double(s.out)};
      break;
    case Form::latent_gram:
      r = {0, 0, double(s.batch), double(s.batch), double(s.in)};
      break;
  }
  const double flops = 2.0 * r.m * r.n * r.k;
  for (int i = 0; i < 3; ++i) run();  // JIT, page faults, packing buffers
  std::vector<double> rates;
  for (int batch = 0; batch < batches; ++batch) {
    long reps = 0;
    const auto start = Clock::now();
    double elapsed = 0;
    do {
      run();
      ++reps;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    } while (elapsed < seconds_per_batch || reps < 2);
    rates.push_back(flops * static_cast<double>(reps) / elapsed / 1e9);
  }
  volatile float sink = y.sum() + dw.sum() + dx.sum() + gram.sum();
  (void)sink;
  std::sort(rates.begin(), rates.end());
  r.median = rates[rates.size() / 2];
  r.best = rates.back();
  return r;
}

std::vector<int> parse_threads(const char* text) {
  std::vector<int> threads;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const int t = std::atoi(item.c_str());
    if (t >= 1) threads.push_back(t);
  }
  return threads;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 0.4;
  const int batches = argc > 2 ? std::atoi(argv[2]) : 5;
  const std::vector<int> thread_counts = parse_threads(argc > 3 ? argv[3] : "1,2");

  using mofb_bench::LimitKind;
  const LimitKind kinds[] = {LimitKind::avx2_fma_fp32, LimitKind::avx512_fma_fp32,
                             LimitKind::avx512_bf16_dot};
  std::printf("The limit: register-only loops, GFLOP/s, best of %d batches of ~%.2f s\n", batches,
              seconds);
  std::printf("%-18s", "kind");
  for (const int t : thread_counts) std::printf(" %9d thr", t);
  std::printf("\n");
  std::vector<std::string> limit_lines;
  std::vector<double> fp32_limit(thread_counts.size(), 0.0);
  std::vector<LimitKind> fp32_kind(thread_counts.size(), LimitKind::avx2_fma_fp32);
  for (const LimitKind kind : kinds) {
    std::printf("%-18s", mofb_bench::limit_name(kind));
    for (std::size_t i = 0; i < thread_counts.size(); ++i) {
      const double g = mofb_bench::measure_limit(kind, thread_counts[i], seconds, batches);
      if (g <= 0) {
        std::printf(" %13s", "n/a");
        continue;
      }
      std::printf(" %13.1f", g);
      if (kind != LimitKind::avx512_bf16_dot) {
        fp32_limit[i] = g;  // the widest unit the CPU has comes last
        fp32_kind[i] = kind;
      }
      char line[160];
      std::snprintf(line, sizeof line, "limit threads=%d kind=%s gflops=%.1f", thread_counts[i],
                    mofb_bench::limit_name(kind), g);
      limit_lines.emplace_back(line);
    }
    std::printf("\n");
    std::fflush(stdout);
  }

  const Shape shapes[] = {
      {"b_forward_hidden", Form::forward, 1024, 1024, 1024},
      {"b_forward_input", Form::forward, 1024, 171, 1024},
      {"b_weight_gradient", Form::weight_gradient, 1024, 1024, 1024},
      {"b_input_gradient", Form::input_gradient, 1024, 1024, 1024},
      {"b_latent_gram", Form::latent_gram, 1024, 50, 0},
      {"a_forward_hidden", Form::forward, 256, 256, 256},
      {"a_weight_gradient", Form::weight_gradient, 256, 256, 256},
      {"a_latent_gram", Form::latent_gram, 256, 32, 0},
      {"default_forward_hidden", Form::forward, 128, 128, 128},
  };
  std::printf(
      "\nsgemm through the library's seam, GFLOP/s, median / best of %d batches of >= %.2f s\n",
      batches, seconds);
  std::vector<std::string> gemm_lines;
  struct Path {
    nn::GemmBackend backend;
    nn::GemmPrecision precision;
  };
  std::vector<Path> paths;
  for (const nn::GemmBackend backend : nn::gemm_backends_compiled()) {
    paths.push_back({backend, nn::GemmPrecision::fp32});
    // BF16 products on the openblas backend are only rounded operands: no speed to measure.
    if (backend == nn::GemmBackend::onednn) paths.push_back({backend, nn::GemmPrecision::bf16});
  }
  for (const Path& path : paths) {
    const nn::GemmBackend backend = path.backend;
    const nn::GemmBackend previous = nn::set_gemm_backend(backend);
    const nn::ScopedGemmPrecision precision(path.precision);
    const char* precision_name = path.precision == nn::GemmPrecision::bf16 ? "bf16" : "fp32";
    std::printf("backend %s, %s products\n%-24s %6s %6s %6s", nn::gemm_backend_name(backend),
                precision_name, "shape", "m", "n", "k");
    for (const int t : thread_counts) std::printf(" %15d thr", t);
    std::printf("\n");
    for (const Shape& s : shapes) {
      Result first;
      std::string row;
      for (std::size_t i = 0; i < thread_counts.size(); ++i) {
        const Result r = measure(s, thread_counts[i], seconds, batches);
        if (i == 0) {
          first = r;
          std::printf("%-24s %6.0f %6.0f %6.0f", s.name, r.m, r.n, r.k);
        }
        std::printf(" %8.1f / %7.1f", r.median, r.best);
        std::fflush(stdout);
        char line[256];
        std::snprintf(line, sizeof line,
                      "gemm backend=%s precision=%s threads=%d shape=%s m=%.0f n=%.0f k=%.0f "
                      "median=%.1f best=%.1f",
                      nn::gemm_backend_name(backend), precision_name, thread_counts[i], s.name, r.m,
                      r.n, r.k, r.median, r.best);
        gemm_lines.emplace_back(line);
      }
      std::printf("\n");
    }
    nn::set_gemm_backend(previous);
  }
  std::printf("\n");
  for (const std::string& line : limit_lines) std::printf("%s\n", line.c_str());
  for (std::size_t i = 0; i < thread_counts.size(); ++i) {
    std::printf("peak threads=%d gflops=%.1f kind=%s\n", thread_counts[i], fp32_limit[i],
                mofb_bench::limit_name(fp32_kind[i]));
  }
  for (const std::string& line : gemm_lines) std::printf("%s\n", line.c_str());
  return 0;
}
