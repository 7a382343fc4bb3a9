// Errors raised by the libmofb core.
//
// The core reports every failure by throwing mofb::core::Error with a kind and a message that
// names the offending argument. It knows nothing of the C ABI: src/capi maps each kind to a
// public mofb_status at the boundary.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace mofb::core {

enum class ErrorKind {
  invalid_argument,  // NULL, NaN, unknown value
  out_of_range,      // a length, size or index out of range or mismatched
  bad_state,         // wrong call order
  version,           // unsupported struct size or file version
  not_supported,     // the object cannot do this
  io,                // file system failure
  callback,          // a user callback failed or returned invalid data
  canceled,          // the operation was cancelled
  not_found,         // a named object does not exist
  out_of_memory,     // an allocation failed
  internal           // a broken invariant
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

// A number as messages show it: 9 significant digits, "nan" and "inf" spelled out
// (std::to_string prints a fixed 6 decimals, which turns 1e-9 into 0.000000).
inline std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

// Throws Error(kind, message) when `condition` is false.
inline void require(bool condition, ErrorKind kind, const std::string& message) {
  if (!condition) throw Error(kind, message);
}

// The same for a literal: no std::string is built unless the check fails.
inline void require(bool condition, ErrorKind kind, const char* message) {
  if (!condition) throw Error(kind, message);
}

// The same with a message built only when the check fails, for checks on hot paths (an
// environment step, a gradient update), where composing the message on every success would
// cost more than the check: require(ok, kind, [&] { return "x " + std::to_string(x); }).
template <class MakeMessage,
          class = std::enable_if_t<std::is_invocable_r_v<std::string, MakeMessage&>>>
inline void require(bool condition, ErrorKind kind, MakeMessage&& make_message) {
  if (!condition) throw Error(kind, make_message());
}

}  // namespace mofb::core
