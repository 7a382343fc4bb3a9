// The C shims' error machinery: the thread-local last error and the exception guard that keeps
// every C++ exception inside the library. The argument conversions are in capi/marshal.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <string>

#include "core/util/error.h"
#include "mofb.h"

namespace mofb::capi {

// Records a failure on the calling thread and returns `status`.
mofb_status set_error(mofb_status status, const std::string& message);

// How many errors the calling thread has recorded (set_error, mofb_error_set): a bridge to a
// user callback compares it before and after the call to learn whether the callback recorded
// its own message (last_error_message()) with mofb_error_set.
std::uint64_t error_count();
std::string last_error_message();
// ": <message>" when the thread recorded an error since error_count() was `before`, else "".
inline std::string callback_message(std::uint64_t before) {
  return error_count() != before ? ": " + last_error_message() : std::string();
}

// The public status for a core error kind.
mofb_status status_for(core::ErrorKind kind);

// Thrown by the validation helpers; carries a public status directly.
struct ArgumentError {
  mofb_status status;
  std::string message;
};

[[noreturn]] inline void fail(mofb_status status, const std::string& message) {
  throw ArgumentError{status, message};
}

// Runs `body` (which returns mofb_status) and turns every exception into a status plus a
// thread-local message. Every extern "C" function that can fail goes through this.
template <typename Body>
mofb_status guarded(const char* function, Body&& body) noexcept {
  try {
    return body();
  } catch (const ArgumentError& e) {
    return set_error(e.status, std::string(function) + ": " + e.message);
  } catch (const core::Error& e) {
    return set_error(status_for(e.kind()), std::string(function) + ": " + e.what());
  } catch (const std::bad_alloc&) {
    return set_error(MOFB_ENOMEM, std::string(function) + ": out of memory");
  } catch (const std::exception& e) {
    return set_error(MOFB_EINTERNAL, std::string(function) + ": internal error: " + e.what());
  } catch (...) {
    return set_error(MOFB_EINTERNAL, std::string(function) + ": internal error: unknown exception");
  }
}

}  // namespace mofb::capi
