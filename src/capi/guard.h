// The C shims' common machinery: the thread-local last error, the exception guard that keeps
// every C++ exception inside the library, and argument validation helpers whose messages name
// the offending argument.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <string>
#include <thread>

#include "core/util/error.h"
#include "mofb.h"

namespace mofb::capi {

// Records a failure on the calling thread and returns `status`.
mofb_status set_error(mofb_status status, const std::string& message);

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

inline void require_arg(const void* pointer, const char* name) {
  if (pointer == nullptr) fail(MOFB_EINVAL, std::string(name) + " is NULL");
}

// An array argument (data, len) that must hold exactly `expected` elements.
template <typename T>
void require_array(const T* data, std::size_t len, std::size_t expected, const char* name,
                   const char* len_name) {
  if (len != expected) {
    fail(MOFB_ERANGE, std::string(len_name) + " is " + std::to_string(len) + ", expected " +
                          std::to_string(expected));
  }
  if (expected != 0 && data == nullptr) fail(MOFB_EINVAL, std::string(name) + " is NULL");
}

// Every value of (data, n) must be finite.
inline void require_finite(const double* data, std::size_t n, const char* name) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(data[i])) {
      fail(MOFB_EINVAL, std::string(name) + "[" + std::to_string(i) + "] is not finite");
    }
  }
}

// a * b, failing with MOFB_ERANGE on overflow.
inline std::size_t checked_product(std::size_t a, std::size_t b, const char* what) {
  if (a != 0 && b > static_cast<std::size_t>(-1) / a) {
    fail(MOFB_ERANGE, std::string(what) + " overflows size_t");
  }
  return a * b;
}

// An options struct's num_threads: 0 means one per online CPU; above 1024 fails with
// MOFB_ERANGE naming `name`.
inline int thread_count(std::uint32_t requested, const char* name) {
  constexpr std::uint32_t kMaxThreads = 1024;
  if (requested > kMaxThreads) {
    fail(MOFB_ERANGE, std::string(name) + " is " + std::to_string(requested) + ", above the limit " +
                          std::to_string(kMaxThreads));
  }
  if (requested != 0) return static_cast<int>(requested);
  const unsigned online = std::thread::hardware_concurrency();
  return online == 0 ? 1 : static_cast<int>(online);
}

// Reads a caller's versioned struct (struct_size first) into `out`, which holds the defaults.
// Accepts sizes from `min_size` (the first published size) up to sizeof(T); a larger size is
// accepted only if the caller's unknown tail is all zero (the caller was compiled against a
// newer header but uses no new field).
template <typename T>
void read_versioned(T& out, const T* in, std::size_t min_size, const char* name) {
  if (in == nullptr) return;
  const std::size_t size = in->struct_size;
  if (size < min_size) {
    fail(MOFB_EVERSION, std::string(name) + ": struct_size " + std::to_string(size) +
                            " unsupported (min " + std::to_string(min_size) + ", max " +
                            std::to_string(sizeof(T)) + ")");
  }
  if (size > sizeof(T)) {
    const unsigned char* tail = reinterpret_cast<const unsigned char*>(in) + sizeof(T);
    for (std::size_t i = 0; i < size - sizeof(T); ++i) {
      if (tail[i] != 0) {
        fail(MOFB_EVERSION, std::string(name) + ": struct_size " + std::to_string(size) +
                                " unsupported (max " + std::to_string(sizeof(T)) +
                                ") and its unknown fields are set");
      }
    }
  }
  std::memcpy(&out, in, size < sizeof(T) ? size : sizeof(T));
  out.struct_size = static_cast<std::uint32_t>(sizeof(T));
}

// Writes `value` into a caller's versioned output struct whose struct_size the caller set: at
// least min_size (the first published size), and only as many bytes as it says are written
// (a newer library never overruns an older caller's struct). `init_hint` names its _INIT macro.
template <typename T>
void write_versioned(T* out, T value, std::size_t min_size, const char* init_hint) {
  require_arg(out, "out");
  const std::size_t size = out->struct_size;
  if (size < min_size) {
    fail(MOFB_EVERSION, "out->struct_size " + std::to_string(size) +
                            " unsupported; initialise it with " + init_hint);
  }
  value.struct_size = static_cast<std::uint32_t>(size < sizeof(T) ? size : sizeof(T));
  std::memcpy(out, &value, size < sizeof(T) ? size : sizeof(T));
}

// Initialises a caller's versioned struct with `defaults`: the struct_size must be a size the
// library knows (from min_size up to sizeof(T)); only that many bytes are written.
template <typename T>
void init_versioned(T* out, std::size_t struct_size, const T& defaults, std::size_t min_size,
                    const char* name) {
  require_arg(out, name);
  if (struct_size < min_size || struct_size > sizeof(T)) {
    fail(MOFB_EVERSION, std::string(name) + ": struct_size " + std::to_string(struct_size) +
                            " unsupported (min " + std::to_string(min_size) + ", max " +
                            std::to_string(sizeof(T)) + ")");
  }
  std::memcpy(out, &defaults, struct_size);
  out->struct_size = static_cast<std::uint32_t>(struct_size);
}

}  // namespace mofb::capi
