// The MLP's layout and initialisation: checking the layer specs, placing every tensor in the
// flat parameter array, orthogonal initialisation and copying parameters between Mlps. The
// passes are in mlp_forward.cpp and mlp_backward.cpp.
#include "core/nn/mlp.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/nn/orthogonal.h"
#include "core/util/error.h"

namespace mofb::core::nn {
namespace {

std::string layer_name(std::size_t layer) { return "Mlp: layer " + std::to_string(layer); }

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
