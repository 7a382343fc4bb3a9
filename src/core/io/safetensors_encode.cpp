// Writing the safetensors container: the checks on what is written, the header's JSON and
// checksums, encode_safetensors and save_safetensors.
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "core/io/atomic_file.h"
#include "core/io/safetensors.h"
#include "core/io/safetensors_header.h"
#include "core/util/error.h"

namespace mofb::core::io {
namespace {

using namespace detail;
using OrderedJson = nlohmann::ordered_json;

void check_tensor_for_encoding(const Tensor& tensor, std::set<std::string>& seen_names) {
  const std::string label = "encode_safetensors: tensor " + json_quoted(tensor.name);
  require(!tensor.name.empty(), ErrorKind::invalid_argument,
          "encode_safetensors: a tensor has an empty name");
  require(is_valid_utf8(tensor.name), ErrorKind::invalid_argument,
          "encode_safetensors: a tensor name is not valid UTF-8: " + json_quoted(tensor.name));
  require(tensor.name != kMetadataKey, ErrorKind::invalid_argument,
          label + ": the name is reserved for the metadata");
  require(seen_names.insert(tensor.name).second, ErrorKind::invalid_argument,
          label + ": the name is used twice");
  require(
      dtype_size_or_zero(tensor.dtype) != 0, ErrorKind::invalid_argument,
      label + ": unknown dtype " + json_quoted(tensor.dtype) + " (supported: F32, F64, I64, U8)");
  std::uint64_t expected_bytes = 0;
  require(checked_byte_count(tensor.shape, tensor.dtype, expected_bytes),
          ErrorKind::invalid_argument,
          label + ": invalid shape " + shape_to_string(tensor.shape) +
              " (a negative dimension or too many elements)");
  require(tensor.bytes.size() == expected_bytes, ErrorKind::invalid_argument,
          label + ": dtype " + tensor.dtype + " and shape " + shape_to_string(tensor.shape) +
              " need " + std::to_string(expected_bytes) + " bytes, but it holds " +
              std::to_string(tensor.bytes.size()));
}

void check_metadata_for_encoding(const std::map<std::string, std::string>& metadata) {
  for (const auto& [key, value] : metadata) {
    require(is_valid_utf8(key), ErrorKind::invalid_argument,
            "encode_safetensors: a metadata key is not valid UTF-8: " + json_quoted(key));
    require(is_valid_utf8(value), ErrorKind::invalid_argument,
            "encode_safetensors: the value of metadata key " + json_quoted(key) +
                " is not valid UTF-8");
    require(!is_reserved_metadata_key(key), ErrorKind::invalid_argument,
            "encode_safetensors: metadata key " + json_quoted(key) +
                " is reserved (the container writes it)");
  }
}

// The header entries of the tensors packed back to back in the given order.
std::vector<Entry> pack_entries(const std::vector<Tensor>& tensors) {
  std::vector<Entry> entries;
  entries.reserve(tensors.size());
  std::uint64_t offset = 0;
  for (const Tensor& tensor : tensors) {
    entries.push_back(
        {tensor.name, tensor.dtype, tensor.shape, offset, offset + tensor.bytes.size()});
    offset += tensor.bytes.size();
  }
  return entries;
}

std::string concatenate_data(const std::vector<Tensor>& tensors) {
  std::size_t total = 0;
  for (const Tensor& tensor : tensors) total += tensor.bytes.size();
  std::string data;
  data.reserve(total);
  for (const Tensor& tensor : tensors) {
    data.append(reinterpret_cast<const char*>(tensor.bytes.data()), tensor.bytes.size());
  }
  return data;
}

// The metadata first (as the safetensors reference implementation writes it), then the tensors
// in data order; ordered_json keeps that insertion order.
std::string header_json(const std::map<std::string, std::string>& metadata,
                        const std::vector<Entry>& entries) {
  OrderedJson header = OrderedJson::object();
  header[kMetadataKey] = OrderedJson::object();
  for (const auto& [key, value] : metadata) header[kMetadataKey][key] = value;
  for (const Entry& entry : entries) {
    OrderedJson description = OrderedJson::object();
    description["dtype"] = entry.dtype;
    description["shape"] = entry.shape;
    description["data_offsets"] = OrderedJson::array({entry.begin, entry.end});
    header[entry.name] = std::move(description);
  }
  return header.dump();
}

void append_u64_le(std::string& out, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

}  // namespace

std::string encode_safetensors(const TensorFile& file) {
  std::set<std::string> seen_names;
  for (const Tensor& tensor : file.tensors) check_tensor_for_encoding(tensor, seen_names);
  check_metadata_for_encoding(file.metadata);

  const std::vector<Entry> entries = pack_entries(file.tensors);
  const std::string data = concatenate_data(file.tensors);
  std::map<std::string, std::string> metadata = file.metadata;
  metadata[kFormatKey] = kFormatName;
  metadata[kFormatVersionKey] = std::to_string(kFormatVersion);
  metadata[kDataCrcKey] =
      crc_to_hex(crc32_of(reinterpret_cast<const unsigned char*>(data.data()), data.size()));
  metadata[kHeaderCrcKey] = crc_to_hex(header_crc(metadata, entries));

  std::string header = header_json(metadata, entries);
  // Pad so that the data starts 8-aligned (the length field is 8 bytes): readers can then
  // view it in place as float64 or int64 arrays.
  header.append((kDataAlignment - header.size() % kDataAlignment) % kDataAlignment, ' ');
  require(header.size() <= kMaxHeaderBytes, ErrorKind::out_of_range,
          "encode_safetensors: the header would be " + std::to_string(header.size()) +
              " bytes, more than the limit of " + std::to_string(kMaxHeaderBytes));

  std::string bytes;
  bytes.reserve(kLengthFieldBytes + header.size() + data.size());
  append_u64_le(bytes, header.size());
  bytes += header;
  bytes += data;
  return bytes;
}

void save_safetensors(const std::string& path, const TensorFile& file) {
  write_file_atomically(path, encode_safetensors(file));
}

}  // namespace mofb::core::io
