// Reading the safetensors container: Decoder parses and verifies a file's header, tiling and
// checksums; decode_safetensors and load_safetensors.
#include <algorithm>
#include <iterator>
#include <limits>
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
using Json = nlohmann::json;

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

TensorFile decode_safetensors(const std::string& bytes, const std::string& what) {
  return Decoder(bytes, what).decode();
}

TensorFile load_safetensors(const std::string& path, std::size_t max_bytes) {
  return decode_safetensors(read_file(path, max_bytes), path);
}

}  // namespace mofb::core::io
