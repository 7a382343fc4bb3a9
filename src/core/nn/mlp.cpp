#include "core/nn/mlp.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "core/nn/gemm.h"
#include "core/nn/kernels.h"
#include "core/nn/orthogonal.h"
#include "core/util/error.h"
#include "core/util/parallel.h"

// Allocation discipline. Every matrix a pass writes lives in the MlpCache (or in the caller's
// dx) and is assigned from an expression of its own size, so Eigen keeps the storage and
// reallocates only when the batch size (or the network) changes; backward's gradients share
// two workspace buffers sized for the widest layer, so layers of different widths do not
// resize them either. Products go through product_by_rows() (util/parallel.h: fixed row
// blocks, so any thread count gives the same bits), each block `dst.noalias() += a * b`, which
// evaluates straight into dst, and error messages are built only when an error is thrown (a
// std::string per call would allocate). What remains is inside the GEMM: Eigen's own GEMM packs its
// operands on the stack below 128 KiB and on the heap above (two allocations per 1024 x 1024
// product), while with EIGEN_USE_BLAS OpenBLAS packs into a pool it allocates once - but its
// multi-threaded driver allocates once per ?gemm_ call. Measured with a malloc-counting harness
// (OpenBLAS 0.3.21): 0 allocations per warmed-up forward + backward with EIGEN_USE_BLAS and one
// OpenBLAS thread. MlpCache.KeepsItsBuffersForTheSameBatchSize checks that the buffers stay put.

namespace mofb::core::nn {
namespace {

using Eigen::Dynamic;
using Eigen::RowMajor;

template <typename Scalar>
using RowMajorMatrix = Eigen::Matrix<Scalar, Dynamic, Dynamic, RowMajor>;
template <typename Scalar>
using ConstVectorMap = Eigen::Map<const Vector<Scalar>>;
template <typename Scalar>
using VectorMap = Eigen::Map<Vector<Scalar>>;
// Backward reads and writes gradients that live in the caller's matrices or in the cache's
// flat workspace; Refs take both without copying.
template <typename Scalar>
using ConstMatrixRef = Eigen::Ref<const Matrix<Scalar>>;
template <typename Scalar>
using MatrixRef = Eigen::Ref<Matrix<Scalar>>;

// A matrix's storage as a flat array, for element-wise passes cut into blocks.
template <typename Scalar>
using FlatMap = Eigen::Map<Eigen::Array<Scalar, Dynamic, 1>>;
template <typename Scalar>
using ConstFlatMap = Eigen::Map<const Eigen::Array<Scalar, Dynamic, 1>>;

// PyTorch's nn.LayerNorm default.
constexpr double kLayerNormEpsilon = 1e-5;

std::string layer_name(std::size_t layer) { return "Mlp: layer " + std::to_string(layer); }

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

void require_width_kept(const LayerSpec& layer, int width, std::size_t index) {
  if (layer.out_features != 0 && layer.out_features != width) {
    throw Error(ErrorKind::invalid_argument, layer_name(index) + " keeps the width " +
                                                 std::to_string(width) + " but has out_features " +
                                                 std::to_string(layer.out_features));
  }
}

}  // namespace

template <typename Scalar>
Mlp<Scalar>::Mlp(int in_features, const std::vector<LayerSpec>& layers)
    : in_features_(in_features), layers_(layers) {
  if (in_features < 1) {
    throw Error(ErrorKind::invalid_argument,
                "Mlp: in_features is " + std::to_string(in_features) + ", expected >= 1");
  }
  if (layers.empty()) throw Error(ErrorKind::invalid_argument, "Mlp: no layers");
  int width = in_features;
  widths_.push_back(width);
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const LayerSpec& layer = layers[i];
    const std::string prefix = std::to_string(i);
    layer_offset_.push_back(tensors_.empty() ? 0 : tensors_.back().offset + tensors_.back().size);
    switch (layer.kind) {
      case LayerKind::linear:
        if (layer.out_features < 1) {
          throw Error(ErrorKind::invalid_argument, layer_name(i) + " (linear) has out_features " +
                                                       std::to_string(layer.out_features) +
                                                       ", expected >= 1");
        }
        add_tensor(prefix + ".weight", {layer.out_features, width});
        add_tensor(prefix + ".bias", {layer.out_features});
        width = layer.out_features;
        break;
      case LayerKind::layer_norm:
        require_width_kept(layer, width, i);
        add_tensor(prefix + ".gain", {width});
        add_tensor(prefix + ".offset", {width});
        break;
      case LayerKind::tanh:
      case LayerKind::relu:
        require_width_kept(layer, width, i);
        break;
      default:
        throw Error(ErrorKind::invalid_argument, layer_name(i) + " has an unknown kind");
    }
    widths_.push_back(width);
  }
  out_features_ = width;
  // The widths between layers, whose gradients backward() keeps in the workspace.
  const auto hidden_begin = widths_.begin() + 1;
  const auto hidden_end = widths_.end() - 1;
  widest_hidden_ = hidden_begin == hidden_end ? 0 : *std::max_element(hidden_begin, hidden_end);
  parameters_.assign(tensors_.empty() ? 0 : tensors_.back().offset + tensors_.back().size,
                     Scalar(0));
}

template <typename Scalar>
void Mlp<Scalar>::add_tensor(const std::string& name, std::vector<std::int64_t> shape) {
  TensorInfo tensor;
  tensor.name = name;
  tensor.offset = tensors_.empty() ? 0 : tensors_.back().offset + tensors_.back().size;
  tensor.size = 1;
  for (const std::int64_t extent : shape) tensor.size *= static_cast<std::size_t>(extent);
  tensor.shape = std::move(shape);
  tensors_.push_back(std::move(tensor));
}

template <typename Scalar>
void Mlp<Scalar>::initialize(RandomStream& stream, double gain) {
  if (!std::isfinite(gain)) {
    throw Error(ErrorKind::invalid_argument, "Mlp::initialize: gain is not finite");
  }
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    Scalar* params = parameters_.data() + layer_offset_[i];
    const int in = widths_[i];
    const int out = widths_[i + 1];
    switch (layers_[i].kind) {
      case LayerKind::linear:
        fill_orthogonal(stream, out, in, gain, params);
        std::fill_n(params + static_cast<std::size_t>(out) * in, out, Scalar(0));
        break;
      case LayerKind::layer_norm:
        std::fill_n(params, in, Scalar(1));
        std::fill_n(params + in, in, Scalar(0));
        break;
      case LayerKind::tanh:
      case LayerKind::relu:
        break;
    }
  }
}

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

template <typename Scalar>
bool Mlp<Scalar>::same_architecture(const Mlp& other) const {
  if (in_features_ != other.in_features_ || layers_.size() != other.layers_.size()) return false;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    // Widths are compared rather than the specs: a non-linear layer may spell its width as 0.
    if (layers_[i].kind != other.layers_[i].kind || widths_[i + 1] != other.widths_[i + 1]) {
      return false;
    }
  }
  return true;
}

template <typename Scalar>
void Mlp<Scalar>::copy_parameters_from(const Mlp& other) {
  if (!same_architecture(other)) {
    throw Error(ErrorKind::invalid_argument,
                "Mlp::copy_parameters_from: the two Mlps have different architectures");
  }
  std::copy(other.parameters_.begin(), other.parameters_.end(), parameters_.begin());
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace mofb::core::nn
