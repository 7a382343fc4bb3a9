// The MLP's forward passes: each layer's forward arithmetic, Mlp::forward (which records
// what backward needs) and Mlp::infer (the same arithmetic on a batch's first rows).
#include <type_traits>

#include "core/nn/gemm.h"
#include "core/nn/kernels.h"
#include "core/nn/mlp.h"
#include "core/nn/mlp_views.h"
#include "core/util/error.h"
#include "core/util/parallel.h"

namespace mofb::core::nn {
namespace {

using namespace detail;

// PyTorch's nn.LayerNorm default.
constexpr double kLayerNormEpsilon = 1e-5;

// --- Linear: y = x W^T + b, with W {out, in} row-major followed by b {out}. -----------------

template <typename Scalar>
void linear_forward(const Scalar* params, int in, int out, const Matrix<Scalar>& x,
                    Matrix<Scalar>& y) {
  const Eigen::Map<const RowMajorMatrix<Scalar>> weight(params, out, in);
  const ConstVectorMap<Scalar> bias(params + static_cast<std::size_t>(out) * in, out);
  // Start from the bias and let the GEMM accumulate onto it (beta = 1): assigning a product
  // with "=" makes Eigen zero y first and then accumulate anyway, a wasted pass over y.
  // Column by column: y is column-major, so each fill is a contiguous, vectorised store (a
  // replicate() expression evaluates element by element with an index division).
  y.resize(x.rows(), out);
  for (int j = 0; j < out; ++j) y.col(j).setConstant(bias(j));
  product_by_rows(y, x, weight.transpose(), /*accumulate=*/true);
}

// --- LayerNorm over the features of each row: gain {width} followed by offset {width}. -------

// LayerNorm of the rows of x into y, recording x_hat and 1/sigma: on matrices or on blocks of
// their first rows (Mlp::infer), with the same arithmetic.
template <typename Scalar, typename X, typename XHat, typename InvStd, typename Y>
void layer_norm_rows(const Scalar* params, int width, const X& x, XHat&& x_hat, InvStd&& inv_std,
                     Y&& y) {
  const ConstVectorMap<Scalar> gain(params, width);
  const ConstVectorMap<Scalar> offset(params + width, width);
  // Rows are independent: blocks of them run in parallel.
  for_each_row_block(x.rows(), width, [&](Eigen::Index begin, Eigen::Index count) {
    if constexpr (std::is_same_v<Scalar, float>) {
      // The same two-pass arithmetic in the kernels of this CPU's ISA (kernels.h).
      auto x_hat_b = x_hat.middleRows(begin, count);
      auto y_b = y.middleRows(begin, count);
      kernels().layer_norm(x.middleRows(begin, count).data(), x.outerStride(), count, width, params,
                           params + width, Scalar(kLayerNormEpsilon), x_hat_b.data(),
                           x_hat.outerStride(), inv_std.segment(begin, count).data(), y_b.data(),
                           y.outerStride());
      return;
    }
    const auto xb = x.middleRows(begin, count);
    auto x_hat_b = x_hat.middleRows(begin, count);
    auto inv_std_b = inv_std.segment(begin, count);
    // Two passes (the mean, then the mean squared deviation) rather than E[x^2] - E[x]^2, which
    // cancels catastrophically in float when |mean| >> sigma. The biased variance, as PyTorch.
    inv_std_b = xb.rowwise().mean();  // holds the row means until the next line has used them
    x_hat_b = xb.colwise() - inv_std_b;
    inv_std_b = (x_hat_b.array().square().rowwise().mean() + Scalar(kLayerNormEpsilon)).rsqrt();
    // A constant row has x_hat = 0 and a finite 1/sigma = 1/sqrt(eps), so y = offset, no NaN.
    x_hat_b.array().colwise() *= inv_std_b.array();
    y.middleRows(begin, count).array() =
        (x_hat_b.array().rowwise() * gain.transpose().array()).rowwise() +
        offset.transpose().array();
  });
}

template <typename Scalar>
void layer_norm_forward(const Scalar* params, int width, const Matrix<Scalar>& x,
                        Matrix<Scalar>& x_hat, Vector<Scalar>& inv_std, Matrix<Scalar>& y) {
  x_hat.resize(x.rows(), width);
  inv_std.resize(x.rows());
  y.resize(x.rows(), width);
  layer_norm_rows(params, width, x, x_hat, inv_std, y);
}

// out = tanh(in) or max(in, 0) over n contiguous values: this CPU's kernel for float, Eigen's
// array functions for double (the gradient checks).
template <typename Scalar>
void activation_values(LayerKind kind, const Scalar* in, Scalar* out, Eigen::Index n) {
  if constexpr (std::is_same_v<Scalar, float>) {
    (kind == LayerKind::tanh ? kernels().tanh : kernels().relu)(in, out,
                                                                static_cast<std::size_t>(n));
  } else {
    const ConstFlatMap<Scalar> a(in, n);
    FlatMap<Scalar> b(out, n);
    if (kind == LayerKind::tanh) {
      b = a.tanh();
    } else {
      b = a.max(Scalar(0));
    }
  }
}

}  // namespace

template <typename Scalar>
void Mlp<Scalar>::prepare_cache(MlpCache<Scalar>& cache) const {
  // Only the number of slots is fixed here; each matrix takes its shape from the assignment
  // that fills it, which keeps the storage when the shape is unchanged.
  const std::size_t num_layers = layers_.size();
  if (cache.activations.size() != num_layers + 1) cache.activations.resize(num_layers + 1);
  if (cache.normalized.size() != num_layers) cache.normalized.resize(num_layers);
  if (cache.inv_std.size() != num_layers) cache.inv_std.resize(num_layers);
}

template <typename Scalar>
const Matrix<Scalar>& Mlp<Scalar>::forward(const Matrix<Scalar>& x, MlpCache<Scalar>& cache) const {
  if (layers_.empty()) throw Error(ErrorKind::bad_state, "Mlp::forward: the Mlp has no layers");
  if (x.cols() != in_features_) {
    throw Error(ErrorKind::out_of_range, "Mlp::forward: x has " + std::to_string(x.cols()) +
                                             " columns, expected " + std::to_string(in_features_));
  }
  prepare_cache(cache);
  cache.activations[0] = x;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const Matrix<Scalar>& in = cache.activations[i];
    Matrix<Scalar>& out = cache.activations[i + 1];
    const Scalar* params = parameters_.data() + layer_offset_[i];
    switch (layers_[i].kind) {
      case LayerKind::linear:
        linear_forward(params, widths_[i], widths_[i + 1], in, out);
        break;
      case LayerKind::layer_norm:
        layer_norm_forward(params, widths_[i], in, cache.normalized[i], cache.inv_std[i], out);
        break;
      case LayerKind::tanh:
      case LayerKind::relu:
        out.resize(in.rows(), in.cols());
        for_each_block(in.size(), [&](Eigen::Index begin, Eigen::Index count) {
          activation_values(layers_[i].kind, in.data() + begin, out.data() + begin, count);
        });
        break;
    }
  }
  return cache.activations.back();
}

template <typename Scalar>
const Matrix<Scalar>& Mlp<Scalar>::infer(const Matrix<Scalar>& x, Eigen::Index rows,
                                         MlpCache<Scalar>& cache) const {
  if (layers_.empty()) throw Error(ErrorKind::bad_state, "Mlp::infer: the Mlp has no layers");
  if (x.cols() != in_features_ || rows > x.rows() || rows < 0) {
    throw Error(ErrorKind::out_of_range, "Mlp::infer: x is " + std::to_string(x.rows()) + " x " +
                                             std::to_string(x.cols()) + " for " +
                                             std::to_string(rows) + " rows of " +
                                             std::to_string(in_features_) + " columns");
  }
  prepare_cache(cache);
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const Matrix<Scalar>& in = i == 0 ? x : cache.activations[i];
    Matrix<Scalar>& out = cache.activations[i + 1];
    const Scalar* params = parameters_.data() + layer_offset_[i];
    const int width_in = widths_[i], width_out = widths_[i + 1];
    switch (layers_[i].kind) {
      case LayerKind::linear: {
        // As linear_forward, on the first rows.
        const Eigen::Map<const RowMajorMatrix<Scalar>> weight(params, width_out, width_in);
        const ConstVectorMap<Scalar> bias(params + static_cast<std::size_t>(width_out) * width_in,
                                          width_out);
        grow_rows(out, rows, width_out);
        auto y = out.topRows(rows);
        for (int j = 0; j < width_out; ++j) y.col(j).setConstant(bias(j));
        product_by_rows(y, in.topRows(rows), weight.transpose(), /*accumulate=*/true);
        break;
      }
      case LayerKind::layer_norm:
        grow_rows(cache.normalized[i], rows, width_in);
        if (cache.inv_std[i].size() < rows) cache.inv_std[i].resize(rows);
        grow_rows(out, rows, width_in);
        layer_norm_rows(params, width_in, in.topRows(rows), cache.normalized[i].topRows(rows),
                        cache.inv_std[i].head(rows), out.topRows(rows));
        break;
      case LayerKind::tanh:
      case LayerKind::relu: {
        // Column by column: each column's first rows are contiguous.
        grow_rows(out, rows, width_in);
        for (Eigen::Index j = 0; j < width_in; ++j) {
          activation_values(layers_[i].kind, in.col(j).data(), out.col(j).data(), rows);
        }
        break;
      }
    }
  }
  return cache.activations.back();
}

#define MOFB_INSTANTIATE_MLP_FORWARD(Scalar)                                                    \
  template void Mlp<Scalar>::prepare_cache(MlpCache<Scalar>&) const;                            \
  template const Matrix<Scalar>& Mlp<Scalar>::forward(const Matrix<Scalar>&, MlpCache<Scalar>&) \
      const;                                                                                    \
  template const Matrix<Scalar>& Mlp<Scalar>::infer(const Matrix<Scalar>&, Eigen::Index,        \
                                                    MlpCache<Scalar>&) const;
MOFB_INSTANTIATE_MLP_FORWARD(float)
MOFB_INSTANTIATE_MLP_FORWARD(double)
#undef MOFB_INSTANTIATE_MLP_FORWARD

}  // namespace mofb::core::nn
