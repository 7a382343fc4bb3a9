#include "core/io/safetensors.h"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace mofb::core::io {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

constexpr const char* kMetadataKey = "__metadata__";
constexpr std::size_t kLengthFieldBytes = 8;
constexpr std::size_t kDataAlignment = 8;

// One tensor's header entry: what the header says, before any bytes are attached.
struct Entry {
  std::string name;
  std::string dtype;
  std::vector<std::int64_t> shape;
  std::uint64_t begin = 0;  // data_offsets, relative to the data buffer
  std::uint64_t end = 0;
};

// ---- small helpers -------------------------------------------------------------------------

// 0 for an unknown dtype.
std::size_t dtype_size_or_zero(const std::string& dtype) {
  if (dtype == kDtypeF32) return 4;
  if (dtype == kDtypeF64) return 8;
  if (dtype == kDtypeI64) return 8;
  if (dtype == kDtypeU8) return 1;
  return 0;
}

// False for a negative dimension or an element count that overflows 64 bits.
bool checked_element_count(const std::vector<std::int64_t>& shape, std::uint64_t& count) {
  count = 1;
  for (std::int64_t dim : shape) {
    if (dim < 0) return false;
    if (__builtin_mul_overflow(count, static_cast<std::uint64_t>(dim), &count)) return false;
  }
  return true;
}

// False when shape × dtype overflows 64 bits (or the shape is invalid or the dtype unknown).
bool checked_byte_count(const std::vector<std::int64_t>& shape, const std::string& dtype,
                        std::uint64_t& bytes) {
  std::uint64_t count = 0;
  const std::size_t size = dtype_size_or_zero(dtype);
  return size != 0 && checked_element_count(shape, count) &&
         !__builtin_mul_overflow(count, static_cast<std::uint64_t>(size), &bytes);
}

// A name as a JSON string literal: quoted, with control characters escaped, so that any
// name read from a file is safe to show.
std::string json_quoted(const std::string& text) {
  return Json(text).dump(-1, ' ', false, Json::error_handler_t::replace);
}

// `text` with every byte outside printable ASCII replaced by '?': nlohmann's parse errors
// quote raw input bytes, which may be binary garbage.
std::string printable(const std::string& text) {
  std::string result = text;
  for (char& c : result) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return result;
}

bool is_valid_utf8(const std::string& text) {
  try {
    (void)Json(text).dump();
    return true;
  } catch (const Json::type_error&) {
    return false;
  }
}

// ---- checksums -----------------------------------------------------------------------------

std::uint32_t crc32_of(const unsigned char* data, std::size_t size) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  // zlib takes 32-bit lengths: feed large buffers in chunks.
  constexpr std::size_t kChunk = std::size_t{1} << 30;
  while (size > 0) {
    const std::size_t chunk = std::min(size, kChunk);
    crc = ::crc32(crc, data, static_cast<uInt>(chunk));
    data += chunk;
    size -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

std::string crc_to_hex(std::uint32_t crc) {
  char text[9];
  std::snprintf(text, sizeof text, "%08x", static_cast<unsigned>(crc));
  return text;
}

// Accepts exactly what crc_to_hex writes: 8 lowercase hex digits.
bool parse_crc_hex(const std::string& text, std::uint32_t& crc) {
  if (text.size() != 8) return false;
  crc = 0;
  for (char c : text) {
    std::uint32_t digit = 0;
    if (c >= '0' && c <= '9') {
      digit = static_cast<std::uint32_t>(c - '0');
    } else if (c >= 'a' && c <= 'f') {
      digit = static_cast<std::uint32_t>(c - 'a' + 10);
    } else {
      return false;
    }
    crc = (crc << 4) | digit;
  }
  return true;
}

// CRC-32 over a canonical serialisation of the header's content (not of its JSON text, so
// it does not depend on how a JSON library formats numbers or escapes strings): every
// metadata entry but kHeaderCrcKey in key order, then every tensor in data order. Strings
// are a u64 length and their bytes, integers little-endian u64s (docs/checkpoint-format.md).
class HeaderDigest {
 public:
  void add_u64(std::uint64_t value) {
    unsigned char bytes[8];
    for (int i = 0; i < 8; ++i) bytes[i] = static_cast<unsigned char>(value >> (8 * i));
    add_bytes(bytes, sizeof bytes);
  }
  void add_string(const std::string& text) {
    add_u64(text.size());
    add_bytes(reinterpret_cast<const unsigned char*>(text.data()), text.size());
  }
  std::uint32_t value() const { return static_cast<std::uint32_t>(crc_); }

 private:
  void add_bytes(const unsigned char* data, std::size_t size) {
    // Header strings are bounded by kMaxHeaderBytes, well inside zlib's 32-bit lengths.
    crc_ = ::crc32(crc_, data, static_cast<uInt>(size));
  }
  uLong crc_ = ::crc32(0L, Z_NULL, 0);
};

std::uint32_t header_crc(const std::map<std::string, std::string>& metadata,
                         const std::vector<Entry>& entries_in_data_order) {
  HeaderDigest digest;
  digest.add_u64(metadata.size() - metadata.count(kHeaderCrcKey));
  for (const auto& [key, value] : metadata) {
    if (key == kHeaderCrcKey) continue;
    digest.add_string(key);
    digest.add_string(value);
  }
  digest.add_u64(entries_in_data_order.size());
  for (const Entry& entry : entries_in_data_order) {
    digest.add_string(entry.name);
    digest.add_string(entry.dtype);
    digest.add_u64(entry.shape.size());
    for (std::int64_t dim : entry.shape) digest.add_u64(static_cast<std::uint64_t>(dim));
    digest.add_u64(entry.begin);
    digest.add_u64(entry.end);
  }
  return digest.value();
}

bool is_reserved_metadata_key(const std::string& key) {
  return key == kFormatKey || key == kFormatVersionKey || key == kDataCrcKey ||
         key == kHeaderCrcKey;
}

// ---- encoding ------------------------------------------------------------------------------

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

// ---- decoding ------------------------------------------------------------------------------

// Parses and verifies one file; every failure names `what_`.
class Decoder {
 public:
  Decoder(const std::string& bytes, const std::string& what) : bytes_(bytes), what_(what) {}

  TensorFile decode() {
    const std::uint64_t header_length = read_header_length();
    const Json header = parse_header(header_length);
    std::map<std::string, std::string> metadata = read_metadata(header);
    check_format(metadata);
    std::vector<Entry> entries = read_entries(header);
    const std::size_t data_start = kLengthFieldBytes + static_cast<std::size_t>(header_length);
    check_tiling(entries, bytes_.size() - data_start);
    check_data_crc(metadata, data_start);
    check_header_crc(metadata, entries);
    return assemble(entries, data_start, std::move(metadata));
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw Error(ErrorKind::io, what_ + ": " + message);
  }

  std::uint64_t read_header_length() const {
    if (bytes_.size() < kLengthFieldBytes) {
      fail("the file is truncated: it has " + std::to_string(bytes_.size()) +
           " bytes, fewer than the 8 of the header length");
    }
    std::uint64_t length = 0;
    for (std::size_t i = 0; i < kLengthFieldBytes; ++i) {
      length |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[i])) << (8 * i);
    }
    if (length > kMaxHeaderBytes) {
      fail("the header length " + std::to_string(length) + " is implausible (more than " +
           std::to_string(kMaxHeaderBytes) + " bytes): the file is corrupted or not a checkpoint");
    }
    const std::size_t available = bytes_.size() - kLengthFieldBytes;
    if (length > available) {
      fail("the file is truncated: the header needs " + std::to_string(length) +
           " bytes but only " + std::to_string(available) + " follow the length field");
    }
    return length;
  }

  Json parse_header(std::uint64_t header_length) {
    const char* begin = bytes_.data() + kLengthFieldBytes;
    const char* end = begin + header_length;
    // The format allows padding with trailing spaces (0x20) only, and the text must be an
    // object from its first byte (JSON itself would also accept other whitespace around it).
    while (end > begin && end[-1] == ' ') --end;
    if (begin == end || *begin != '{' || end[-1] != '}') {
      fail("the header is not a JSON object padded with spaces");
    }
    try {
      return Json::parse(begin, end, [this](int, Json::parse_event_t event, Json& parsed) {
        return track_keys(event, parsed);
      });
    } catch (const Json::exception& error) {
      fail("the header is not valid JSON (" + printable(error.what()) + ")");
    }
  }

  // A parse callback: rejects duplicate keys in any object (nlohmann would silently keep
  // one of them) and records the top-level keys in file order, which the parsed object,
  // a sorted map, loses.
  bool track_keys(Json::parse_event_t event, const Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        open_objects_.emplace_back();
        break;
      case Json::parse_event_t::object_end:
        open_objects_.pop_back();
        break;
      case Json::parse_event_t::key: {
        const auto& key = parsed.get_ref<const std::string&>();
        if (!open_objects_.back().insert(key).second) {
          fail("the header has the key " + json_quoted(key) + " twice");
        }
        if (open_objects_.size() == 1) top_level_keys_.push_back(key);
        break;
      }
      default:
        break;
    }
    return true;
  }

  std::map<std::string, std::string> read_metadata(const Json& header) const {
    const auto found = header.find(kMetadataKey);
    if (found == header.end()) {
      fail("not a libmofb checkpoint: the header has no \"__metadata__\"");
    }
    if (!found->is_object()) fail("\"__metadata__\" is not a JSON object");
    std::map<std::string, std::string> metadata;
    for (const auto& [key, value] : found->items()) {
      if (!value.is_string()) {
        fail("the value of metadata key " + json_quoted(key) + " is not a string");
      }
      metadata.emplace(key, value.get<std::string>());
    }
    return metadata;
  }

  // The format marker and version come before any other check, so that a file of a newer
  // version is reported as such rather than as whatever its layout breaks here.
  void check_format(const std::map<std::string, std::string>& metadata) const {
    const auto format = metadata.find(kFormatKey);
    if (format == metadata.end()) {
      fail(std::string("not a libmofb checkpoint: the metadata has no \"") + kFormatKey + "\"");
    }
    if (format->second != kFormatName) {
      fail(std::string("not a libmofb checkpoint: \"") + kFormatKey + "\" is " +
           json_quoted(format->second) + ", expected \"" + kFormatName + "\"");
    }
    const auto version = metadata.find(kFormatVersionKey);
    if (version == metadata.end()) {
      fail(std::string("the metadata has no \"") + kFormatVersionKey + "\"");
    }
    if (version->second != std::to_string(kFormatVersion)) {
      throw Error(ErrorKind::version, what_ + ": unsupported checkpoint version " +
                                          version_for_message(version->second) +
                                          " (this library reads version " +
                                          std::to_string(kFormatVersion) + ")");
    }
  }

  // A plain number as is ("7"), anything else quoted.
  static std::string version_for_message(const std::string& version) {
    const bool plain_number =
        !version.empty() && version.size() <= 20 &&
        std::all_of(version.begin(), version.end(), [](char c) { return c >= '0' && c <= '9'; });
    return plain_number ? version : json_quoted(version);
  }

  std::vector<Entry> read_entries(const Json& header) const {
    std::vector<Entry> entries;
    entries.reserve(top_level_keys_.size());
    for (const std::string& name : top_level_keys_) {
      if (name == kMetadataKey) continue;
      entries.push_back(read_entry(name, header.at(name)));
    }
    return entries;
  }

  Entry read_entry(const std::string& name, const Json& description) const {
    const std::string label = "tensor " + json_quoted(name);
    if (!description.is_object()) fail(label + ": its entry is not a JSON object");
    for (const auto& field : description.items()) {
      const std::string& key = field.key();
      if (key != "dtype" && key != "shape" && key != "data_offsets") {
        fail(label + ": unknown field " + json_quoted(key));
      }
    }
    Entry entry;
    entry.name = name;
    entry.dtype = read_dtype(label, description);
    entry.shape = read_shape(label, description);
    read_offsets(label, description, entry);
    std::uint64_t expected_bytes = 0;
    if (!checked_byte_count(entry.shape, entry.dtype, expected_bytes)) {
      fail(label + ": shape " + shape_to_string(entry.shape) + " has too many elements");
    }
    if (expected_bytes != entry.end - entry.begin) {
      fail(label + ": dtype " + entry.dtype + " and shape " + shape_to_string(entry.shape) +
           " need " + std::to_string(expected_bytes) + " bytes, but its data_offsets span " +
           std::to_string(entry.end - entry.begin));
    }
    return entry;
  }

  const Json& required_field(const std::string& label, const Json& description,
                             const char* key) const {
    const auto found = description.find(key);
    if (found == description.end()) fail(label + ": the entry has no \"" + key + "\"");
    return *found;
  }

  std::string read_dtype(const std::string& label, const Json& description) const {
    const Json& dtype = required_field(label, description, "dtype");
    if (!dtype.is_string()) fail(label + ": \"dtype\" is not a string");
    const std::string& name = dtype.get_ref<const std::string&>();
    if (dtype_size_or_zero(name) == 0) {
      fail(label + ": unsupported dtype " + json_quoted(name) + " (supported: F32, F64, I64, U8)");
    }
    return name;
  }

  std::vector<std::int64_t> read_shape(const std::string& label, const Json& description) const {
    const Json& shape = required_field(label, description, "shape");
    if (!shape.is_array()) fail(label + ": \"shape\" is not an array");
    std::vector<std::int64_t> dims;
    dims.reserve(shape.size());
    for (const Json& dim : shape) {
      // nlohmann stores non-negative integers as unsigned and negative ones as signed.
      if (dim.is_number_unsigned()) {
        const auto value = dim.get<std::uint64_t>();
        if (value > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
          fail(label + ": \"shape\" has a dimension too large for int64 (" + std::to_string(value) +
               ")");
        }
        dims.push_back(static_cast<std::int64_t>(value));
      } else if (dim.is_number_integer()) {
        fail(label + ": \"shape\" has a negative dimension " +
             std::to_string(dim.get<std::int64_t>()));
      } else {
        const std::string kind = dim.is_number_float() ? "non-integer number" : dim.type_name();
        fail(label + ": \"shape\" holds a " + kind + ", not a dimension");
      }
    }
    return dims;
  }

  void read_offsets(const std::string& label, const Json& description, Entry& entry) const {
    const Json& offsets = required_field(label, description, "data_offsets");
    if (!offsets.is_array() || offsets.size() != 2 || !offsets[0].is_number_unsigned() ||
        !offsets[1].is_number_unsigned()) {
      fail(label + ": \"data_offsets\" is not a pair of non-negative integers");
    }
    entry.begin = offsets[0].get<std::uint64_t>();
    entry.end = offsets[1].get<std::uint64_t>();
    if (entry.begin > entry.end) {
      fail(label + ": \"data_offsets\" [" + std::to_string(entry.begin) + ", " +
           std::to_string(entry.end) + "] end before they begin");
    }
  }

  // The tensors must cover the data buffer exactly: packed from offset 0, no gaps, no
  // overlaps, nothing after the last one. Sorts `entries` into data order (empty tensors at
  // the same offset keep their file order).
  void check_tiling(std::vector<Entry>& entries, std::size_t data_size) const {
    std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
      return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
    });
    std::uint64_t covered = 0;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Entry& entry = entries[i];
      if (entry.begin > covered) {
        fail("tensor " + json_quoted(entry.name) + " starts at data offset " +
             std::to_string(entry.begin) + ", leaving a gap after offset " +
             std::to_string(covered));
      }
      if (entry.begin < covered) {
        fail("tensor " + json_quoted(entry.name) + " overlaps tensor " +
             json_quoted(entries[i - 1].name));
      }
      covered = entry.end;
    }
    if (covered > data_size) {
      fail("the file is truncated: the tensors need " + std::to_string(covered) +
           " data bytes but only " + std::to_string(data_size) + " are present");
    }
    if (covered < data_size) {
      fail(std::to_string(data_size - covered) +
           " unexpected trailing bytes after the last tensor");
    }
  }

  std::uint32_t recorded_crc(const std::map<std::string, std::string>& metadata,
                             const char* key) const {
    const auto found = metadata.find(key);
    if (found == metadata.end()) fail(std::string("the metadata has no \"") + key + "\"");
    std::uint32_t crc = 0;
    if (!parse_crc_hex(found->second, crc)) {
      fail(std::string("\"") + key + "\" is " + json_quoted(found->second) +
           ", not 8 lowercase hex digits");
    }
    return crc;
  }

  void check_data_crc(const std::map<std::string, std::string>& metadata,
                      std::size_t data_start) const {
    const std::uint32_t recorded = recorded_crc(metadata, kDataCrcKey);
    const std::uint32_t actual =
        crc32_of(reinterpret_cast<const unsigned char*>(bytes_.data()) + data_start,
                 bytes_.size() - data_start);
    if (actual != recorded) {
      fail("checksum mismatch: the file is corrupted (the data's CRC-32 is " + crc_to_hex(actual) +
           ", the header records " + crc_to_hex(recorded) + ")");
    }
  }

  void check_header_crc(const std::map<std::string, std::string>& metadata,
                        const std::vector<Entry>& entries_in_data_order) const {
    const std::uint32_t recorded = recorded_crc(metadata, kHeaderCrcKey);
    const std::uint32_t actual = header_crc(metadata, entries_in_data_order);
    if (actual != recorded) {
      fail("checksum mismatch: the file is corrupted (the header's CRC-32 is " +
           crc_to_hex(actual) + ", the header records " + crc_to_hex(recorded) + ")");
    }
  }

  TensorFile assemble(const std::vector<Entry>& entries, std::size_t data_start,
                      std::map<std::string, std::string> metadata) const {
    TensorFile file;
    file.tensors.reserve(entries.size());
    const auto* data = reinterpret_cast<const unsigned char*>(bytes_.data()) + data_start;
    for (const Entry& entry : entries) {
      file.tensors.push_back({entry.name, entry.dtype, entry.shape,
                              std::vector<unsigned char>(data + entry.begin, data + entry.end)});
    }
    for (auto it = metadata.begin(); it != metadata.end();) {
      it = is_reserved_metadata_key(it->first) ? metadata.erase(it) : std::next(it);
    }
    file.metadata = std::move(metadata);
    return file;
  }

  const std::string& bytes_;
  const std::string& what_;
  std::vector<std::set<std::string>> open_objects_;  // keys seen in each object being parsed
  std::vector<std::string> top_level_keys_;          // in file order
};

}  // namespace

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

TensorFile decode_safetensors(const std::string& bytes, const std::string& what) {
  return Decoder(bytes, what).decode();
}

void save_safetensors(const std::string& path, const TensorFile& file) {
  write_file_atomically(path, encode_safetensors(file));
}

TensorFile load_safetensors(const std::string& path, std::size_t max_bytes) {
  return decode_safetensors(read_file(path, max_bytes), path);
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
