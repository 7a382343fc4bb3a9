// The safetensors container's tensors: comparison, dtype sizes and element counts, and
// making, finding, checking and copying out tensors. Encoding and decoding are in
// safetensors_encode.cpp and safetensors_decode.cpp.
#include "core/io/safetensors.h"

#include <cstring>

#include "core/io/safetensors_header.h"
#include "core/util/error.h"

namespace mofb::core::io {

using detail::checked_byte_count;
using detail::checked_element_count;
using detail::dtype_size_or_zero;
using detail::json_quoted;

bool operator==(const Tensor& a, const Tensor& b) {
  return a.name == b.name && a.dtype == b.dtype && a.shape == b.shape && a.bytes == b.bytes;
}

bool operator==(const TensorFile& a, const TensorFile& b) {
  return a.tensors == b.tensors && a.metadata == b.metadata;
}

std::size_t dtype_size(const std::string& dtype) {
  const std::size_t size = dtype_size_or_zero(dtype);
  require(size != 0, ErrorKind::invalid_argument,
          "unknown dtype " + json_quoted(dtype) + " (supported: F32, F64, I64, U8)");
  return size;
}

std::uint64_t element_count(const std::vector<std::int64_t>& shape) {
  std::uint64_t count = 0;
  require(
      checked_element_count(shape, count), ErrorKind::invalid_argument,
      "invalid shape " + shape_to_string(shape) + " (a negative dimension or too many elements)");
  return count;
}

std::string shape_to_string(const std::vector<std::int64_t>& shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(shape[i]);
  }
  return text + "]";
}

const Tensor* find_tensor(const TensorFile& file, const std::string& name) {
  for (const Tensor& tensor : file.tensors) {
    if (tensor.name == name) return &tensor;
  }
  return nullptr;
}

const Tensor& require_tensor(const TensorFile& file, const std::string& name,
                             const std::string& dtype, const std::vector<std::int64_t>& shape) {
  const Tensor* tensor = find_tensor(file, name);
  require(tensor != nullptr, ErrorKind::io, "the checkpoint has no tensor " + json_quoted(name));
  require(tensor->dtype == dtype, ErrorKind::io,
          "tensor " + json_quoted(name) + " has dtype " + json_quoted(tensor->dtype) +
              ", expected " + dtype);
  require(tensor->shape == shape, ErrorKind::io,
          "tensor " + json_quoted(name) + " has shape " + shape_to_string(tensor->shape) +
              ", expected " + shape_to_string(shape));
  std::uint64_t expected_bytes = 0;
  require(
      checked_byte_count(shape, dtype, expected_bytes) && tensor->bytes.size() == expected_bytes,
      ErrorKind::io,
      "tensor " + json_quoted(name) + " holds " + std::to_string(tensor->bytes.size()) +
          " bytes, which do not match its dtype and shape");
  return *tensor;
}

Tensor make_tensor(const std::string& name, const std::string& dtype,
                   const std::vector<std::int64_t>& shape, const void* values, std::size_t count) {
  const std::size_t size = dtype_size(dtype);
  const std::uint64_t expected = element_count(shape);
  require(expected == count, ErrorKind::invalid_argument,
          "tensor " + json_quoted(name) + ": shape " + shape_to_string(shape) + " has " +
              std::to_string(expected) + " elements, but " + std::to_string(count) +
              " values were given");
  require(values != nullptr || count == 0, ErrorKind::invalid_argument,
          "tensor " + json_quoted(name) + ": the values pointer is null");
  const auto* first = static_cast<const unsigned char*>(values);
  Tensor tensor{name, dtype, shape, {}};
  if (count > 0) tensor.bytes.assign(first, first + count * size);
  return tensor;
}

void copy_tensor_values(const Tensor& tensor, const std::string& dtype, void* out,
                        std::size_t count) {
  require(tensor.dtype == dtype, ErrorKind::io,
          "tensor " + json_quoted(tensor.name) + " has dtype " + json_quoted(tensor.dtype) +
              ", expected " + dtype);
  const std::size_t size = dtype_size(dtype);
  require(count <= tensor.bytes.size() / size && tensor.bytes.size() == count * size, ErrorKind::io,
          "tensor " + json_quoted(tensor.name) + " holds " + std::to_string(tensor.bytes.size()) +
              " bytes, expected " + std::to_string(count) + " elements of " + dtype);
  if (count > 0) std::memcpy(out, tensor.bytes.data(), count * size);
}

}  // namespace mofb::core::io
