// Status strings and the thread-local last error.
#include <cstdint>
#include <cstring>
#include <string>

#include "capi/guard.h"

namespace mofb::capi {
namespace {

struct LastError {
  mofb_status status = MOFB_OK;
  std::string message;
  std::uint64_t records = 0;  // how many errors the thread has recorded: see error_count()
};

LastError& last_error() {
  thread_local LastError error;
  return error;
}

}  // namespace

mofb_status set_error(mofb_status status, const std::string& message) {
  LastError& error = last_error();
  error.status = status;
  ++error.records;
  try {
    error.message = message;
  } catch (...) {
    // Out of memory while recording the message: keep the status, drop the text.
    error.message.clear();
  }
  return status;
}

mofb_status status_for(core::ErrorKind kind) {
  switch (kind) {
    case core::ErrorKind::invalid_argument:
      return MOFB_EINVAL;
    case core::ErrorKind::out_of_range:
      return MOFB_ERANGE;
    case core::ErrorKind::bad_state:
      return MOFB_ESTATE;
    case core::ErrorKind::version:
      return MOFB_EVERSION;
    case core::ErrorKind::not_supported:
      return MOFB_ENOTSUP;
    case core::ErrorKind::io:
      return MOFB_EIO;
    case core::ErrorKind::callback:
      return MOFB_ECALLBACK;
    case core::ErrorKind::canceled:
      return MOFB_ECANCELED;
    case core::ErrorKind::not_found:
      return MOFB_ENOTFOUND;
    case core::ErrorKind::out_of_memory:
      return MOFB_ENOMEM;
    case core::ErrorKind::internal:
      return MOFB_EINTERNAL;
  }
  return MOFB_EINTERNAL;
}

std::uint64_t error_count() { return last_error().records; }

namespace {

// A C caller may pass any int as a mofb_status (C enums are ints), but in C++ loading a
// mofb_status outside its enumerators' range is undefined (UBSan: -fsanitize=enum), so the
// value is read as bytes.
int status_code(const mofb_status& status) {
  int code = 0;
  std::memcpy(&code, &status, sizeof code);
  return code;
}

// The text of a known status code, or nullptr.
const char* status_text(int code) {
  switch (code) {
    case MOFB_OK:
      return "success";
    case MOFB_EINVAL:
      return "invalid argument";
    case MOFB_ENOMEM:
      return "out of memory";
    case MOFB_ERANGE:
      return "length or index out of range";
    case MOFB_ESTATE:
      return "invalid call order";
    case MOFB_EVERSION:
      return "unsupported version or struct size";
    case MOFB_ENOTSUP:
      return "operation not supported";
    case MOFB_EIO:
      return "input/output error";
    case MOFB_ECALLBACK:
      return "user callback failed";
    case MOFB_ECANCELED:
      return "operation cancelled";
    case MOFB_EINTERNAL:
      return "internal error";
    case MOFB_ENOTFOUND:
      return "not found";
  }
  return nullptr;
}

}  // namespace

std::string last_error_message() { return last_error().message; }

}  // namespace mofb::capi

extern "C" {

const char* mofb_status_str(mofb_status status) {
  const char* text = mofb::capi::status_text(mofb::capi::status_code(status));
  return text != nullptr ? text : "unknown status";
}

const char* mofb_last_error(void) { return mofb::capi::last_error().message.c_str(); }

mofb_status mofb_last_status(void) { return mofb::capi::last_error().status; }

mofb_status mofb_error_set(mofb_status status, const char* message) {
  const int code = mofb::capi::status_code(status);
  const char* text = mofb::capi::status_text(code);
  // Built from the code, so that no value outside the enumerators is ever loaded as one.
  const mofb_status recorded =
      code == MOFB_OK || text == nullptr ? MOFB_EINVAL : static_cast<mofb_status>(code);
  try {
    return mofb::capi::set_error(recorded,
                                 message != nullptr ? message : mofb_status_str(recorded));
  } catch (...) {
    return recorded;  // no exception crosses the ABI (set_error keeps the status on failure)
  }
}

void mofb_clear_error(void) {
  mofb::capi::LastError& error = mofb::capi::last_error();
  error.status = MOFB_OK;
  error.message.clear();
}

}  // extern "C"
