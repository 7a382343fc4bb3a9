// The MLP's backward passes: each layer's parameter and input gradients, the checks on a
// recorded pass, and Mlp::backward and Mlp::backward_input.
#include <algorithm>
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

// --- Linear: y = x W^T + b, with W {out, in} row-major followed by b {out}. -----------------

template <typename Scalar>
void linear_parameter_gradients(int in, int out, const ConstMatrixRef<Scalar>& x,
                                const ConstMatrixRef<Scalar>& dy, Scalar* grad) {
  Eigen::Map<RowMajorMatrix<Scalar>> weight_grad(grad, out, in);
  VectorMap<Scalar> bias_grad(grad + static_cast<std::size_t>(out) * in, out);
  product_by_rows(weight_grad, dy.transpose(), x, /*accumulate=*/true);
  bias_grad.noalias() += dy.colwise().sum().transpose();
}

template <typename Scalar>
void linear_input_gradient(const Scalar* params, int in, int out, const ConstMatrixRef<Scalar>& dy,
                           MatrixRef<Scalar> dx) {
  const Eigen::Map<const RowMajorMatrix<Scalar>> weight(params, out, in);
  product_by_rows(dx, dy, weight, /*accumulate=*/false);
}

// --- LayerNorm over the features of each row: gain {width} followed by offset {width}. -------

template <typename Scalar>
void layer_norm_parameter_gradients(int width, const Matrix<Scalar>& x_hat,
                                    const ConstMatrixRef<Scalar>& dy, Scalar* grad) {
  VectorMap<Scalar> gain_grad(grad, width);
  VectorMap<Scalar> offset_grad(grad + width, width);
  gain_grad.noalias() += (dy.array() * x_hat.array()).colwise().sum().matrix().transpose();
  offset_grad.noalias() += dy.colwise().sum().transpose();
}

// With d_x_hat = dy * gain: dx = (1/sigma) (d_x_hat - mean(d_x_hat) - x_hat mean(d_x_hat x_hat))
// per row (docs/fb-training.md, "Gradients"). mean_a and mean_b are per-row workspace.
template <typename Scalar>
void layer_norm_input_gradient(const Scalar* params, int width, const Matrix<Scalar>& x_hat,
                               const Vector<Scalar>& inv_std, const ConstMatrixRef<Scalar>& dy,
                               MatrixRef<Scalar> dx, Vector<Scalar>& mean_a,
                               Vector<Scalar>& mean_b) {
  const ConstVectorMap<Scalar> gain(params, width);
  mean_a.resize(dy.rows());
  mean_b.resize(dy.rows());
  for_each_row_block(dy.rows(), width, [&](Eigen::Index begin, Eigen::Index count) {
    if constexpr (std::is_same_v<Scalar, float>) {
      auto dxb = dx.middleRows(begin, count);
      kernels().layer_norm_gradient(
          dy.middleRows(begin, count).data(), dy.outerStride(),
          x_hat.middleRows(begin, count).data(), x_hat.outerStride(),
          inv_std.segment(begin, count).data(), params, count, width, dxb.data(), dx.outerStride(),
          mean_a.segment(begin, count).data(), mean_b.segment(begin, count).data());
      return;
    }
    auto dxb = dx.middleRows(begin, count);
    const auto x_hat_b = x_hat.middleRows(begin, count);
    auto mean_a_b = mean_a.segment(begin, count);
    auto mean_b_b = mean_b.segment(begin, count);
    dxb.array() =
        dy.middleRows(begin, count).array().rowwise() * gain.transpose().array();  // d_x_hat
    mean_a_b = dxb.rowwise().mean();
    mean_b_b = (dxb.array() * x_hat_b.array()).rowwise().mean();
    // Coefficient-wise, so reading and writing dx in one expression is safe.
    dxb.array() =
        (dxb.array().colwise() - mean_a_b.array() - x_hat_b.array().colwise() * mean_b_b.array())
            .colwise() *
        inv_std.segment(begin, count).array();
  });
}

// --- Activations: their backward passes only need the output. -----------------------------

// dx = kernel(y, dy) column by column (each column's rows are contiguous in all three), in
// fixed blocks of columns that run in parallel.
using GradientKernel = void (*)(const float*, const float*, float*, std::size_t);
void activation_gradient_columns(GradientKernel kernel, const Matrix<float>& y,
                                 const ConstMatrixRef<float>& dy, MatrixRef<float> dx) {
  const Eigen::Index rows = dy.rows();
  const Eigen::Index cols_per_block =
      std::max<Eigen::Index>(1, kElementBlock / std::max<Eigen::Index>(rows, 1));
  const Eigen::Index blocks = (dy.cols() + cols_per_block - 1) / cols_per_block;
  const auto run_block = [&](Eigen::Index block) {
    const Eigen::Index end = std::min(dy.cols(), (block + 1) * cols_per_block);
    for (Eigen::Index j = block * cols_per_block; j < end; ++j) {
      kernel(y.col(j).data(), dy.col(j).data(), dx.col(j).data(), static_cast<std::size_t>(rows));
    }
  };
  if (blocks <= 1) {
    if (blocks == 1) run_block(0);
    return;
  }
  run_chunks(static_cast<int>(blocks), [&](int c) { run_block(c); });
}

template <typename Scalar>
void tanh_input_gradient(const Matrix<Scalar>& y, const ConstMatrixRef<Scalar>& dy,
                         MatrixRef<Scalar> dx) {
  if constexpr (std::is_same_v<Scalar, float>) {
    activation_gradient_columns(kernels().tanh_gradient, y, dy, dx);
  } else {
    dx.array() = dy.array() * (Scalar(1) - y.array().square());
  }
}

// The derivative at 0 is taken as 0, as PyTorch does.
template <typename Scalar>
void relu_input_gradient(const Matrix<Scalar>& y, const ConstMatrixRef<Scalar>& dy,
                         MatrixRef<Scalar> dx) {
  if constexpr (std::is_same_v<Scalar, float>) {
    activation_gradient_columns(kernels().relu_gradient, y, dy, dx);
  } else {
    // A multiply by the 0/1 mask vectorises; select() here compiled to a scalar loop.
    dx.array() = dy.array() * (y.array() > Scalar(0)).template cast<Scalar>();
  }
}

}  // namespace

template <typename Scalar>
void Mlp<Scalar>::check_backward_arguments(const MlpCache<Scalar>& cache, const Matrix<Scalar>& dy,
                                           const Scalar* grad, const Matrix<Scalar>* dx,
                                           bool needs_grad) const {
  if (layers_.empty()) throw Error(ErrorKind::bad_state, "Mlp::backward: the Mlp has no layers");
  // Shapes only, O(layers): enough to rule out reading past a buffer, not a proof that the
  // pass came from this very Mlp.
  bool cache_matches = cache.activations.size() == layers_.size() + 1 &&
                       cache.normalized.size() == layers_.size() &&
                       cache.inv_std.size() == layers_.size();
  const Eigen::Index batch = cache_matches ? cache.activations[0].rows() : 0;
  for (std::size_t i = 0; cache_matches && i < cache.activations.size(); ++i) {
    cache_matches =
        cache.activations[i].rows() == batch && cache.activations[i].cols() == widths_[i];
    if (cache_matches && i < layers_.size() && layers_[i].kind == LayerKind::layer_norm) {
      cache_matches = cache.normalized[i].rows() == batch &&
                      cache.normalized[i].cols() == widths_[i] && cache.inv_std[i].size() == batch;
    }
  }
  if (!cache_matches) {
    throw Error(ErrorKind::out_of_range,
                "Mlp::backward: the cache does not hold a forward pass of this Mlp");
  }
  const Matrix<Scalar>& y = cache.activations.back();
  if (dy.rows() != y.rows() || dy.cols() != y.cols()) {
    throw Error(ErrorKind::out_of_range, "Mlp::backward: dy is " + std::to_string(dy.rows()) + "x" +
                                             std::to_string(dy.cols()) + ", expected " +
                                             std::to_string(y.rows()) + "x" +
                                             std::to_string(y.cols()));
  }
  if (needs_grad && grad == nullptr && !parameters_.empty()) {
    throw Error(ErrorKind::invalid_argument, "Mlp::backward: grad is null");
  }
  if (dx == &dy) throw Error(ErrorKind::invalid_argument, "Mlp::backward: dx is &dy");
}

template <typename Scalar>
void Mlp<Scalar>::backward(const MlpCache<Scalar>& cache, const Matrix<Scalar>& dy, Scalar* grad,
                           Matrix<Scalar>* dx) const {
  check_backward_arguments(cache, dy, grad, dx);
  backward_pass(cache, dy, grad, dx);
}

template <typename Scalar>
void Mlp<Scalar>::backward_input(const MlpCache<Scalar>& cache, const Matrix<Scalar>& dy,
                                 Matrix<Scalar>& dx) const {
  check_backward_arguments(cache, dy, nullptr, &dx, false);
  backward_pass(cache, dy, nullptr, &dx);
}

template <typename Scalar>
void Mlp<Scalar>::backward_pass(const MlpCache<Scalar>& cache, const Matrix<Scalar>& dy,
                                Scalar* grad, Matrix<Scalar>* dx) const {
  const auto workspace_size = static_cast<Eigen::Index>(dy.rows()) * widest_hidden_;
  cache.grad_a.resize(workspace_size);  // no-ops unless the batch size changed
  cache.grad_b.resize(workspace_size);
  if (dx != nullptr) dx->resize(dy.rows(), in_features_);
  // Layer i reads dL/d(its output) from `upstream` and writes dL/d(its input) to the buffer
  // the previous layer reads next: the workspace buffers alternate, so a layer never writes the
  // one it reads, and the first layer writes the caller's dx (or nothing).
  const Scalar* upstream = dy.data();
  for (std::size_t i = layers_.size(); i-- > 0;) {
    Scalar* downstream = nullptr;
    if (i > 0) {
      const bool odd_step = (layers_.size() - 1 - i) % 2 == 1;
      downstream = (odd_step ? cache.grad_b : cache.grad_a).data();
    } else if (dx != nullptr) {
      downstream = dx->data();
    }
    backward_layer(i, cache, upstream, grad, downstream);
    upstream = downstream;
  }
}

template <typename Scalar>
void Mlp<Scalar>::backward_layer(std::size_t layer, const MlpCache<Scalar>& cache,
                                 const Scalar* dy_data, Scalar* grad, Scalar* dx_data) const {
  const Eigen::Index batch = cache.activations[0].rows();
  const int in = widths_[layer];
  const int out = widths_[layer + 1];
  const Eigen::Map<const Matrix<Scalar>> dy(dy_data, batch, out);
  const Scalar* params = parameters_.data() + layer_offset_[layer];
  const Matrix<Scalar>& y = cache.activations[layer + 1];
  // Only layers with parameters touch grad, which is null when there are none or when only the
  // input's gradient is wanted (backward_input).
  if (grad != nullptr) {
    switch (layers_[layer].kind) {
      case LayerKind::linear:
        linear_parameter_gradients<Scalar>(in, out, cache.activations[layer], dy,
                                           grad + layer_offset_[layer]);
        break;
      case LayerKind::layer_norm:
        layer_norm_parameter_gradients<Scalar>(in, cache.normalized[layer], dy,
                                               grad + layer_offset_[layer]);
        break;
      case LayerKind::tanh:
      case LayerKind::relu:
        break;
    }
  }
  if (dx_data == nullptr) return;
  Eigen::Map<Matrix<Scalar>> dx(dx_data, batch, in);
  switch (layers_[layer].kind) {
    case LayerKind::linear:
      linear_input_gradient<Scalar>(params, in, out, dy, dx);
      break;
    case LayerKind::layer_norm:
      layer_norm_input_gradient<Scalar>(params, in, cache.normalized[layer], cache.inv_std[layer],
                                        dy, dx, cache.row_mean_a, cache.row_mean_b);
      break;
    case LayerKind::tanh:
      tanh_input_gradient<Scalar>(y, dy, dx);
      break;
    case LayerKind::relu:
      relu_input_gradient<Scalar>(y, dy, dx);
      break;
  }
}

#define MOFB_INSTANTIATE_MLP_BACKWARD(Scalar)                                                     \
  template void Mlp<Scalar>::check_backward_arguments(                                            \
      const MlpCache<Scalar>&, const Matrix<Scalar>&, const Scalar*, const Matrix<Scalar>*, bool) \
      const;                                                                                      \
  template void Mlp<Scalar>::backward(const MlpCache<Scalar>&, const Matrix<Scalar>&, Scalar*,    \
                                      Matrix<Scalar>*) const;                                     \
  template void Mlp<Scalar>::backward_input(const MlpCache<Scalar>&, const Matrix<Scalar>&,       \
                                            Matrix<Scalar>&) const;                               \
  template void Mlp<Scalar>::backward_pass(const MlpCache<Scalar>&, const Matrix<Scalar>&,        \
                                           Scalar*, Matrix<Scalar>*) const;                       \
  template void Mlp<Scalar>::backward_layer(std::size_t, const MlpCache<Scalar>&, const Scalar*,  \
                                            Scalar*, Scalar*) const;
MOFB_INSTANTIATE_MLP_BACKWARD(float)
MOFB_INSTANTIATE_MLP_BACKWARD(double)
#undef MOFB_INSTANTIATE_MLP_BACKWARD

}  // namespace mofb::core::nn
