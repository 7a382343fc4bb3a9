// Tests of core/nn/mlp: the forward formulas of each layer, hand-written gradients against
// central finite differences (in double), float/double agreement, the flat parameter layout,
// orthogonal initialisation, cache reuse and argument checking.
#include <gtest/gtest.h>

#include "core_errors.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "core/nn/mlp.h"
#include "core/util/error.h"
#include "core/util/random.h"

namespace mofb::core::nn {
namespace {

using MatrixD = Matrix<double>;
using MatrixF = Matrix<float>;
template <typename Scalar>
using RowMajorMap =
    Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

LayerSpec linear(int out) { return {LayerKind::linear, out}; }
LayerSpec layer_norm() { return {LayerKind::layer_norm}; }
LayerSpec tanh_layer() { return {LayerKind::tanh}; }
LayerSpec relu() { return {LayerKind::relu}; }

// docs/fb-training.md, "Networks": the F trunk followed by one head, and B (before its
// normalisation).
std::vector<LayerSpec> forward_map_layers(int hidden, int out) {
  return {linear(hidden), layer_norm(), tanh_layer(),   linear(hidden), relu(),
          linear(hidden), relu(),       linear(hidden), relu(),         linear(out)};
}
std::vector<LayerSpec> backward_map_layers(int hidden, int d) {
  return {linear(hidden), layer_norm(), tanh_layer(), linear(hidden), relu(), linear(d)};
}

MatrixD random_matrix(RandomStream& stream, int rows, int cols, double scale = 1.0) {
  MatrixD m(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) m(i, j) = scale * stream.normal();
  }
  return m;
}

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Every parameter N(0, scale^2), LayerNorm gains around 1. Unlike initialize(), biases and
// offsets are non-zero and gains not 1, so that every term of the gradients matters.
void randomize_parameters(Mlp<double>& net, RandomStream& stream, double scale) {
  for (const TensorInfo& tensor : net.tensors()) {
    const double center = ends_with(tensor.name, ".gain") ? 1.0 : 0.0;
    for (std::size_t k = 0; k < tensor.size; ++k) {
      net.parameters()[tensor.offset + k] = center + scale * stream.normal();
    }
  }
}

// --- Gradient checks ------------------------------------------------------------------------

// L = sum(C .* Y): a random linear functional of the output, so dL/dY = C.
double weighted_output_sum(const Mlp<double>& net, const MatrixD& x, const MatrixD& c) {
  MlpCache<double> cache;
  return (net.forward(x, cache).array() * c.array()).sum();
}

// Central difference of loss() in `variable`, divided by the step actually taken (x + h and
// x - h are rounded).
double central_difference(const std::function<double()>& loss, double& variable) {
  constexpr double kStep = 1e-5;
  const double saved = variable;
  const double up = saved + kStep;
  const double down = saved - kStep;
  variable = up;
  const double loss_up = loss();
  variable = down;
  const double loss_down = loss();
  variable = saved;
  return (loss_up - loss_down) / (up - down);
}

// max_k |a_k - n_k| / max(|a_k|, |n_k|, floor) with floor = 1e-3 max_k |n_k|: a relative
// error for every component except those a thousand times smaller than the largest, which
// are measured against the gradient's scale (their finite differences are mostly rounding).
double max_relative_error(const std::vector<double>& analytic, const std::vector<double>& numeric) {
  double largest = 0.0;
  for (const double n : numeric) largest = std::max(largest, std::abs(n));
  const double floor = 1e-3 * largest;
  double worst = 0.0;
  for (std::size_t k = 0; k < analytic.size(); ++k) {
    const double scale = std::max({std::abs(analytic[k]), std::abs(numeric[k]), floor});
    if (scale > 0.0) worst = std::max(worst, std::abs(analytic[k] - numeric[k]) / scale);
  }
  return worst;
}

struct GradientErrors {
  double parameters = 0.0;
  double inputs = 0.0;
};

GradientErrors check_gradients(Mlp<double>& net, MatrixD x, const MatrixD& c) {
  MlpCache<double> cache;
  net.forward(x, cache);
  std::vector<double> analytic_parameters(net.num_parameters(), 0.0);
  MatrixD analytic_dx;
  net.backward(cache, c, analytic_parameters.data(), &analytic_dx);

  const auto loss = [&] { return weighted_output_sum(net, x, c); };
  std::vector<double> numeric_parameters(net.num_parameters());
  for (std::size_t k = 0; k < net.num_parameters(); ++k) {
    numeric_parameters[k] = central_difference(loss, net.parameters()[k]);
  }
  std::vector<double> analytic_inputs, numeric_inputs;
  for (int j = 0; j < x.cols(); ++j) {
    for (int i = 0; i < x.rows(); ++i) {
      analytic_inputs.push_back(analytic_dx(i, j));
      numeric_inputs.push_back(central_difference(loss, x(i, j)));
    }
  }
  return {max_relative_error(analytic_parameters, numeric_parameters),
          max_relative_error(analytic_inputs, numeric_inputs)};
}

// The smallest |input| of any ReLU layer: finite differences straddle a kink only when it is
// below the step times that input's sensitivity, about 1e-5 here.
double closest_relu_input_to_kink(const Mlp<double>& net, const MatrixD& x) {
  MlpCache<double> cache;
  net.forward(x, cache);
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < net.layers().size(); ++i) {
    if (net.layers()[i].kind == LayerKind::relu) {
      closest = std::min(closest, cache.activations[i].cwiseAbs().minCoeff());
    }
  }
  return closest;
}

constexpr double kGradientTolerance = 1e-6;

// Sizes are chosen so that rows + cols + depth >= 20 for every product, where Eigen switches
// from its coefficient-wise product to GEMM (and, with EIGEN_USE_BLAS, to ?gemm_): the checks
// cover the code path that training uses.
void expect_gradients_match(const char* what, Mlp<double>& net, const MatrixD& x,
                            const MatrixD& c) {
  const GradientErrors errors = check_gradients(net, x, c);
  std::cout << "[gradient check] " << what << ": max relative error parameters "
            << errors.parameters << ", inputs " << errors.inputs << "\n";
  ::testing::Test::RecordProperty("max_relative_error_parameters",
                                  std::to_string(errors.parameters));
  ::testing::Test::RecordProperty("max_relative_error_inputs", std::to_string(errors.inputs));
  EXPECT_LT(errors.parameters, kGradientTolerance);
  EXPECT_LT(errors.inputs, kGradientTolerance);
}

TEST(MlpGradientCheck, Linear) {
  RandomStream stream(1, 100);
  Mlp<double> net(7, {linear(6)});
  randomize_parameters(net, stream, 0.5);
  const MatrixD x = random_matrix(stream, 10, 7);
  const MatrixD c = random_matrix(stream, 10, 6);
  expect_gradients_match("Linear(7->6)", net, x, c);
}

TEST(MlpGradientCheck, LayerNorm) {
  RandomStream stream(2, 100);
  Mlp<double> net(9, {layer_norm()});
  randomize_parameters(net, stream, 0.5);
  // Rows with non-zero means and different spreads.
  MatrixD x = random_matrix(stream, 10, 9, 2.0);
  for (int i = 0; i < x.rows(); ++i) x.row(i).array() += 0.5 * i - 2.0;
  const MatrixD c = random_matrix(stream, 10, 9);
  expect_gradients_match("LayerNorm(9)", net, x, c);
}

TEST(MlpGradientCheck, Tanh) {
  RandomStream stream(3, 100);
  Mlp<double> net(9, {tanh_layer()});
  const MatrixD x = random_matrix(stream, 10, 9, 1.5);
  const MatrixD c = random_matrix(stream, 10, 9);
  expect_gradients_match("Tanh", net, x, c);
}

TEST(MlpGradientCheck, Relu) {
  RandomStream stream(4, 100);
  Mlp<double> net(9, {relu()});
  // Away from the kink by construction: |x| >= 0.1.
  MatrixD x = random_matrix(stream, 10, 9);
  x = x.unaryExpr([](double v) { return v < 0.0 ? v - 0.1 : v + 0.1; });
  const MatrixD c = random_matrix(stream, 10, 9);
  expect_gradients_match("ReLU", net, x, c);
}

TEST(MlpGradientCheck, ForwardMapStack) {
  RandomStream stream(5, 100);
  Mlp<double> net(6, forward_map_layers(10, 6));  // d = 3, A = 2
  randomize_parameters(net, stream, 0.4);
  const MatrixD x = random_matrix(stream, 10, 6);
  const MatrixD c = random_matrix(stream, 10, 6);
  ASSERT_GT(closest_relu_input_to_kink(net, x), 1e-3) << "pick another seed";
  expect_gradients_match("F trunk + head", net, x, c);
}

TEST(MlpGradientCheck, BackwardMapStack) {
  RandomStream stream(6, 100);
  Mlp<double> net(8, backward_map_layers(11, 4));
  randomize_parameters(net, stream, 0.4);
  const MatrixD x = random_matrix(stream, 10, 8);
  const MatrixD c = random_matrix(stream, 10, 4);
  ASSERT_GT(closest_relu_input_to_kink(net, x), 1e-3) << "pick another seed";
  expect_gradients_match("B", net, x, c);
}

// infer() on the first rows of a batch equals forward() on those rows bit for bit, for float
// (the rollouts' type) and batches that shrink, grow and shrink again, and its cache keeps its
// storage once it has seen the largest batch.
TEST(MlpInfer, FirstRowsEqualForwardBitForBitWithACacheThatOnlyGrows) {
  RandomStream stream(8, 100);
  Mlp<float> net(6, forward_map_layers(40, 12));
  {
    Mlp<double> reference(6, forward_map_layers(40, 12));
    randomize_parameters(reference, stream, 0.4);
    for (std::size_t k = 0; k < net.num_parameters(); ++k) {
      net.parameters()[k] = static_cast<float>(reference.parameters()[k]);
    }
  }
  const MatrixF all = random_matrix(stream, 300, 6).cast<float>();
  MlpCache<float> infer_cache;
  const float* storage = nullptr;
  for (const int rows : {300, 257, 64, 31, 1, 120, 299}) {
    const MatrixF x = all.topRows(rows);
    MlpCache<float> fresh;
    const MatrixF expected = net.forward(x, fresh);
    const MatrixF& got = net.infer(all, rows, infer_cache);
    ASSERT_GE(got.rows(), rows);
    EXPECT_EQ(got.rows(), 300) << "the cache shrank";
    for (int j = 0; j < expected.cols(); ++j) {
      for (int i = 0; i < rows; ++i) {
        ASSERT_EQ(got(i, j), expected(i, j))
            << "rows " << rows << ", element (" << i << ", " << j << ")";
      }
    }
    if (storage == nullptr) storage = got.data();
    EXPECT_EQ(got.data(), storage) << "the output was reallocated at " << rows << " rows";
  }
  EXPECT_THROW(net.infer(all, 301, infer_cache), Error);
}

// --- Forward formulas, against direct implementations ---------------------------------------

TEST(MlpForward, LinearComputesXTimesWTransposePlusBias) {
  RandomStream stream(7, 100);
  Mlp<double> net(16, {linear(9)});
  randomize_parameters(net, stream, 1.0);
  const MatrixD x = random_matrix(stream, 12, 16);
  MlpCache<double> cache;
  const MatrixD& y = net.forward(x, cache);
  const double* w = net.parameters();
  const double* b = w + 9 * 16;
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 9; ++j) {
      double expected = b[j];
      for (int k = 0; k < 16; ++k) expected += x(i, k) * w[j * 16 + k];
      EXPECT_NEAR(y(i, j), expected, 1e-12);
    }
  }
}

TEST(MlpForward, LayerNormNormalisesEachRowWithBiasedVariance) {
  RandomStream stream(8, 100);
  Mlp<double> net(6, {layer_norm()});
  randomize_parameters(net, stream, 0.5);
  MatrixD x = random_matrix(stream, 5, 6, 3.0);
  x.row(2).array() += 100.0;
  MlpCache<double> cache;
  const MatrixD& y = net.forward(x, cache);
  const double* gain = net.parameters();
  const double* offset = gain + 6;
  for (int i = 0; i < 5; ++i) {
    double mean = 0.0;
    for (int k = 0; k < 6; ++k) mean += x(i, k) / 6.0;
    double variance = 0.0;
    for (int k = 0; k < 6; ++k) variance += (x(i, k) - mean) * (x(i, k) - mean) / 6.0;
    for (int k = 0; k < 6; ++k) {
      const double expected = gain[k] * (x(i, k) - mean) / std::sqrt(variance + 1e-5) + offset[k];
      EXPECT_NEAR(y(i, k), expected, 1e-12);
    }
  }
}

TEST(MlpForward, TanhAndRelu) {
  RandomStream stream(9, 100);
  const MatrixD x = random_matrix(stream, 7, 5, 2.0);
  Mlp<double> tanh_net(5, {tanh_layer()});
  Mlp<double> relu_net(5, {relu()});
  MlpCache<double> tanh_cache, relu_cache;
  const MatrixD& t = tanh_net.forward(x, tanh_cache);
  const MatrixD& r = relu_net.forward(x, relu_cache);
  for (int i = 0; i < 7; ++i) {
    for (int k = 0; k < 5; ++k) {
      EXPECT_NEAR(t(i, k), std::tanh(x(i, k)), 1e-15);
      EXPECT_EQ(r(i, k), std::max(x(i, k), 0.0));
    }
  }
}

TEST(MlpForward, LayerNormOfAConstantRowIsTheOffset) {
  Mlp<float> net(5, {layer_norm()});
  for (std::size_t k = 0; k < 10; ++k) net.parameters()[k] = 0.25f * static_cast<float>(k) - 1.0f;
  MatrixF x(3, 5);
  x.row(0).setConstant(3.0f);
  x.row(1).setConstant(-1e6f);
  x.row(2) << 1.0f, -2.0f, 0.5f, 4.0f, 0.0f;
  MlpCache<float> cache;
  const MatrixF& y = net.forward(x, cache);
  EXPECT_TRUE(y.allFinite());
  for (int row = 0; row < 2; ++row) {
    for (int k = 0; k < 5; ++k) EXPECT_EQ(y(row, k), net.parameters()[5 + k]) << row << "," << k;
  }
  MatrixF dy = MatrixF::Ones(3, 5);
  dy(0, 1) = -2.0f;
  std::vector<float> grad(net.num_parameters(), 0.0f);
  MatrixF dx;
  net.backward(cache, dy, grad.data(), &dx);
  EXPECT_TRUE(dx.allFinite());
  for (const float g : grad) EXPECT_TRUE(std::isfinite(g));
}

TEST(Mlp, FloatAndDoubleAgree) {
  RandomStream stream(10, 100);
  Mlp<double> net_double(12, forward_map_layers(64, 10));
  randomize_parameters(net_double, stream, 0.125);  // keeps pre-activations of order 1
  Mlp<float> net_float(12, forward_map_layers(64, 10));
  // Both compute from the same float-representable parameters and inputs, so the difference
  // is float arithmetic alone.
  for (std::size_t k = 0; k < net_double.num_parameters(); ++k) {
    net_float.parameters()[k] = static_cast<float>(net_double.parameters()[k]);
    net_double.parameters()[k] = net_float.parameters()[k];
  }
  const MatrixF x_float = random_matrix(stream, 32, 12).cast<float>();
  const MatrixD x_double = x_float.cast<double>();
  MlpCache<double> cache_double;
  MlpCache<float> cache_float;
  const MatrixD& y_double = net_double.forward(x_double, cache_double);
  const MatrixF& y_float = net_float.forward(x_float, cache_float);
  const double output_error =
      (y_float.cast<double>() - y_double).cwiseAbs().maxCoeff() / y_double.cwiseAbs().maxCoeff();
  std::cout << "[float vs double] max |y_f - y_d| / max |y_d| = " << output_error << "\n";
  EXPECT_LT(output_error, 1e-5);

  const MatrixD c = random_matrix(stream, 32, 10);
  std::vector<double> grad_double(net_double.num_parameters(), 0.0);
  std::vector<float> grad_float(net_float.num_parameters(), 0.0f);
  MatrixD dx_double;
  MatrixF dx_float;
  net_double.backward(cache_double, c, grad_double.data(), &dx_double);
  net_float.backward(cache_float, c.cast<float>(), grad_float.data(), &dx_float);
  double largest = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < grad_double.size(); ++k) {
    largest = std::max(largest, std::abs(grad_double[k]));
    worst = std::max(worst, std::abs(grad_float[k] - grad_double[k]));
  }
  std::cout << "[float vs double] gradients: max abs difference / max |grad| = " << worst / largest
            << "\n";
  EXPECT_LT(worst / largest, 1e-5);
  EXPECT_LT(
      (dx_float.cast<double>() - dx_double).cwiseAbs().maxCoeff() / dx_double.cwiseAbs().maxCoeff(),
      1e-5);
}

// --- Parameter layout -----------------------------------------------------------------------

TEST(MlpLayout, TensorsFollowTheLayerListContiguously) {
  Mlp<float> net(3, {linear(4), layer_norm(), tanh_layer(), linear(2), relu()});
  struct Expected {
    const char* name;
    std::vector<std::int64_t> shape;
    std::size_t offset, size;
  };
  const std::vector<Expected> expected = {{"0.weight", {4, 3}, 0, 12}, {"0.bias", {4}, 12, 4},
                                          {"1.gain", {4}, 16, 4},      {"1.offset", {4}, 20, 4},
                                          {"3.weight", {2, 4}, 24, 8}, {"3.bias", {2}, 32, 2}};
  ASSERT_EQ(net.tensors().size(), expected.size());
  for (std::size_t t = 0; t < expected.size(); ++t) {
    const TensorInfo& tensor = net.tensors()[t];
    EXPECT_EQ(tensor.name, expected[t].name);
    EXPECT_EQ(tensor.shape, expected[t].shape);
    EXPECT_EQ(tensor.offset, expected[t].offset);
    EXPECT_EQ(tensor.size, expected[t].size);
  }
  EXPECT_EQ(net.num_parameters(), 34u);
  EXPECT_EQ(net.in_features(), 3);
  EXPECT_EQ(net.out_features(), 2);
}

TEST(MlpLayout, SizesMatchShapesAndTileTheArray) {
  const Mlp<double> net(10, forward_map_layers(32, 12));
  std::size_t next = 0;
  for (const TensorInfo& tensor : net.tensors()) {
    std::size_t product = 1;
    for (const std::int64_t extent : tensor.shape) product *= static_cast<std::size_t>(extent);
    EXPECT_EQ(tensor.size, product) << tensor.name;
    EXPECT_EQ(tensor.offset, next) << tensor.name;
    next = tensor.offset + tensor.size;
  }
  EXPECT_EQ(next, net.num_parameters());
  EXPECT_EQ(net.num_parameters(), 10u * 32 + 32 + 2 * 32 + 3 * (32 * 32 + 32) + 32 * 12 + 12);
}

// Output j on the one-hot input e_k is W[j][k] + b[j], with W[j][k] at weight.offset + j*in + k.
// 16 + 16 + 9 >= 20: the product goes through GEMM with the transposed row-major Map.
TEST(MlpLayout, LinearWeightIsRowMajorOutByIn) {
  constexpr int in = 16, out = 9;
  RandomStream stream(11, 100);
  Mlp<double> net(in, {linear(out)});
  randomize_parameters(net, stream, 1.0);
  const TensorInfo& weight = net.tensors()[0];
  const TensorInfo& bias = net.tensors()[1];
  const MatrixD one_hot = MatrixD::Identity(in, in);  // row k is e_k
  MlpCache<double> cache;
  const MatrixD& y = net.forward(one_hot, cache);
  for (int k = 0; k < in; ++k) {
    for (int j = 0; j < out; ++j) {
      EXPECT_DOUBLE_EQ(y(k, j), net.parameters()[weight.offset + j * in + k] +
                                    net.parameters()[bias.offset + j]);
    }
  }
}

// --- Initialisation -------------------------------------------------------------------------

TEST(MlpInitialize, WeightsAreOrthogonalTimesTheGain) {
  for (const double gain : {1.0, std::sqrt(2.0), 0.5}) {
    Mlp<float> net(40, {linear(64), relu(), linear(64), linear(16), linear(16), linear(40)});
    RandomStream stream(12, kPurposeWeights);
    net.initialize(stream, gain);
    for (const TensorInfo& tensor : net.tensors()) {
      if (!ends_with(tensor.name, ".weight")) continue;
      const auto out = static_cast<int>(tensor.shape[0]);
      const auto in = static_cast<int>(tensor.shape[1]);
      const RowMajorMap<float> w(net.parameters() + tensor.offset, out, in);
      // Orthonormal columns for tall and square weights, orthonormal rows for wide ones.
      const MatrixF gram = out >= in ? MatrixF(w.transpose() * w) : MatrixF(w * w.transpose());
      const MatrixF identity = MatrixF::Identity(gram.rows(), gram.cols());
      const double error =
          (gram - static_cast<float>(gain * gain) * identity).cwiseAbs().maxCoeff();
      EXPECT_LE(error, 1e-5 * gain * gain) << tensor.name << " gain " << gain;
    }
  }
}

// torch.nn.init.orthogonal_ QR-factorises the Gaussian matrix G (transposed when wide) and
// makes diag(R) positive. So R = W^T G / gain (tall) or W G^T / gain (wide) must be upper
// triangular with a positive diagonal, where G is drawn row-major, layer after layer.
TEST(MlpInitialize, FollowsTorchOrthogonalConstruction) {
  constexpr double gain = 1.7;
  Mlp<double> net(4, {linear(7), tanh_layer(), linear(3), linear(5)});  // tall, wide, tall
  RandomStream stream(13, kPurposeWeights);
  RandomStream replay = stream;
  net.initialize(stream, gain);
  for (const TensorInfo& tensor : net.tensors()) {
    if (!ends_with(tensor.name, ".weight")) continue;
    const auto out = static_cast<int>(tensor.shape[0]);
    const auto in = static_cast<int>(tensor.shape[1]);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> gaussian(out, in);
    for (int j = 0; j < out; ++j) {
      for (int k = 0; k < in; ++k) gaussian(j, k) = replay.normal();
    }
    const RowMajorMap<double> w(net.parameters() + tensor.offset, out, in);
    const MatrixD r = out >= in ? MatrixD(w.transpose() * gaussian / gain)
                                : MatrixD(w * gaussian.transpose() / gain);
    for (int i = 0; i < r.rows(); ++i) {
      EXPECT_GT(r(i, i), 0.0) << tensor.name;
      for (int j = 0; j < i; ++j) EXPECT_NEAR(r(i, j), 0.0, 1e-12) << tensor.name;
    }
  }
  // initialize() consumed exactly the draws of the weights.
  EXPECT_EQ(stream.next_u64(), replay.next_u64());
}

TEST(MlpInitialize, BiasesZeroAndLayerNormIdentity) {
  Mlp<double> net(5, backward_map_layers(8, 3));
  std::fill_n(net.parameters(), net.num_parameters(), 42.0);
  RandomStream stream(14, kPurposeWeights);
  net.initialize(stream);
  for (const TensorInfo& tensor : net.tensors()) {
    const double expected = ends_with(tensor.name, ".gain") ? 1.0 : 0.0;
    if (ends_with(tensor.name, ".weight")) continue;
    for (std::size_t k = 0; k < tensor.size; ++k) {
      EXPECT_EQ(net.parameters()[tensor.offset + k], expected) << tensor.name;
    }
  }
}

TEST(MlpInitialize, DeterministicPerStream) {
  const auto initialized = [](std::uint64_t index) {
    Mlp<float> net(6, forward_map_layers(16, 4));
    RandomStream stream(15, kPurposeWeights, index);
    net.initialize(stream);
    return std::vector<float>(net.parameters(), net.parameters() + net.num_parameters());
  };
  const std::vector<float> first = initialized(0);
  EXPECT_EQ(initialized(0), first);
  const std::vector<float> other = initialized(1);
  std::size_t differing = 0;
  for (std::size_t k = 0; k < first.size(); ++k) differing += first[k] != other[k];
  // Every weight differs; biases (0) and LayerNorm parameters (1, 0) do not.
  EXPECT_EQ(differing, std::size_t{6 * 16 + 3 * 16 * 16 + 16 * 4});
}

// --- Backward semantics and the cache -------------------------------------------------------

TEST(MlpBackward, AddsParameterGradientsAndOverwritesDx) {
  RandomStream stream(16, 100);
  Mlp<double> net(6, forward_map_layers(20, 8));
  randomize_parameters(net, stream, 0.3);
  const MatrixD x = random_matrix(stream, 24, 6);
  const MatrixD dy = random_matrix(stream, 24, 8);
  MlpCache<double> cache;
  net.forward(x, cache);

  std::vector<double> once(net.num_parameters(), 0.0);
  MatrixD dx_once;
  net.backward(cache, dy, once.data(), &dx_once);
  std::vector<double> twice = once;
  MatrixD dx_twice = MatrixD::Constant(1, 1, 123.0);  // wrong size and stale contents
  net.backward(cache, dy, twice.data(), &dx_twice);
  for (std::size_t k = 0; k < once.size(); ++k) {
    EXPECT_NEAR(twice[k], 2.0 * once[k], 1e-13 * std::max(1.0, std::abs(once[k]))) << k;
  }
  EXPECT_EQ(dx_twice, dx_once);

  std::vector<double> without_dx(net.num_parameters(), 0.0);
  net.backward(cache, dy, without_dx.data(), nullptr);
  EXPECT_EQ(without_dx, once);
}

// The cache keeps its buffers across calls at the same batch size. mlp_views.h explains why such a
// call allocates nothing (and reports the malloc count measured); this test catches a buffer
// that gets reallocated, unless the allocator happens to hand back the same block.
TEST(MlpCache, KeepsItsBuffersForTheSameBatchSize) {
  RandomStream stream(17, 100);
  Mlp<float> net(10, {linear(48), layer_norm(), tanh_layer(), linear(30), relu(), linear(64),
                      relu(), linear(12)});
  net.initialize(stream);
  MlpCache<float> cache;
  std::vector<float> grad(net.num_parameters(), 0.0f);
  MatrixF dx;
  const auto pass = [&](const MatrixF& x) {
    net.forward(x, cache);
    net.backward(cache, MatrixF::Ones(x.rows(), 12), grad.data(), &dx);
    std::vector<const void*> buffers;
    for (const auto& m : cache.activations) buffers.push_back(m.data());
    for (const auto& m : cache.normalized) buffers.push_back(m.data());
    for (const auto& v : cache.inv_std) buffers.push_back(v.data());
    for (const auto* v : {&cache.grad_a, &cache.grad_b, &cache.row_mean_a, &cache.row_mean_b}) {
      buffers.push_back(v->data());
    }
    buffers.push_back(dx.data());
    return buffers;
  };
  const std::vector<const void*> first = pass(random_matrix(stream, 32, 10).cast<float>());
  const std::vector<const void*> second = pass(random_matrix(stream, 32, 10).cast<float>());
  EXPECT_EQ(second, first);
}

TEST(MlpCache, GivesFreshResultsAfterTheBatchSizeChanges) {
  RandomStream stream(18, 100);
  Mlp<double> net(5, forward_map_layers(24, 6));
  randomize_parameters(net, stream, 0.3);
  MlpCache<double> reused;
  MatrixD dx_reused;
  for (const int batch : {6, 30, 1, 6}) {
    const MatrixD x = random_matrix(stream, batch, 5);
    const MatrixD dy = random_matrix(stream, batch, 6);
    MlpCache<double> fresh;
    MatrixD dx_fresh;
    std::vector<double> grad_reused(net.num_parameters(), 0.0);
    std::vector<double> grad_fresh(net.num_parameters(), 0.0);
    EXPECT_EQ(net.forward(x, reused), net.forward(x, fresh)) << batch;
    net.backward(reused, dy, grad_reused.data(), &dx_reused);
    net.backward(fresh, dy, grad_fresh.data(), &dx_fresh);
    EXPECT_EQ(dx_reused, dx_fresh) << batch;
    EXPECT_EQ(grad_reused, grad_fresh) << batch;
  }
}

TEST(Mlp, CopyParametersFromTheSameArchitecture) {
  RandomStream stream(19, kPurposeWeights);
  Mlp<float> online(7, backward_map_layers(9, 3));
  online.initialize(stream);
  Mlp<float> target(7, backward_map_layers(9, 3));
  target.copy_parameters_from(online);
  EXPECT_TRUE(std::equal(online.parameters(), online.parameters() + online.num_parameters(),
                         target.parameters()));
  // A non-linear layer may give its width explicitly.
  Mlp<float> spelled(
      7,
      {linear(9), {LayerKind::layer_norm, 9}, {LayerKind::tanh, 9}, linear(9), relu(), linear(3)});
  spelled.copy_parameters_from(online);
}

// --- Invalid arguments ----------------------------------------------------------------------

TEST(MlpErrors, InvalidConstructorArguments) {
  using Layers = std::vector<LayerSpec>;
  const auto build = [](int in, Layers layers) { return [=] { Mlp<float> net(in, layers); }; };
  expect_error(ErrorKind::invalid_argument, build(0, {linear(2)}));
  expect_error(ErrorKind::invalid_argument, build(-3, {linear(2)}));
  expect_error(ErrorKind::invalid_argument, build(3, {}));
  expect_error(ErrorKind::invalid_argument, build(3, {linear(0)}));
  expect_error(ErrorKind::invalid_argument, build(3, {linear(4), linear(-1)}));
  expect_error(ErrorKind::invalid_argument, build(3, {{LayerKind::layer_norm, 4}}));
  expect_error(ErrorKind::invalid_argument, build(3, {linear(5), {LayerKind::tanh, 3}}));
  expect_error(ErrorKind::invalid_argument, build(3, {{LayerKind::relu, 2}}));
  expect_error(ErrorKind::invalid_argument, build(3, {{static_cast<LayerKind>(42), 0}}));
  EXPECT_NO_THROW(build(3, {{LayerKind::layer_norm, 3}, {LayerKind::relu, 0}})());
}

TEST(MlpErrors, MismatchedShapesAndNulls) {
  Mlp<double> net(4, {linear(3), relu(), linear(2)});
  MlpCache<double> cache;
  std::vector<double> grad(net.num_parameters(), 0.0);
  expect_error(ErrorKind::out_of_range, [&] { net.forward(MatrixD::Zero(2, 5), cache); });
  expect_error(ErrorKind::bad_state, [&] { Mlp<double>().forward(MatrixD::Zero(2, 5), cache); });
  // No forward pass recorded yet.
  expect_error(ErrorKind::out_of_range,
               [&] { net.backward(cache, MatrixD::Zero(2, 2), grad.data(), nullptr); });
  net.forward(MatrixD::Zero(2, 4), cache);
  expect_error(ErrorKind::out_of_range,
               [&] { net.backward(cache, MatrixD::Zero(3, 2), grad.data(), nullptr); });
  expect_error(ErrorKind::out_of_range,
               [&] { net.backward(cache, MatrixD::Zero(2, 3), grad.data(), nullptr); });
  expect_error(ErrorKind::invalid_argument,
               [&] { net.backward(cache, MatrixD::Zero(2, 2), nullptr, nullptr); });
  MatrixD dy = MatrixD::Zero(2, 2);
  expect_error(ErrorKind::invalid_argument, [&] { net.backward(cache, dy, grad.data(), &dy); });
  // A cache recorded by another network with as many layers and the same output width.
  Mlp<double> other(4, {linear(5), relu(), linear(2)});
  MlpCache<double> other_cache;
  other.forward(MatrixD::Zero(2, 4), other_cache);
  expect_error(ErrorKind::out_of_range,
               [&] { net.backward(other_cache, MatrixD::Zero(2, 2), grad.data(), nullptr); });
  // Same widths, but a LayerNorm where the recorded pass had a ReLU: nothing to read x_hat from.
  Mlp<double> normalized(4, {linear(3), layer_norm(), linear(2)});
  std::vector<double> normalized_grad(normalized.num_parameters(), 0.0);
  expect_error(ErrorKind::out_of_range, [&] {
    normalized.backward(cache, MatrixD::Zero(2, 2), normalized_grad.data(), nullptr);
  });
}

TEST(MlpErrors, CopyRequiresTheSameArchitecture) {
  Mlp<float> net(4, {linear(3), relu(), linear(2)});
  const Mlp<float> wider(4, {linear(5), relu(), linear(2)});
  const Mlp<float> other_kind(4, {linear(3), tanh_layer(), linear(2)});
  const Mlp<float> other_input(5, {linear(3), relu(), linear(2)});
  const Mlp<float> shorter(4, {linear(3), relu()});
  for (const Mlp<float>* source : {&wider, &other_kind, &other_input, &shorter}) {
    expect_error(ErrorKind::invalid_argument, [&] { net.copy_parameters_from(*source); });
  }
}

TEST(MlpErrors, NonFiniteGain) {
  Mlp<float> net(4, {linear(3)});
  RandomStream stream(20, kPurposeWeights);
  expect_error(ErrorKind::invalid_argument,
               [&] { net.initialize(stream, std::numeric_limits<double>::quiet_NaN()); });
  expect_error(ErrorKind::invalid_argument,
               [&] { net.initialize(stream, std::numeric_limits<double>::infinity()); });
}

}  // namespace
}  // namespace mofb::core::nn
