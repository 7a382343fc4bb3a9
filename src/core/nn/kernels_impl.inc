// The element-wise kernels (kernels.h), included by kernels_baseline.cpp, kernels_avx2.cpp and
// kernels_avx512.cpp, each of which defines MOFB_KERNEL_NAMESPACE and is compiled with its own
// target flags plus -ffp-contract=off -fno-math-errno. Plain loops over arrays that the
// compiler vectorises; nothing here calls a function or instantiates a template from a header
// (the only templates are this file's own, inside its anonymous namespace), so no code compiled
// for one ISA can be shared with another by the linker.
//
// Reductions add into kLanes independent partial sums, element i into lane i % kLanes, and
// combine the lanes in a fixed order: the same bits whatever the vector width.

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/nn/kernels.h"

namespace mofb::core::nn::MOFB_KERNEL_NAMESPACE {
namespace {

constexpr int kLanes = 16;

inline float maxf(float a, float b) { return a > b ? a : b; }
inline float minf(float a, float b) { return a < b ? a : b; }

// e^y for y in [-18, 0]: y = k ln2 + r with |r| <= ln2 / 2 (Cody and Waite's two-part ln 2, so
// k ln2 is exact), e^r by its Taylor polynomial of degree 7 (truncation error below 6e-9), and
// 2^k from the exponent bits. k is rounded by the 1.5 * 2^23 trick, which vectorises on every ISA.
inline float exp_nonpositive(float y) {
  const float kLog2e = 1.44269504088896341f;
  const float kLn2Hi = 0.693145751953125f;
  const float kLn2Lo = 1.42860682030941723212e-6f;
  const float kRound = 12582912.0f;  // 1.5 * 2^23
  const float k = (y * kLog2e + kRound) - kRound;
  const float r = (y - k * kLn2Hi) - k * kLn2Lo;
  float p = 1.0f / 5040.0f;
  p = p * r + 1.0f / 720.0f;
  p = p * r + 1.0f / 120.0f;
  p = p * r + 1.0f / 24.0f;
  p = p * r + 1.0f / 6.0f;
  p = p * r + 0.5f;
  p = p * r + 1.0f;
  p = p * r + 1.0f;
  const std::int32_t bits = (static_cast<std::int32_t>(k) + 127) << 23;
  float scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

// tanh: an odd Taylor polynomial below |x| = 1/4 (next term below 1e-8 relative), otherwise
// (1 - e) / (1 + e) with e = exp(-2|x|) and the sign of x; |x| is clamped at 9, where tanh is 1
// in float.
inline float tanh_one(float x) {
  const float a = minf(x < 0.0f ? -x : x, 9.0f);
  const float x2 = x * x;
  float p = 62.0f / 2835.0f;
  p = p * x2 - 17.0f / 315.0f;
  p = p * x2 + 2.0f / 15.0f;
  p = p * x2 - 1.0f / 3.0f;
  const float small = x + x * x2 * p;
  const float e = exp_nonpositive(-2.0f * a);
  const float large = (1.0f - e) / (1.0f + e);
  const float signed_large = x < 0.0f ? -large : large;
  return a < 0.25f ? small : signed_large;
}

void relu(const float* in, float* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = in[i] > 0.0f ? in[i] : 0.0f;
}

void relu_gradient(const float* y, const float* dy, float* dx, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dx[i] = dy[i] * (y[i] > 0.0f ? 1.0f : 0.0f);
}

void tanh_values(const float* in, float* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = tanh_one(in[i]);
}

void tanh_gradient(const float* y, const float* dy, float* dx, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dx[i] = dy[i] * (1.0f - y[i] * y[i]);
}

// LayerNorm of a group of R rows (R = kLanes, or the remainder of a block): the per-row sums
// live in local arrays of R values that the compiler keeps in registers across the columns.
// Each row's sums add its columns in order, so the bits do not depend on R or the ISA.
template <int R>
void layer_norm_group(const float* x, std::ptrdiff_t ldx, int rows, std::ptrdiff_t cols,
                      const float* gain, const float* offset, float epsilon, float* x_hat,
                      std::ptrdiff_t ld_hat, float* inv_std, float* y, std::ptrdiff_t ldy) {
  const int r = R > 0 ? R : rows;
  const float inverse_cols = 1.0f / static_cast<float>(cols);
  float mean[kLanes] = {}, squares[kLanes] = {}, inv[kLanes];
  // Two passes (the mean, then the mean squared deviation), not E[x^2] - E[x]^2, which cancels
  // in float when |mean| >> sigma.
  for (std::ptrdiff_t j = 0; j < cols; ++j) {
    const float* xc = x + j * ldx;
    for (int l = 0; l < r; ++l) mean[l] += xc[l];
  }
  for (int l = 0; l < r; ++l) mean[l] *= inverse_cols;
  for (std::ptrdiff_t j = 0; j < cols; ++j) {
    const float* xc = x + j * ldx;
    float* hc = x_hat + j * ld_hat;
    for (int l = 0; l < r; ++l) {
      const float d = xc[l] - mean[l];
      hc[l] = d;
      squares[l] += d * d;
    }
  }
  // A constant row has x_hat = 0 and a finite 1/sigma = 1/sqrt(eps): y = offset, no NaN.
  for (int l = 0; l < r; ++l) {
    inv[l] = 1.0f / __builtin_sqrtf(squares[l] * inverse_cols + epsilon);
    inv_std[l] = inv[l];
  }
  for (std::ptrdiff_t j = 0; j < cols; ++j) {
    float* hc = x_hat + j * ld_hat;
    float* yc = y + j * ldy;
    const float g = gain[j], o = offset[j];
    for (int l = 0; l < r; ++l) {
      const float h = hc[l] * inv[l];
      hc[l] = h;
      yc[l] = h * g + o;
    }
  }
}

void layer_norm(const float* x, std::ptrdiff_t ldx, std::ptrdiff_t rows, std::ptrdiff_t cols,
                const float* gain, const float* offset, float epsilon, float* x_hat,
                std::ptrdiff_t ld_hat, float* inv_std, float* y, std::ptrdiff_t ldy) {
  if (rows <= 0 || cols <= 0) return;
  std::ptrdiff_t i = 0;
  for (; i + kLanes <= rows; i += kLanes) {
    layer_norm_group<kLanes>(x + i, ldx, kLanes, cols, gain, offset, epsilon, x_hat + i, ld_hat,
                             inv_std + i, y + i, ldy);
  }
  if (i < rows) {
    layer_norm_group<0>(x + i, ldx, static_cast<int>(rows - i), cols, gain, offset, epsilon,
                        x_hat + i, ld_hat, inv_std + i, y + i, ldy);
  }
}

template <int R>
void layer_norm_gradient_group(const float* dy, std::ptrdiff_t ldy, const float* x_hat,
                               std::ptrdiff_t ld_hat, const float* inv_std, const float* gain,
                               int rows, std::ptrdiff_t cols, float* dx, std::ptrdiff_t ldx,
                               float* mean_a, float* mean_b) {
  const int r = R > 0 ? R : rows;
  const float inverse_cols = 1.0f / static_cast<float>(cols);
  float ma[kLanes] = {}, mb[kLanes] = {}, inv[kLanes];
  for (std::ptrdiff_t j = 0; j < cols; ++j) {
    const float* dyc = dy + j * ldy;
    const float* hc = x_hat + j * ld_hat;
    const float g = gain[j];
    for (int l = 0; l < r; ++l) {
      const float d = dyc[l] * g;
      ma[l] += d;
      mb[l] += d * hc[l];
    }
  }
  for (int l = 0; l < r; ++l) {
    ma[l] *= inverse_cols;
    mb[l] *= inverse_cols;
    mean_a[l] = ma[l];
    mean_b[l] = mb[l];
    inv[l] = inv_std[l];
  }
  for (std::ptrdiff_t j = 0; j < cols; ++j) {
    const float* dyc = dy + j * ldy;
    const float* hc = x_hat + j * ld_hat;
    float* dxc = dx + j * ldx;
    const float g = gain[j];
    for (int l = 0; l < r; ++l) dxc[l] = ((dyc[l] * g - ma[l]) - hc[l] * mb[l]) * inv[l];
  }
}

void layer_norm_gradient(const float* dy, std::ptrdiff_t ldy, const float* x_hat,
                         std::ptrdiff_t ld_hat, const float* inv_std, const float* gain,
                         std::ptrdiff_t rows, std::ptrdiff_t cols, float* dx, std::ptrdiff_t ldx,
                         float* mean_a, float* mean_b) {
  if (rows <= 0 || cols <= 0) return;
  std::ptrdiff_t i = 0;
  for (; i + kLanes <= rows; i += kLanes) {
    layer_norm_gradient_group<kLanes>(dy + i, ldy, x_hat + i, ld_hat, inv_std + i, gain, kLanes,
                                      cols, dx + i, ldx, mean_a + i, mean_b + i);
  }
  if (i < rows) {
    layer_norm_gradient_group<0>(dy + i, ldy, x_hat + i, ld_hat, inv_std + i, gain,
                                 static_cast<int>(rows - i), cols, dx + i, ldx, mean_a + i,
                                 mean_b + i);
  }
}

void adam(float* params, const float* grad, float* m, float* v, std::size_t n, float beta1,
          float beta2, float one_minus_beta1, float one_minus_beta2, float step_size,
          float sqrt_bias_correction2, float epsilon) {
  for (std::size_t i = 0; i < n; ++i) {
    const float g = grad[i];
    const float mi = beta1 * m[i] + one_minus_beta1 * g;
    const float vi = beta2 * v[i] + one_minus_beta2 * (g * g);
    m[i] = mi;
    v[i] = vi;
    params[i] -= step_size * (mi / (__builtin_sqrtf(vi) / sqrt_bias_correction2 + epsilon));
  }
}

void polyak(float* target, const float* online, std::size_t n, float keep, float take) {
  for (std::size_t i = 0; i < n; ++i) target[i] = keep * target[i] + take * online[i];
}

// Round to nearest even on the upper 16 bits; a NaN keeps its sign and becomes quiet.
inline std::uint32_t bf16_bits(float x) {
  std::uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  const std::uint32_t rounded = (u + 0x7FFFu + ((u >> 16) & 1u)) >> 16;
  const bool nan = (u & 0x7FFFFFFFu) > 0x7F800000u;
  return nan ? ((u >> 16) | 0x0040u) : rounded;
}

void to_bf16(const float* in, std::uint16_t* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint16_t>(bf16_bits(in[i]));
}

void round_to_bf16(const float* in, float* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t u = bf16_bits(in[i]) << 16;
    std::memcpy(&out[i], &u, sizeof u);
  }
}

double td_gradient(const float* m, const float* t, std::ptrdiff_t n, std::ptrdiff_t col_begin,
                   std::ptrdiff_t cols, float off_count, float diagonal_value, float* g,
                   double* trace) {
  double total = 0.0;
  for (std::ptrdiff_t j = col_begin; j < col_begin + cols; ++j) {
    const float* mc = m + j * n;
    const float* tc = t + j * n;
    float* gc = g + j * n;
    // Lane sums of this column in float (short: n values), then added to the total in double.
    // The diagonal element counts as 0 (its gradient is set below).
    float lanes[kLanes] = {};
    const std::ptrdiff_t whole = n / kLanes * kLanes;
    for (std::ptrdiff_t i = 0; i < whole; i += kLanes) {
      for (int l = 0; l < kLanes; ++l) {
        const float d = i + l == j ? 0.0f : mc[i + l] - tc[i + l];
        gc[i + l] = d / off_count;
        lanes[l] += d * d;
      }
    }
    for (std::ptrdiff_t i = whole; i < n; ++i) {
      const float d = i == j ? 0.0f : mc[i] - tc[i];
      gc[i] = d / off_count;
      lanes[i - whole] += d * d;
    }
    double column = 0.0;
    for (int l = 0; l < kLanes; ++l) column += static_cast<double>(lanes[l]);
    total += column;
    gc[j] = diagonal_value;
    *trace += static_cast<double>(mc[j]);
  }
  return total;
}

}  // namespace

extern const ElementwiseKernels kKernels;
const ElementwiseKernels kKernels = {
    relu, relu_gradient, tanh_values, tanh_gradient, layer_norm, layer_norm_gradient,
    adam, polyak,        to_bf16,     round_to_bf16, td_gradient};

}  // namespace mofb::core::nn::MOFB_KERNEL_NAMESPACE
