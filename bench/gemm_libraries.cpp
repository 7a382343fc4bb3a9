// Which Debian GEMM library wins at the FB update's shapes: the measurement behind the choice
// of backends in src/core/nn/gemm.h (bench/README.md, "The GEMM seam").
//
// Usage: mofb_bench_gemm_libraries [seconds_per_batch=0.3] [batches=3]
//
// Single-threaded sgemm (each library held at one thread, as the library runs each row block)
// of column-major operands, C += op(A) op(B), best batch in GFLOP/s, for:
//   openblas  OpenBLAS's sgemm_ (its kernels follow OPENBLAS_CORETYPE, which this machine's
//             environment sets to Haswell);
//   onednn    oneDNN's dnnl_sgemm (libdnnl-dev 2.6; kernels chosen by CPU at run time);
//   blis      BLIS's bli_sgemm (libblis-dev 0.9, OpenMP build; its sub-configuration chosen by
//             CPU at run time);
//   libxsmm   libxsmm_sgemm (libxsmm-dev 1.17, static only): JIT kernels for small products,
//             BLAS (here OpenBLAS) above its size threshold.
// Built only where all four are installed (bench/CMakeLists.txt).
#include <blis.h>
#include <libxsmm.h>
#include <omp.h>
#include <oneapi/dnnl/dnnl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <vector>

extern "C" {
void sgemm_(const char*, const char*, const int*, const int*, const int*, const float*,
            const float*, const int*, const float*, const int*, const float*, float*, const int*);
void openblas_set_num_threads(int num_threads);
}

namespace {

using Gemm = std::function<void(char ta, char tb, int m, int n, int k, const float* a, int lda,
                                const float* b, int ldb, float* c, int ldc)>;

double best_gflops(const Gemm& gemm, char ta, char tb, int m, int n, int k, double seconds,
                   int batches) {
  std::vector<float> a(static_cast<std::size_t>(m) * k), b(static_cast<std::size_t>(k) * n),
      c(static_cast<std::size_t>(m) * n, 0.0f);
  std::mt19937 gen(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (float& x : a) x = u(gen);
  for (float& x : b) x = u(gen);
  const int lda = ta == 'N' ? m : k, ldb = tb == 'N' ? k : n;
  for (int i = 0; i < 2; ++i) gemm(ta, tb, m, n, k, a.data(), lda, b.data(), ldb, c.data(), m);
  double best = 0;
  for (int batch = 0; batch < batches; ++batch) {
    long reps = 0;
    const auto start = std::chrono::steady_clock::now();
    double elapsed = 0;
    do {
      gemm(ta, tb, m, n, k, a.data(), lda, b.data(), ldb, c.data(), m);
      ++reps;
      elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } while (elapsed < seconds || reps < 2);
    best = std::max(best, 2.0 * m * n * static_cast<double>(k) * reps / elapsed / 1e9);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 0.3;
  const int batches = argc > 2 ? std::atoi(argv[2]) : 3;
  // One thread each: OpenBLAS and BLIS by their own calls, oneDNN through OpenMP's setting.
  openblas_set_num_threads(1);
  bli_thread_set_num_threads(1);
  omp_set_num_threads(1);
  const float one = 1.0f;
  const Gemm openblas = [&](char ta, char tb, int m, int n, int k, const float* a, int lda,
                            const float* b, int ldb, float* c, int ldc) {
    sgemm_(&ta, &tb, &m, &n, &k, &one, a, &lda, b, &ldb, &one, c, &ldc);
  };
  const Gemm onednn = [&](char ta, char tb, int m, int n, int k, const float* a, int lda,
                          const float* b, int ldb, float* c, int ldc) {
    // Column-major C = op(A) op(B) is row-major C^T = op(B)^T op(A)^T.
    dnnl_sgemm(tb, ta, n, m, k, 1.0f, b, ldb, a, lda, 1.0f, c, ldc);
  };
  const Gemm blis = [&](char ta, char tb, int m, int n, int k, const float* a, int lda,
                        const float* b, int ldb, float* c, int ldc) {
    bli_sgemm(ta == 'N' ? BLIS_NO_TRANSPOSE : BLIS_TRANSPOSE,
              tb == 'N' ? BLIS_NO_TRANSPOSE : BLIS_TRANSPOSE, m, n, k, const_cast<float*>(&one),
              const_cast<float*>(a), 1, lda, const_cast<float*>(b), 1, ldb,
              const_cast<float*>(&one), c, 1, ldc);
  };
  const Gemm xsmm = [&](char ta, char tb, int m, int n, int k, const float* a, int lda,
                        const float* b, int ldb, float* c, int ldc) {
    const libxsmm_blasint mm = m, nn = n, kk = k, la = lda, lb = ldb, lc = ldc;
    libxsmm_sgemm(&ta, &tb, &mm, &nn, &kk, &one, a, &la, b, &lb, &one, c, &lc);
  };
  struct Shape {
    const char* name;
    char ta, tb;
    int m, n, k;
  };
  const Shape shapes[] = {
      {"(b) hidden forward", 'N', 'T', 1024, 1024, 1024},
      {"(b) first layer", 'N', 'T', 1024, 1024, 171},
      {"(b) weight gradient", 'T', 'N', 1024, 1024, 1024},
      {"(b) latent gram", 'N', 'T', 1024, 1024, 50},
      {"(a) hidden forward", 'N', 'T', 256, 256, 256},
      {"default hidden", 'N', 'T', 128, 128, 128},
  };
  std::printf("sgemm, 1 thread, best of %d batches of >= %.2f s, GFLOP/s\n", batches, seconds);
  std::printf("%-22s %6s %6s %6s %9s %9s %9s %9s\n", "shape", "m", "n", "k", "openblas", "onednn",
              "blis", "libxsmm");
  for (const Shape& s : shapes) {
    std::printf("%-22s %6d %6d %6d", s.name, s.m, s.n, s.k);
    for (const Gemm* g : {&openblas, &onednn, &blis, &xsmm}) {
      std::printf(" %9.1f", best_gflops(*g, s.ta, s.tb, s.m, s.n, s.k, seconds, batches));
      std::fflush(stdout);
    }
    std::printf("\n");
  }
  return 0;
}
