// Multi-layer perceptrons with hand-written backward passes.
//
// An Mlp is a chain of layers (Linear, LayerNorm, Tanh, ReLU) over a batch stored as an
// Eigen matrix with one row per sample. All parameters of an Mlp live in one contiguous
// array, and so do their gradients: optimisers, Polyak averaging and checkpoints work on flat
// arrays, while each layer sees Eigen::Map views into them. Templated on the scalar so the
// gradient checks can run in double while training runs in float.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/util/random.h"

namespace mofb::core::nn {

template <typename Scalar>
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  // rows = samples

enum class LayerKind { linear, layer_norm, tanh, relu };

struct LayerSpec {
  LayerKind kind;
  int out_features = 0;  // linear only: the output width
};

// Where one named parameter tensor lives in the flat parameter array. Linear weights have
// shape {out, in} (row-major in the flat array, as PyTorch stores them), biases and LayerNorm
// gains/offsets shape {features}.
struct TensorInfo {
  std::string name;  // e.g. "0.weight", "0.bias", "1.gain", "1.offset"
  std::vector<std::int64_t> shape;
  std::size_t offset = 0;  // in elements
  std::size_t size = 0;
};

template <typename Scalar>
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

// What one forward pass records for backward(), plus backward's workspace. Every matrix keeps
// its storage between calls and is resized only when the batch size changes, so once warmed up
// a forward/backward pair at a fixed batch size allocates nothing. One cache per concurrent
// caller; a cache may move between Mlps of different shapes (it is rebuilt on first use).
// Makes m at least `rows` x `cols` without shrinking it: it is reallocated only when it has
// too few rows or other columns. The caller uses m.topRows(rows).
template <typename Scalar>
void grow_rows(Matrix<Scalar>& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.cols() != cols || m.rows() < rows) m.resize(rows, cols);
}

template <typename Scalar>
struct MlpCache {
  // activations[0] is a copy of the input, so backward() does not depend on the caller keeping
  // x alive; activations[i + 1] is the output of layer i.
  std::vector<Matrix<Scalar>> activations;
  // Per layer, used by LayerNorm layers only (left empty for the others): the normalised input
  // x_hat = (x - mean) / sigma and 1/sigma of each row.
  std::vector<Matrix<Scalar>> normalized;
  std::vector<Vector<Scalar>> inv_std;
  // Backward workspace: the gradient with respect to each hidden activation goes alternately
  // into grad_a and grad_b, read as batch x width column-major matrices. Each holds
  // batch x (widest hidden activation) values, so a narrower layer uses a prefix instead of
  // reallocating; row_mean_a and row_mean_b are LayerNorm's per-row reductions. Mutable
  // because backward() only reads the recorded pass but still needs scratch space; a cache is
  // never shared between threads, so this is safe.
  mutable Vector<Scalar> grad_a, grad_b;
  mutable Vector<Scalar> row_mean_a, row_mean_b;
};

template <typename Scalar>
class Mlp {
 public:
  Mlp() = default;
  // Lays out the parameters (all zero until initialize() or copy_parameters_from()). Throws
  // Error(invalid_argument) unless in_features >= 1, there is at least one layer, every linear
  // layer has out_features >= 1 and every other layer has out_features 0 or equal to its
  // input width (LayerNorm, Tanh and ReLU keep the width).
  Mlp(int in_features, const std::vector<LayerSpec>& layers);

  int in_features() const { return in_features_; }
  int out_features() const { return out_features_; }
  const std::vector<LayerSpec>& layers() const { return layers_; }

  // The flat parameter array and the tensors in it.
  std::size_t num_parameters() const { return parameters_.size(); }
  Scalar* parameters() { return parameters_.data(); }
  const Scalar* parameters() const { return parameters_.data(); }
  const std::vector<TensorInfo>& tensors() const { return tensors_; }

  // Orthogonal weights with the given gain (Saxe et al. 2014), zero biases, LayerNorm gain 1
  // and offset 0 - the initialisation of the reference FB implementation. Draws the linear
  // layers' weights from `stream` in layer order, as torch.nn.init.orthogonal_ does (see
  // orthogonal.h), so the result depends only on the stream. Error(invalid_argument) for a
  // non-finite gain.
  void initialize(RandomStream& stream, double gain = 1.0);

  // y = mlp(x) for a batch x (rows = samples, in_features columns). Fills `cache` with what
  // backward() needs and returns a reference to the output, which lives in the cache.
  // Error(out_of_range) if x does not have in_features columns, Error(bad_state) for a
  // default-constructed Mlp.
  const Matrix<Scalar>& forward(const Matrix<Scalar>& x, MlpCache<Scalar>& cache) const;

  // Inference on the first `rows` rows of x (x may have more): the same arithmetic as
  // forward(), bit for bit, without recording the input for backward(). The cache's matrices
  // only grow (grow_rows), so a caller whose batch shrinks from call to call, as lockstep
  // rollouts do when episodes end, allocates nothing once it has seen its largest batch. The
  // output is the first `rows` rows of the returned matrix; the rows below are stale.
  const Matrix<Scalar>& infer(const Matrix<Scalar>& x, Eigen::Index rows,
                              MlpCache<Scalar>& cache) const;

  // Backpropagates dL/dy (same shape as the last forward output) through the pass recorded in
  // `cache`: ADDS the parameter gradients into `grad` (num_parameters() values, same layout
  // as parameters()) and, if dx is not null, writes dL/dx (resizing it as needed; it must not
  // be &dy). Error(out_of_range) if dy or the cache do not match this network,
  // Error(invalid_argument) for a null grad or dx == &dy.
  void backward(const MlpCache<Scalar>& cache, const Matrix<Scalar>& dy, Scalar* grad,
                Matrix<Scalar>* dx) const;
  // backward() for dL/dx alone: writes dx and computes no parameter gradient (an actor's
  // gradient through a critic whose own weights it does not train). The same errors.
  void backward_input(const MlpCache<Scalar>& cache, const Matrix<Scalar>& dy,
                      Matrix<Scalar>& dx) const;

  // Copies parameters from an Mlp of the same architecture (target networks); throws
  // Error(invalid_argument) if in_features or any layer differ.
  void copy_parameters_from(const Mlp& other);

 private:
  int in_features_ = 0;
  int out_features_ = 0;
  std::vector<LayerSpec> layers_;
  std::vector<int> widths_;                // input width of each layer, then the output width
  std::vector<std::size_t> layer_offset_;  // first parameter of each layer
  int widest_hidden_ = 0;  // the largest of widths_[1 .. layers - 1], 0 for a single layer
  std::vector<Scalar> parameters_;
  std::vector<TensorInfo> tensors_;

  void add_tensor(const std::string& name, std::vector<std::int64_t> shape);
  void prepare_cache(MlpCache<Scalar>& cache) const;
  void check_backward_arguments(const MlpCache<Scalar>& cache, const Matrix<Scalar>& dy,
                                const Scalar* grad, const Matrix<Scalar>* dx,
                                bool needs_grad = true) const;
  // The backward loop; a null grad skips every parameter gradient.
  void backward_pass(const MlpCache<Scalar>& cache, const Matrix<Scalar>& dy, Scalar* grad,
                     Matrix<Scalar>* dx) const;
  void backward_layer(std::size_t layer, const MlpCache<Scalar>& cache, const Scalar* dy,
                      Scalar* grad, Scalar* dx) const;
  bool same_architecture(const Mlp& other) const;
};

extern template class Mlp<float>;
extern template class Mlp<double>;

// Adam (Kingma & Ba 2015) over a flat parameter array, with bias correction, as PyTorch's
// torch.optim.Adam without weight decay.
template <typename Scalar>
class Adam {
 public:
  struct Config {
    double learning_rate = 1e-4;
    double beta1 = 0.9;
    double beta2 = 0.999;
    double epsilon = 1e-8;
  };

  Adam() = default;
  // Zero moments. Error(invalid_argument) unless learning_rate >= 0, 0 <= beta1, beta2 < 1 and
  // epsilon >= 0 (PyTorch's checks), all finite.
  Adam(std::size_t num_parameters, const Config& config);

  // One update of params from grad (both num_parameters long). Error(invalid_argument) for
  // null arrays, Error(out_of_range) if first_moment() and second_moment() were resized apart.
  void step(Scalar* params, const Scalar* grad);

  const Config& config() const { return config_; }
  void set_learning_rate(double lr) { config_.learning_rate = lr; }
  std::uint64_t steps() const { return steps_; }
  // The optimiser state, for checkpoints.
  std::vector<Scalar>& first_moment() { return m_; }
  std::vector<Scalar>& second_moment() { return v_; }
  void set_steps(std::uint64_t steps) { steps_ = steps; }

 private:
  Config config_;
  std::vector<Scalar> m_, v_;
  std::uint64_t steps_ = 0;
};

extern template class Adam<float>;
extern template class Adam<double>;

// target <- (1 - tau) * target + tau * online, element-wise over n values. tau = 0 leaves
// target unchanged and tau = 1 copies online exactly. Error(invalid_argument) unless
// 0 <= tau <= 1, or for null arrays when n > 0.
template <typename Scalar>
void polyak_update(Scalar* target, const Scalar* online, std::size_t n, double tau);

}  // namespace mofb::core::nn
