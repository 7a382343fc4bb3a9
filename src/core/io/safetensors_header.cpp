// The helpers the safetensors encoder and decoder share (safetensors_header.h): dtype sizes,
// checked counts, quoting, UTF-8 validity and the data and header checksums.
#include "core/io/safetensors_header.h"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/io/safetensors.h"

namespace mofb::core::io::detail {
namespace {

using Json = nlohmann::json;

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

}  // namespace

std::size_t dtype_size_or_zero(const std::string& dtype) {
  if (dtype == kDtypeF32) return 4;
  if (dtype == kDtypeF64) return 8;
  if (dtype == kDtypeI64) return 8;
  if (dtype == kDtypeU8) return 1;
  return 0;
}

bool checked_element_count(const std::vector<std::int64_t>& shape, std::uint64_t& count) {
  count = 1;
  for (std::int64_t dim : shape) {
    if (dim < 0) return false;
    if (__builtin_mul_overflow(count, static_cast<std::uint64_t>(dim), &count)) return false;
  }
  return true;
}

bool checked_byte_count(const std::vector<std::int64_t>& shape, const std::string& dtype,
                        std::uint64_t& bytes) {
  std::uint64_t count = 0;
  const std::size_t size = dtype_size_or_zero(dtype);
  return size != 0 && checked_element_count(shape, count) &&
         !__builtin_mul_overflow(count, static_cast<std::uint64_t>(size), &bytes);
}

std::string json_quoted(const std::string& text) {
  return Json(text).dump(-1, ' ', false, Json::error_handler_t::replace);
}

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

}  // namespace mofb::core::io::detail
