#include "core/nn/gemm.h"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/nn/kernels.h"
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

// MOFB_CPU_ISA caps oneDNN's kernels as it caps the element-wise ones (kernels.h), so that a
// narrower path can be tested and measured on a wider CPU. oneDNN takes the cap only before
// it generates its first kernel, hence here, before the first product.
void cap_onednn_isa() {
#if defined(MOFB_WITH_ONEDNN)
  if (kernels_isa() >= cpu_isa_supported()) return;
  const dnnl_cpu_isa_t cap = kernels_isa() == CpuIsa::avx2 ? dnnl_cpu_isa_avx2 : dnnl_cpu_isa_sse41;
  dnnl_set_max_cpu_isa(cap);
#endif
}

std::atomic<GemmBackend>& backend_in_use() {
  static std::atomic<GemmBackend> backend{[] {
    cap_onednn_isa();
    return backend_from_environment();
  }()};
  return backend;
}

thread_local GemmPrecision t_precision = GemmPrecision::fp32;

// An operand's values rounded to bfloat16, densely packed with the operand's own layout (no
// transposition: the same memory order, without the padding of its outer stride).
template <typename T, typename Convert>
GemmOperand pack_operand(const GemmOperand& x, std::vector<T>& storage, Convert convert) {
  const Eigen::Index outer = x.row_major ? x.rows : x.cols;
  const Eigen::Index inner = x.row_major ? x.cols : x.rows;
  storage.resize(static_cast<std::size_t>(outer * inner));
  for (Eigen::Index o = 0; o < outer; ++o) {
    convert(x.data + o * x.outer_stride, storage.data() + o * inner,
            static_cast<std::size_t>(inner));
  }
  GemmOperand packed = x;
  packed.outer_stride = inner;
  packed.data = reinterpret_cast<const float*>(storage.data());  // bf16 bits when T = uint16_t
  return packed;
}

GemmOperand transposed(GemmOperand x) {
  std::swap(x.rows, x.cols);
  x.row_major = !x.row_major;
  return x;
}

// C = A B with C column-major is C^T = B^T A^T with C^T row-major, in the same memory: the
// row-major problem both oneDNN calls take.
void as_row_major_problem(GemmOperand& c, GemmOperand& a, GemmOperand& b) {
  if (c.row_major) return;
  c = transposed(c);
  const GemmOperand at = transposed(a);
  a = transposed(b);
  b = at;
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

void check(dnnl_status_t status, const char* what) {
  if (status != dnnl_success) {
    throw Error(ErrorKind::internal, std::string("gemm: ") + what + " failed with oneDNN status " +
                                         std::to_string(static_cast<int>(status)));
  }
}

// A oneDNN BF16 matmul primitive for one problem shape: bf16 A (M x K) and B (K x N), densely
// packed in their own layouts, f32 C (M x N) row-major with its leading dimension, C += or =.
struct Bf16Matmul {
  dnnl_dim_t m = 0, n = 0, k = 0, ldc = 0;
  bool a_row_major = false, b_row_major = false, accumulate = false;
  dnnl_primitive_t primitive = nullptr;
  dnnl_memory_t a = nullptr, b = nullptr, c = nullptr;
};

// Per thread, so that neither the cache nor the stream needs a lock. The objects live as long
// as the thread (they are few, one per shape the update issues) and are not destroyed at exit,
// when oneDNN's own state may already be gone.
struct Bf16State {
  dnnl_engine_t engine = nullptr;
  dnnl_stream_t stream = nullptr;
  std::vector<Bf16Matmul> matmuls;
  std::vector<std::uint16_t> a, b;
};

Bf16State& bf16_state() {
  thread_local Bf16State* state = [] {
    auto* s = new Bf16State;
    check(dnnl_engine_create(&s->engine, dnnl_cpu, 0), "dnnl_engine_create");
    check(dnnl_stream_create(&s->stream, s->engine, dnnl_stream_default_flags),
          "dnnl_stream_create");
    return s;
  }();
  return *state;
}

dnnl_memory_desc_t matrix_desc(dnnl_dim_t rows, dnnl_dim_t cols, bool row_major,
                               dnnl_dim_t outer_stride, dnnl_data_type_t type) {
  dnnl_memory_desc_t md;
  const dnnl_dims_t dims = {rows, cols};
  const dnnl_dims_t strides = {row_major ? outer_stride : 1, row_major ? 1 : outer_stride};
  check(dnnl_memory_desc_init_by_strides(&md, 2, dims, type, strides),
        "dnnl_memory_desc_init_by_strides");
  return md;
}

Bf16Matmul& bf16_matmul_for(Bf16State& state, const GemmOperand& c, const GemmOperand& a,
                            const GemmOperand& b, bool accumulate) {
  for (Bf16Matmul& mm : state.matmuls) {
    if (mm.m == c.rows && mm.n == c.cols && mm.k == a.cols && mm.ldc == c.outer_stride &&
        mm.a_row_major == a.row_major && mm.b_row_major == b.row_major &&
        mm.accumulate == accumulate) {
      return mm;
    }
  }
  Bf16Matmul mm;
  mm.m = c.rows;
  mm.n = c.cols;
  mm.k = a.cols;
  mm.ldc = c.outer_stride;
  mm.a_row_major = a.row_major;
  mm.b_row_major = b.row_major;
  mm.accumulate = accumulate;
  const dnnl_memory_desc_t a_md =
      matrix_desc(a.rows, a.cols, a.row_major, a.outer_stride, dnnl_bf16);
  const dnnl_memory_desc_t b_md =
      matrix_desc(b.rows, b.cols, b.row_major, b.outer_stride, dnnl_bf16);
  const dnnl_memory_desc_t c_md = matrix_desc(c.rows, c.cols, true, c.outer_stride, dnnl_f32);
  dnnl_matmul_desc_t desc;
  check(dnnl_matmul_desc_init(&desc, &a_md, &b_md, nullptr, &c_md), "dnnl_matmul_desc_init");
  dnnl_primitive_attr_t attr = nullptr;
  check(dnnl_primitive_attr_create(&attr), "dnnl_primitive_attr_create");
  dnnl_post_ops_t post_ops = nullptr;
  if (accumulate) {
    check(dnnl_post_ops_create(&post_ops), "dnnl_post_ops_create");
    check(dnnl_post_ops_append_sum(post_ops, 1.0f), "dnnl_post_ops_append_sum");
    check(dnnl_primitive_attr_set_post_ops(attr, post_ops), "dnnl_primitive_attr_set_post_ops");
  }
  dnnl_primitive_desc_t pd = nullptr;
  const dnnl_status_t created = dnnl_primitive_desc_create(&pd, &desc, attr, state.engine, nullptr);
  if (post_ops != nullptr) dnnl_post_ops_destroy(post_ops);
  dnnl_primitive_attr_destroy(attr);
  if (created == dnnl_unimplemented) {
    // No BF16 matmul for this CPU (or under MOFB_CPU_ISA's cap): remembered as such, and the
    // caller rounds the operands and multiplies them in FP32 instead.
    state.matmuls.push_back(mm);
    return state.matmuls.back();
  }
  check(created, "dnnl_primitive_desc_create (bf16 matmul)");
  const dnnl_status_t primitive = dnnl_primitive_create(&mm.primitive, pd);
  dnnl_primitive_desc_destroy(pd);
  check(primitive, "dnnl_primitive_create (bf16 matmul)");
  // Memory objects without data: the handles are set at each call.
  check(dnnl_memory_create(&mm.a, &a_md, state.engine, DNNL_MEMORY_NONE), "dnnl_memory_create");
  check(dnnl_memory_create(&mm.b, &b_md, state.engine, DNNL_MEMORY_NONE), "dnnl_memory_create");
  check(dnnl_memory_create(&mm.c, &c_md, state.engine, DNNL_MEMORY_NONE), "dnnl_memory_create");
  state.matmuls.push_back(mm);
  return state.matmuls.back();
}

void onednn_gemm(GemmOperand c, GemmOperand a, GemmOperand b, bool accumulate);

void onednn_bf16_gemm(GemmOperand c, GemmOperand a, GemmOperand b, bool accumulate) {
  as_row_major_problem(c, a, b);
  Bf16State& state = bf16_state();
  const ElementwiseKernels& k = kernels();
  // The primitive is looked up by the packed operands' layout (dense: the outer stride is the
  // inner size), before anything is converted: a CPU without BF16 kernels packs only once.
  auto dense = [](GemmOperand x) {
    x.outer_stride = x.row_major ? x.cols : x.rows;
    return x;
  };
  Bf16Matmul& mm = bf16_matmul_for(state, c, dense(a), dense(b), accumulate);
  if (mm.primitive == nullptr) {
    thread_local std::vector<float> rounded_a, rounded_b;
    onednn_gemm(c, pack_operand(a, rounded_a, k.round_to_bf16),
                pack_operand(b, rounded_b, k.round_to_bf16), accumulate);
    return;
  }
  const GemmOperand a16 = pack_operand(a, state.a, k.to_bf16);
  const GemmOperand b16 = pack_operand(b, state.b, k.to_bf16);
  check(dnnl_memory_set_data_handle(mm.a, const_cast<float*>(a16.data)), "set_data_handle");
  check(dnnl_memory_set_data_handle(mm.b, const_cast<float*>(b16.data)), "set_data_handle");
  check(dnnl_memory_set_data_handle(mm.c, const_cast<float*>(c.data)), "set_data_handle");
  const dnnl_exec_arg_t args[] = {
      {DNNL_ARG_SRC, mm.a}, {DNNL_ARG_WEIGHTS, mm.b}, {DNNL_ARG_DST, mm.c}};
  const OneOpenMpThread one_thread;
  check(dnnl_primitive_execute(mm.primitive, state.stream, 3, args), "dnnl_primitive_execute");
  check(dnnl_stream_wait(state.stream), "dnnl_stream_wait");
}

void onednn_gemm(GemmOperand c, GemmOperand a, GemmOperand b, bool accumulate) {
  as_row_major_problem(c, a, b);
  const OneOpenMpThread one_thread;
  const dnnl_status_t status = dnnl_sgemm(
      row_major_op(a), row_major_op(b), c.rows, c.cols, a.cols, 1.0f, a.data, a.outer_stride,
      b.data, b.outer_stride, accumulate ? 1.0f : 0.0f, const_cast<float*>(c.data), c.outer_stride);
  if (status != dnnl_success) {
    throw Error(ErrorKind::internal,
                "gemm: dnnl_sgemm failed with status " + std::to_string(static_cast<int>(status)));
  }
}
#endif

// c = 0 for empty operands (row by row or column by column, skipping the padding).
void zero_output(const GemmOperand& c) {
  const Eigen::Index outer = c.row_major ? c.rows : c.cols;
  const Eigen::Index inner = c.row_major ? c.cols : c.rows;
  for (Eigen::Index i = 0; i < outer; ++i) {
    std::fill_n(const_cast<float*>(c.data) + i * c.outer_stride, inner, 0.0f);
  }
}

// c (+)= a b by Eigen's product of the operands' strided views.
void eigen_gemm(const GemmOperand& c, const GemmOperand& a, const GemmOperand& b, bool accumulate) {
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

GemmPrecision gemm_precision() { return t_precision; }

ScopedGemmPrecision::ScopedGemmPrecision(GemmPrecision precision) : previous_(t_precision) {
  t_precision = precision;
}

ScopedGemmPrecision::~ScopedGemmPrecision() { t_precision = previous_; }

void run_tasks(std::initializer_list<std::function<void()>> tasks) {
  const GemmPrecision precision = t_precision;
  const std::function<void()>* first = tasks.begin();
  run_chunks(static_cast<int>(tasks.size()), [&](int i) {
    const ScopedGemmPrecision same(precision);  // a worker thread's own is fp32
    first[i]();
  });
}

void gemm_f32(const GemmOperand& c, const GemmOperand& a_in, const GemmOperand& b_in,
              bool accumulate, GemmPrecision precision) {
  GemmOperand a = a_in, b = b_in;
  if (c.rows == 0 || c.cols == 0) return;
  if (a.cols == 0) {
    if (!accumulate) zero_output(c);
    return;
  }
#if defined(MOFB_WITH_ONEDNN)
  if (gemm_backend() == GemmBackend::onednn) {
    if (precision == GemmPrecision::bf16) {
      onednn_bf16_gemm(c, a, b, accumulate);
    } else {
      onednn_gemm(c, a, b, accumulate);
    }
    return;
  }
#endif
  // The Eigen path (the openblas backend). BF16 products round both operands to bfloat16 and
  // multiply in FP32: the numerics of a BF16 GEMM, without its speed.
  thread_local std::vector<float> rounded_a, rounded_b;
  if (precision == GemmPrecision::bf16) {
    a = pack_operand(a, rounded_a, kernels().round_to_bf16);
    b = pack_operand(b, rounded_b, kernels().round_to_bf16);
  }
  eigen_gemm(c, a, b, accumulate);
}

}  // namespace mofb::core::nn
