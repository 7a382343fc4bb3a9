// The seam every matrix product of training and inference goes through.
//
// product_by_rows() computes dst (+)= lhs * rhs in fixed blocks of dst's rows (the blocks
// depend on the shapes only, so any thread count gives the same bits) and hands each block
// to one GEMM backend:
//
// * `onednn`: oneDNN's dnnl_sgemm (Debian's libdnnl), which picks AVX-512, AVX2 or SSE4.1
//   kernels by the CPU at run time, whatever OPENBLAS_CORETYPE says. At the FB update's
//   shapes it ran about twice as fast as OpenBLAS's AVX2 kernels on this project's machine
//   (bench/README.md, "The GEMM seam"); the default where it is compiled in.
// * `openblas`: Eigen's product with EIGEN_USE_BLAS, i.e. OpenBLAS's sgemm: the 1.x path.
//
// Float products whose three operands have direct access go to the backend; double products
// (the gradient checks) and any other expression stay with Eigen. Both backends are called on
// one thread inside a block, so a backend's own threading never changes the bits.
//
// The backend is chosen once per process: MOFB_GEMM=onednn|openblas in the environment, or
// the best compiled in. A checkpoint trained on one machine with one backend is reproduced
// bit for bit by the same machine and backend; another backend or CPU rounds differently.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <initializer_list>
#include <type_traits>
#include <vector>

#include "core/util/parallel.h"

namespace mofb::core::nn {

enum class GemmBackend { openblas, onednn };

// The backend product_by_rows() uses (fixed at the first call of the process).
GemmBackend gemm_backend();
const char* gemm_backend_name(GemmBackend backend);
// The backends this build contains, the default first.
std::vector<GemmBackend> gemm_backends_compiled();
// Makes `backend` the one in use until the returned previous value is set back: for
// benchmarks and tests that compare backends in one process. Not thread-safe with products
// running concurrently. Error(not_supported) for a backend the build lacks.
GemmBackend set_gemm_backend(GemmBackend backend);

// The precision of the float products issued on the calling thread: fp32, or bf16 (both
// operands rounded to bfloat16 - round to nearest even - then multiplied with FP32 accumulation
// into the FP32 result: oneDNN's BF16 matmul where the backend is oneDNN, which runs AVX-512
// BF16 dot products on CPUs that have them; the same rounding followed by sgemm otherwise).
// Training's optional BF16 mode (FbHyperparameters::bf16_products) holds a ScopedGemmPrecision
// around each update; inference always runs fp32.
enum class GemmPrecision { fp32, bf16 };
GemmPrecision gemm_precision();
class ScopedGemmPrecision {
 public:
  explicit ScopedGemmPrecision(GemmPrecision precision);
  ~ScopedGemmPrecision();
  ScopedGemmPrecision(const ScopedGemmPrecision&) = delete;
  ScopedGemmPrecision& operator=(const ScopedGemmPrecision&) = delete;

 private:
  GemmPrecision previous_;
};

// Calls each task once, concurrently on up to parallel_threads() threads (run_chunks: task i is
// chunk i, so with two threads tasks 0, 2, ... share one thread and 1, 3, ... the other), each
// with the calling thread's GEMM precision. For independent pieces of one computation that
// write disjoint memory; work nested inside a task runs on its thread, in the same fixed
// blocks, so the bits do not depend on the thread count.
void run_tasks(std::initializer_list<std::function<void()>> tasks);

// One operand of a float GEMM as memory: rows x cols, element (i, j) at
// data[i * outer_stride + j] when row_major, data[j * outer_stride + i] otherwise.
struct GemmOperand {
  const float* data = nullptr;
  Eigen::Index rows = 0, cols = 0, outer_stride = 0;
  bool row_major = false;
};

// c (+)= a * b through the backend in use (c as a GemmOperand whose memory is written), on
// the calling thread only. Shapes must agree (a.rows = c.rows, a.cols = b.rows, b.cols =
// c.cols); c must not alias a or b.
void gemm_f32(const GemmOperand& c, const GemmOperand& a, const GemmOperand& b, bool accumulate,
              GemmPrecision precision = GemmPrecision::fp32);

namespace detail {

template <typename Expr>
constexpr bool direct_access_v = (Eigen::internal::traits<std::decay_t<Expr>>::Flags &
                                  Eigen::DirectAccessBit) != 0;

template <typename Expr>
GemmOperand operand_of(const Expr& x) {
  GemmOperand op;
  op.data = x.data();
  op.rows = x.rows();
  op.cols = x.cols();
  op.outer_stride = x.outerStride();
  op.row_major = std::decay_t<Expr>::IsRowMajor;
  return op;
}

// Whether the block can go to gemm_f32: float, direct access, unit inner strides.
// Whether the block goes to gemm_f32 (float, direct access, unit inner strides) rather than
// to Eigen's product: with the oneDNN backend, or for a BF16 product on either.
template <typename Dst, typename Lhs, typename Rhs>
bool backend_takes(const Dst& dst, const Lhs& lhs, const Rhs& rhs, GemmPrecision precision) {
  if constexpr (std::is_same_v<typename std::decay_t<Dst>::Scalar, float> && direct_access_v<Dst> &&
                direct_access_v<Lhs> && direct_access_v<Rhs>) {
    return (gemm_backend() != GemmBackend::openblas || precision != GemmPrecision::fp32) &&
           dst.innerStride() == 1 && lhs.innerStride() == 1 && rhs.innerStride() == 1;
  } else {
    return false;
  }
}

template <typename Dst, typename Lhs, typename Rhs>
void multiply_block(Dst&& out, const Lhs& lhs, const Rhs& rhs, bool accumulate,
                    GemmPrecision precision) {
  if constexpr (std::is_same_v<typename std::decay_t<Dst>::Scalar, float> && direct_access_v<Dst> &&
                direct_access_v<Lhs> && direct_access_v<Rhs>) {
    if (backend_takes(out, lhs, rhs, precision)) {
      gemm_f32(operand_of(out), operand_of(lhs), operand_of(rhs), accumulate, precision);
      return;
    }
  }
  if (accumulate) {
    out.noalias() += lhs * rhs;
  } else {
    out.noalias() = lhs * rhs;
  }
}

}  // namespace detail

// dst = lhs * rhs (or dst += lhs * rhs with accumulate), computed in fixed blocks of dst's
// rows (product_chunks(), util/parallel.h), each block on one thread. dst must already have
// its final shape and must not alias lhs or rhs.
template <typename Dst, typename Lhs, typename Rhs>
void product_by_rows(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool accumulate) {
  const Eigen::Index rows = dst.rows();
  const int chunks = product_chunks(rows, dst.cols(), lhs.cols());
  // Read on the calling thread: the blocks may run on other threads.
  const GemmPrecision precision = gemm_precision();
  auto block = [&](Eigen::Index begin, Eigen::Index count) {
    detail::multiply_block(dst.middleRows(begin, count), lhs.middleRows(begin, count), rhs,
                           accumulate, precision);
  };
  if (chunks == 1) {
    block(0, rows);
    return;
  }
  run_chunks(chunks, [&](int c) {
    const Eigen::Index begin = rows * c / chunks;
    const Eigen::Index end = rows * (c + 1) / chunks;
    block(begin, end - begin);
  });
}

}  // namespace mofb::core::nn
