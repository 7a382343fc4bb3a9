#include "core/nn/gemm.h"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/util/error.h"

#if defined(MOFB_WITH_ONEDNN)
#include <oneapi/dnnl/dnnl.h>
#endif
#if defined(MOFB_USE_OPENMP)
#include <omp.h>
#endif

namespace mofb::core::nn {
namespace {

constexpr GemmBackend kDefaultBackend =
#if defined(MOFB_WITH_ONEDNN)
    GemmBackend::onednn;
#else
    GemmBackend::openblas;
#endif

bool compiled(GemmBackend backend) {
  for (const GemmBackend b : gemm_backends_compiled()) {
    if (b == backend) return true;
  }
  return false;
}

// MOFB_GEMM, if it names a compiled backend; the default otherwise (an unknown name is
// ignored rather than fatal: a library must not abort its host over an environment variable).
GemmBackend backend_from_environment() {
  const char* name = std::getenv("MOFB_GEMM");
  if (name == nullptr) return kDefaultBackend;
  for (const GemmBackend b : gemm_backends_compiled()) {
    if (std::strcmp(name, gemm_backend_name(b)) == 0) return b;
  }
  return kDefaultBackend;
}

std::atomic<GemmBackend>& backend_in_use() {
  static std::atomic<GemmBackend> backend{backend_from_environment()};
  return backend;
}

#if defined(MOFB_WITH_ONEDNN)
// oneDNN's GEMM takes its thread count from OpenMP (omp_get_max_threads() outside a parallel
// region): capped at one for the call, so the block runs on the calling thread alone and its
// bits never depend on how many threads the host allows.
class OneOpenMpThread {
 public:
  OneOpenMpThread() {
#if defined(MOFB_USE_OPENMP)
    previous_ = omp_get_max_threads();
    if (previous_ != 1) omp_set_num_threads(1);
#endif
  }
  ~OneOpenMpThread() {
#if defined(MOFB_USE_OPENMP)
    if (previous_ != 1) omp_set_num_threads(previous_);
#endif
  }
  OneOpenMpThread(const OneOpenMpThread&) = delete;
  OneOpenMpThread& operator=(const OneOpenMpThread&) = delete;

 private:
  int previous_ = 1;
};

// dnnl_sgemm is row-major: C (M x N) = op(A) (M x K) * op(B) (K x N). A column-major operand
// is its transpose stored row-major, so it is passed with 'T'.
char row_major_op(const GemmOperand& x) { return x.row_major ? 'N' : 'T'; }

GemmOperand transposed(GemmOperand x) {
  std::swap(x.rows, x.cols);
  x.row_major = !x.row_major;
  return x;
}

void onednn_gemm(GemmOperand c, GemmOperand a, GemmOperand b, bool accumulate) {
  if (!c.row_major) {
    // C = A B column-major is C^T = B^T A^T row-major, in the same memory.
    c = transposed(c);
    const GemmOperand at = transposed(a);
    a = transposed(b);
    b = at;
  }
  const OneOpenMpThread one_thread;
  const dnnl_status_t status =
      dnnl_sgemm(row_major_op(a), row_major_op(b), c.rows, c.cols, a.cols, 1.0f, a.data,
                 a.outer_stride, b.data, b.outer_stride, accumulate ? 1.0f : 0.0f,
                 const_cast<float*>(c.data), c.outer_stride);
  if (status != dnnl_success) {
    throw Error(ErrorKind::internal, "gemm: dnnl_sgemm failed with status " +
                                         std::to_string(static_cast<int>(status)));
  }
}
#endif

}  // namespace

GemmBackend gemm_backend() { return backend_in_use().load(std::memory_order_relaxed); }

const char* gemm_backend_name(GemmBackend backend) {
  switch (backend) {
    case GemmBackend::openblas:
      return "openblas";
    case GemmBackend::onednn:
      return "onednn";
  }
  return "unknown";
}

std::vector<GemmBackend> gemm_backends_compiled() {
#if defined(MOFB_WITH_ONEDNN)
  return {GemmBackend::onednn, GemmBackend::openblas};
#else
  return {GemmBackend::openblas};
#endif
}

GemmBackend set_gemm_backend(GemmBackend backend) {
  if (!compiled(backend)) {
    throw Error(ErrorKind::not_supported,
                std::string("gemm: this build has no ") + gemm_backend_name(backend) + " backend");
  }
  return backend_in_use().exchange(backend);
}

void gemm_f32(const GemmOperand& c, const GemmOperand& a, const GemmOperand& b,
              bool accumulate) {
  if (c.rows == 0 || c.cols == 0) return;
  if (a.cols == 0) {
    if (!accumulate) {
      // The operands are empty: c = 0 (row by row or column by column, skipping the padding).
      const Eigen::Index outer = c.row_major ? c.rows : c.cols;
      const Eigen::Index inner = c.row_major ? c.cols : c.rows;
      for (Eigen::Index i = 0; i < outer; ++i) {
        std::fill_n(const_cast<float*>(c.data) + i * c.outer_stride, inner, 0.0f);
      }
    }
    return;
  }
#if defined(MOFB_WITH_ONEDNN)
  if (gemm_backend() == GemmBackend::onednn) {
    onednn_gemm(c, a, b, accumulate);
    return;
  }
#endif
  // The Eigen path, for a caller that asks for the openblas backend explicitly.
  using Strided = Eigen::Stride<Eigen::Dynamic, 1>;
  using ColMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  auto eval = [&](auto&& out) {
    auto with_b = [&](const auto& lhs) {
      if (b.row_major) {
        const Eigen::Map<const RowMajor, 0, Strided> rhs(b.data, b.rows, b.cols,
                                                         Strided(b.outer_stride, 1));
        if (accumulate) {
          out.noalias() += lhs * rhs;
        } else {
          out.noalias() = lhs * rhs;
        }
      } else {
        const Eigen::Map<const ColMajor, 0, Strided> rhs(b.data, b.rows, b.cols,
                                                         Strided(b.outer_stride, 1));
        if (accumulate) {
          out.noalias() += lhs * rhs;
        } else {
          out.noalias() = lhs * rhs;
        }
      }
    };
    if (a.row_major) {
      with_b(Eigen::Map<const RowMajor, 0, Strided>(a.data, a.rows, a.cols,
                                                    Strided(a.outer_stride, 1)));
    } else {
      with_b(Eigen::Map<const ColMajor, 0, Strided>(a.data, a.rows, a.cols,
                                                    Strided(a.outer_stride, 1)));
    }
  };
  float* c_data = const_cast<float*>(c.data);
  if (c.row_major) {
    eval(Eigen::Map<RowMajor, 0, Strided>(c_data, c.rows, c.cols, Strided(c.outer_stride, 1)));
  } else {
    eval(Eigen::Map<ColMajor, 0, Strided>(c_data, c.rows, c.cols, Strided(c.outer_stride, 1)));
  }
}

}  // namespace mofb::core::nn
