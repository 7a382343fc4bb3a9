// What the safetensors encoder and decoder share: a tensor's header entry, the header's
// reserved keys, checked element and byte counts, quoting for messages and the two checksums.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mofb::core::io::detail {

inline constexpr const char* kMetadataKey = "__metadata__";
inline constexpr std::size_t kLengthFieldBytes = 8;
inline constexpr std::size_t kDataAlignment = 8;

// One tensor's header entry: what the header says, before any bytes are attached.
struct Entry {
  std::string name;
  std::string dtype;
  std::vector<std::int64_t> shape;
  std::uint64_t begin = 0;  // data_offsets, relative to the data buffer
  std::uint64_t end = 0;
};

// The bytes of one element of `dtype`, 0 for an unknown dtype.
std::size_t dtype_size_or_zero(const std::string& dtype);

// False for a negative dimension or an element count that overflows 64 bits.
bool checked_element_count(const std::vector<std::int64_t>& shape, std::uint64_t& count);

// False when shape × dtype overflows 64 bits (or the shape is invalid or the dtype unknown).
bool checked_byte_count(const std::vector<std::int64_t>& shape, const std::string& dtype,
                        std::uint64_t& bytes);

// A name as a JSON string literal: quoted, with control characters escaped, so that any
// name read from a file is safe to show.
std::string json_quoted(const std::string& text);

// `text` with every byte outside printable ASCII replaced by '?': nlohmann's parse errors
// quote raw input bytes, which may be binary garbage.
std::string printable(const std::string& text);

bool is_valid_utf8(const std::string& text);

// The CRC-32 of `size` bytes (zlib's), of any length.
std::uint32_t crc32_of(const unsigned char* data, std::size_t size);

// 8 lowercase hex digits.
std::string crc_to_hex(std::uint32_t crc);

// Accepts exactly what crc_to_hex writes: 8 lowercase hex digits.
bool parse_crc_hex(const std::string& text, std::uint32_t& crc);

// The CRC-32 of the header's content, kHeaderCrcKey excepted (safetensors_header.cpp says how).
std::uint32_t header_crc(const std::map<std::string, std::string>& metadata,
                         const std::vector<Entry>& entries_in_data_order);

// The metadata keys the container writes itself (kFormatKey and the others, safetensors.h).
bool is_reserved_metadata_key(const std::string& key);

}  // namespace mofb::core::io::detail
