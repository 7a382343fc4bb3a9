// Element-wise kernels of training and inference (activations, LayerNorm, Adam, Polyak
// averaging, the loss's N x N pass), compiled three times - for baseline x86-64, AVX2 + FMA
// and AVX-512 - and chosen by the CPU when the library loads, so the packaged library runs on
// any x86-64 and uses the widest vectors the CPU has.
//
// Why hand-written loops rather than Eigen expressions: Eigen picks its vector width from the
// compiler's target macros, so the same Eigen template instantiated in an AVX-512 translation
// unit and in a baseline one would be two different functions under one name, and the linker
// keeps only one of them (an ODR violation that can run AVX-512 code on a CPU without it).
// The kernels are plain loops in a namespace of their own per instruction set, which the
// compiler vectorises for that set; they call nothing.
//
// Every ISA computes the same bits: the loops are built with -ffp-contract=off (no fused
// multiply-adds the baseline would not have) and every reduction adds into 16 fixed lanes,
// combined in a fixed order, whatever the vector width. Switching ISA (MOFB_CPU_ISA) changes
// only the GEMMs' bits.
//
// MOFB_CPU_ISA=baseline|avx2|avx512 in the environment caps the choice (and oneDNN's, see
// gemm.cpp), to test or measure a narrower path on a wider CPU.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mofb::core::nn {

enum class CpuIsa { baseline, avx2, avx512 };

const char* cpu_isa_name(CpuIsa isa);

// Column-major float blocks: element (i, j) at data[i + j * ld].
struct ElementwiseKernels {
  // out = max(in, 0) (NaN gives 0) and dx = dy * (y > 0), over n values.
  void (*relu)(const float* in, float* out, std::size_t n);
  void (*relu_gradient)(const float* y, const float* dy, float* dx, std::size_t n);
  // out = tanh(in) to about 2 ulp, and dx = dy * (1 - y^2).
  void (*tanh)(const float* in, float* out, std::size_t n);
  void (*tanh_gradient)(const float* y, const float* dy, float* dx, std::size_t n);
  // LayerNorm over each row of a rows x cols block: x_hat = (x - mean) / sigma with the biased
  // variance and eps, y = x_hat * gain + offset; inv_std[i] = 1 / sigma_i.
  void (*layer_norm)(const float* x, std::ptrdiff_t ldx, std::ptrdiff_t rows, std::ptrdiff_t cols,
                     const float* gain, const float* offset, float epsilon, float* x_hat,
                     std::ptrdiff_t ld_hat, float* inv_std, float* y, std::ptrdiff_t ldy);
  // dx = inv_std (g - mean_row(g) - x_hat mean_row(g x_hat)) with g = dy * gain; dx may be
  // the memory of dy only if ldx == ldy. mean_a, mean_b: rows values of workspace.
  void (*layer_norm_gradient)(const float* dy, std::ptrdiff_t ldy, const float* x_hat,
                              std::ptrdiff_t ld_hat, const float* inv_std, const float* gain,
                              std::ptrdiff_t rows, std::ptrdiff_t cols, float* dx,
                              std::ptrdiff_t ldx, float* mean_a, float* mean_b);
  // Adam's update of n parameters (PyTorch's arrangement, adam.cpp).
  void (*adam)(float* params, const float* grad, float* m, float* v, std::size_t n, float beta1,
               float beta2, float one_minus_beta1, float one_minus_beta2, float step_size,
               float sqrt_bias_correction2, float epsilon);
  // target = keep * target + take * online.
  void (*polyak)(float* target, const float* online, std::size_t n, float keep, float take);
  // bfloat16 of n floats, rounded to nearest even (a NaN stays a quiet NaN): as bits, or as
  // the floats those bits stand for (for a backend without BF16 products).
  void (*to_bf16)(const float* in, std::uint16_t* out, std::size_t n);
  void (*round_to_bf16)(const float* in, float* out, std::size_t n);
  // The FB loss's N x N pass for one block of columns [col_begin, col_begin + cols) of
  // M and T (n x n, column-major, leading dimension n): G = (M - T) / off_count off the
  // diagonal and diagonal_value on it. Returns the sum of (M - T)^2 off the diagonal and adds
  // M's diagonal into *trace, both in double.
  double (*td_gradient)(const float* m, const float* t, std::ptrdiff_t n, std::ptrdiff_t col_begin,
                        std::ptrdiff_t cols, float off_count, float diagonal_value, float* g,
                        double* trace);
};

// The kernels chosen for this CPU (capped by MOFB_CPU_ISA), fixed at load time.
const ElementwiseKernels& kernels();
CpuIsa kernels_isa();
// The widest ISA this CPU supports, and the cap MOFB_CPU_ISA sets (the widest when unset or
// unknown).
CpuIsa cpu_isa_supported();
// The kernels of a given ISA, for tests that compare them; nullptr if the CPU lacks it.
const ElementwiseKernels* kernels_for(CpuIsa isa);

}  // namespace mofb::core::nn
