// The checkpoint container: the Hugging Face safetensors layout, so that numpy and PyTorch
// users can read libmofb weights with the `safetensors` package or a few lines of numpy.
//
//   bytes [0, 8)        N, a little-endian u64
//   bytes [8, 8 + N)    a UTF-8 JSON object, padded with trailing spaces so that the data
//                       starts at a multiple of 8
//   bytes [8 + N, end)  the data buffer: every tensor's little-endian bytes, packed in order
//
// The header has one entry per tensor, "name": {"dtype", "shape", "data_offsets"}, with
// offsets relative to the data buffer, and "__metadata__": {string: string}. libmofb adds
// integrity keys to the metadata (a format marker, a version and two CRC-32 checksums), and
// the decoder verifies everything it reads: any malformed, truncated or corrupted input gives
// Error(io) (Error(version) for a format version this library cannot read), never a crash.
// docs/checkpoint-format.md is the full specification.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace mofb::core::io {

// Tensor bytes are stored in the host's representation, which must be the file's.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the checkpoint format is little-endian; this host is not");
static_assert(std::numeric_limits<float>::is_iec559 && std::numeric_limits<double>::is_iec559,
              "the checkpoint format stores IEEE 754 floats");

// The supported dtypes, named as safetensors names them.
inline constexpr const char* kDtypeF32 = "F32";  // float
inline constexpr const char* kDtypeF64 = "F64";  // double
inline constexpr const char* kDtypeI64 = "I64";  // std::int64_t
inline constexpr const char* kDtypeU8 = "U8";    // std::uint8_t

// Metadata keys written by encode_safetensors and consumed by decode_safetensors: callers
// may not set them, and decoded files do not show them.
inline constexpr const char* kFormatKey = "mofb.format";
inline constexpr const char* kFormatVersionKey = "mofb.format_version";
inline constexpr const char* kDataCrcKey = "mofb.data_crc32";      // CRC-32 of the data buffer
inline constexpr const char* kHeaderCrcKey = "mofb.header_crc32";  // CRC-32 of the header's content

// The values of kFormatKey and kFormatVersionKey this library writes and reads.
inline constexpr const char* kFormatName = "mofb-checkpoint";
inline constexpr int kFormatVersion = 1;

// Decoding refuses headers larger than this (the limit the safetensors reference
// implementation uses), so a corrupted length cannot make it allocate gigabytes.
inline constexpr std::uint64_t kMaxHeaderBytes = 100000000;

// load_safetensors refuses files larger than this by default.
inline constexpr std::size_t kDefaultMaxFileBytes = std::size_t{1} << 32;

struct Tensor {
  std::string name;
  std::string dtype;                 // one of the kDtype* names
  std::vector<std::int64_t> shape;   // {} is a scalar (one element); a 0 dimension is empty
  std::vector<unsigned char> bytes;  // row-major, little-endian, element_count * dtype size
};

struct TensorFile {
  std::vector<Tensor> tensors;  // in file order
  std::map<std::string, std::string> metadata;
};

bool operator==(const Tensor& a, const Tensor& b);
bool operator==(const TensorFile& a, const TensorFile& b);
inline bool operator!=(const Tensor& a, const Tensor& b) { return !(a == b); }
inline bool operator!=(const TensorFile& a, const TensorFile& b) { return !(a == b); }

// The bytes of one element of `dtype`; throws Error(invalid_argument) for an unknown dtype.
std::size_t dtype_size(const std::string& dtype);

// The number of elements of `shape` (1 for a scalar); throws Error(invalid_argument) for a
// negative dimension or a count that overflows 64 bits.
std::uint64_t element_count(const std::vector<std::int64_t>& shape);

// "[2, 3]", for messages.
std::string shape_to_string(const std::vector<std::int64_t>& shape);

// The file's bytes: 8-byte length, header, data. Deterministic: tensors appear in the given
// order in both the header and the data buffer, metadata keys in sorted order, so the same
// TensorFile always gives the same bytes. Throws Error(invalid_argument) for an empty,
// duplicate or reserved ("__metadata__") tensor name, a name or metadata text that is not
// valid UTF-8, a reserved metadata key (kFormatKey and the others above), an unknown dtype,
// a negative dimension or a byte count that does not match shape and dtype; and
// Error(out_of_range) for a header larger than kMaxHeaderBytes.
std::string encode_safetensors(const TensorFile& file);

// Parses and verifies `bytes`; `what` (usually the path) starts every error message. Throws
// Error(version) when the file is a libmofb checkpoint of a version other than
// kFormatVersion, and Error(io) for anything else wrong: a truncated file (the message says
// "truncated"), a malformed header, a missing format marker, tensor entries that do not tile
// the data buffer exactly, trailing bytes, or a checksum mismatch. The tensors come back in
// file order and the metadata without the keys reserved above.
TensorFile decode_safetensors(const std::string& bytes, const std::string& what);

// encode_safetensors, written with write_file_atomically.
void save_safetensors(const std::string& path, const TensorFile& file);

// read_file (at most `max_bytes`) then decode_safetensors with the path as `what`.
TensorFile load_safetensors(const std::string& path, std::size_t max_bytes = kDefaultMaxFileBytes);

// The tensor called `name`, or nullptr.
const Tensor* find_tensor(const TensorFile& file, const std::string& name);

// The tensor called `name`, checked to have `dtype` and `shape`. Throws Error(io) naming the
// tensor when it is missing or differs: a checkpoint that lacks what its reader needs is a
// bad file.
const Tensor& require_tensor(const TensorFile& file, const std::string& name,
                             const std::string& dtype, const std::vector<std::int64_t>& shape);

// The dtype of a supported element type: dtype_of<float>() is "F32". Other types do not
// compile (DtypeOf<T> is incomplete).
template <typename T>
struct DtypeOf;
template <>
struct DtypeOf<float> {
  static constexpr const char* name = kDtypeF32;
};
template <>
struct DtypeOf<double> {
  static constexpr const char* name = kDtypeF64;
};
template <>
struct DtypeOf<std::int64_t> {
  static constexpr const char* name = kDtypeI64;
};
template <>
struct DtypeOf<std::uint8_t> {
  static constexpr const char* name = kDtypeU8;
};

template <typename T>
constexpr const char* dtype_of() {
  return DtypeOf<T>::name;
}

// A tensor holding `count` values, row-major; throws Error(invalid_argument) unless `count`
// is the element count of `shape`, or when `values` is null with a non-zero count.
Tensor make_tensor(const std::string& name, const std::string& dtype,
                   const std::vector<std::int64_t>& shape, const void* values, std::size_t count);

template <typename T>
Tensor make_tensor(const std::string& name, const std::vector<std::int64_t>& shape, const T* values,
                   std::size_t count) {
  return make_tensor(name, dtype_of<T>(), shape, values, count);
}

// Appends make_tensor(...) to `file`.
template <typename T>
void add_tensor(TensorFile& file, const std::string& name, const std::vector<std::int64_t>& shape,
                const T* values, std::size_t count) {
  file.tensors.push_back(make_tensor(name, shape, values, count));
}

template <typename T>
void add_tensor(TensorFile& file, const std::string& name, const std::vector<std::int64_t>& shape,
                const std::vector<T>& values) {
  add_tensor(file, name, shape, values.data(), values.size());
}

// Copies the tensor's elements to `out`, which holds `count` of them. Throws Error(io) when
// the tensor's dtype is not `dtype` or it does not have exactly `count` elements.
void copy_tensor_values(const Tensor& tensor, const std::string& dtype, void* out,
                        std::size_t count);

template <typename T>
void copy_tensor_values(const Tensor& tensor, T* out, std::size_t count) {
  copy_tensor_values(tensor, dtype_of<T>(), out, count);
}

// require_tensor(file, name, dtype_of<T>(), shape), then its elements.
template <typename T>
std::vector<T> require_values(const TensorFile& file, const std::string& name,
                              const std::vector<std::int64_t>& shape) {
  const Tensor& tensor = require_tensor(file, name, dtype_of<T>(), shape);
  std::vector<T> values(tensor.bytes.size() / sizeof(T));
  copy_tensor_values(tensor, values.data(), values.size());
  return values;
}

}  // namespace mofb::core::io
