// The C shims' conversions between the C representation and the core's: argument checks
// whose messages name the argument (NULL, lengths, finiteness, overflow, thread counts), the
// versioned structs (read, write and initialise by struct_size, against the pinned sizes of
// ABI 1.0), and the count-query convention of point-set outputs. Every check here is about
// representation; rules about meaning belong to the core (src/README.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "capi/guard.h"
#include "mofb.h"
#include "mofb/sys/env_impl.h"

namespace mofb::capi {

// The first published (ABI 1.0) size of every versioned struct, on LP64 targets: the smallest
// struct_size the library accepts. Literals, not sizeof, because an append grows sizeof but
// must not change these. A static_assert below fails when a struct grows: keep its literal and
// assert the offset of the first appended field instead (as for mofb_job_options).
namespace abi10 {
inline constexpr std::size_t kEnvOptions = 12;
inline constexpr std::size_t kEnvSpec = 40;
inline constexpr std::size_t kEnvCallbacks = 40;
inline constexpr std::size_t kAgentOptions = 40;
inline constexpr std::size_t kParamInfo = 56;
inline constexpr std::size_t kTrainProgress = 88;
inline constexpr std::size_t kAgentInfo = 72;
inline constexpr std::size_t kJobOptions = 96;
inline constexpr std::size_t kJobProgress = 40;
inline constexpr std::size_t kJobInfo = 72;
inline constexpr std::size_t kFrontMetrics = 88;
}  // namespace abi10

static_assert(sizeof(void*) == 8, "the pinned 1.0 struct sizes are those of LP64 targets");
// Compile-time layout checks. tests/abi/check_gate_catches_breaks.py builds deliberately broken
// layouts to prove that abidiff flags them, and defines MOFB_ABI_GATE_BROKEN_LAYOUT to get past
// these checks, which would stop such a build first.
#ifndef MOFB_ABI_GATE_BROKEN_LAYOUT
static_assert(sizeof(mofb_env_options) == abi10::kEnvOptions, "mofb_env_options grew: see abi10");
static_assert(offsetof(mofb_env_spec, obs_low) == abi10::kEnvSpec,
              "mofb_env_spec's 1.0 fields moved");
static_assert(offsetof(mofb_env_callbacks, step_batch) == abi10::kEnvCallbacks,
              "mofb_env_callbacks' 1.0 fields moved");
// The 1.1 sizes of the two structs 1.2 appended to: their 1.1 fields stay where they were.
static_assert(offsetof(mofb_env_spec, action_dim) == 72, "mofb_env_spec's 1.1 fields moved");
static_assert(offsetof(mofb_env_callbacks, step_continuous) == 56,
              "mofb_env_callbacks' 1.1 fields moved");
static_assert(offsetof(mofb_agent_options, actor_hidden) == abi10::kAgentOptions,
              "mofb_agent_options' 1.0 fields moved");
static_assert(sizeof(mofb_param_info) == abi10::kParamInfo, "mofb_param_info grew: see abi10");
static_assert(offsetof(mofb_train_progress, loss_actor) == abi10::kTrainProgress,
              "mofb_train_progress' 1.0 fields moved");
static_assert(offsetof(mofb_agent_info, kind) == abi10::kAgentInfo,
              "mofb_agent_info's 1.0 fields moved");
static_assert(offsetof(mofb_job_options, flags) == abi10::kJobOptions,
              "mofb_job_options' 1.0 fields moved");
static_assert(sizeof(mofb_job_progress) == abi10::kJobProgress,
              "mofb_job_progress grew: see abi10");
static_assert(offsetof(mofb_job_info, route_candidates) == abi10::kJobInfo,
              "mofb_job_info's 1.0 fields moved");
static_assert(sizeof(mofb_front_metrics) == abi10::kFrontMetrics,
              "mofb_front_metrics grew: see abi10");
#endif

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
    fail(MOFB_ERANGE, std::string(name) + " is " + std::to_string(requested) +
                          ", above the limit " + std::to_string(kMaxThreads));
  }
  if (requested != 0) return static_cast<int>(requested);
  const unsigned online = std::thread::hardware_concurrency();
  return online == 0 ? 1 : static_cast<int>(online);
}

// Whether `size` can be the struct_size of a T: at least `min_size` (the first published
// size) and, below sizeof(T), either that size or a whole number of T's alignment. Every
// header's sizeof(T) is such a multiple (the 1.0 size is named because an append could raise
// the alignment); any other size ends inside a field, and reading that many bytes would take
// part of a pointer for a pointer (fuzz_c_api found it: a spec whose obs_high was cut after
// one byte). Sizes above sizeof(T) are a newer caller's: what lies beyond is never read.
template <typename T>
bool readable_struct_size(std::size_t size, std::size_t min_size) {
  return size >= min_size && (size >= sizeof(T) || size == min_size || size % alignof(T) == 0);
}

// The message for a struct_size that readable_struct_size refuses (or, for init_versioned,
// one above sizeof(T)).
template <typename T>
std::string struct_size_refusal(std::size_t size, std::size_t min_size) {
  if (size >= min_size && size < sizeof(T)) {
    return "struct_size " + std::to_string(size) + " is not a multiple of " +
           std::to_string(alignof(T)) + ": no version of the header has that size";
  }
  return "struct_size " + std::to_string(size) + " unsupported (min " + std::to_string(min_size) +
         ", max " + std::to_string(sizeof(T)) + ")";
}

// Reads a caller's versioned struct (struct_size first) into `out`, which holds the defaults.
// Accepts sizes from `min_size` (the first published size) up to sizeof(T) that
// readable_struct_size allows; a larger size is accepted only if the caller's unknown tail is
// all zero (the caller was compiled against a newer header but uses no new field).
template <typename T>
void read_versioned(T& out, const T* in, std::size_t min_size, const char* name) {
  if (in == nullptr) return;
  const std::size_t size = in->struct_size;
  if (!readable_struct_size<T>(size, min_size)) {
    fail(MOFB_EVERSION, std::string(name) + ": " + struct_size_refusal<T>(size, min_size));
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

// Writes `value` into a caller's versioned output struct whose struct_size the caller set
// (its _INIT macro, named by `init_hint`): at least min_size, the first published size. Only
// min(struct_size, sizeof(T)) bytes are written, so a newer library never overruns an older
// caller's struct, and a newer caller keeps its struct_size and the unknown tail it
// initialised. A refused call writes nothing.
template <typename T>
void write_versioned(T* out, const T& value, std::size_t min_size, const char* init_hint) {
  require_arg(out, "out");
  const std::uint32_t caller_size = out->struct_size;
  if (!readable_struct_size<T>(caller_size, min_size)) {
    fail(MOFB_EVERSION, "out->" + struct_size_refusal<T>(caller_size, min_size) +
                            "; initialise it with " + init_hint);
  }
  std::memcpy(out, &value, caller_size < sizeof(T) ? caller_size : sizeof(T));
  out->struct_size = caller_size;
}

// Initialises a caller's versioned struct with `defaults`: the struct_size must be a size the
// library knows (from min_size up to sizeof(T), as readable_struct_size allows); only that
// many bytes are written.
template <typename T>
void init_versioned(T* out, std::size_t struct_size, const T& defaults, std::size_t min_size,
                    const char* name) {
  require_arg(out, name);
  if (!readable_struct_size<T>(struct_size, min_size) || struct_size > sizeof(T)) {
    fail(MOFB_EVERSION, std::string(name) + ": " + struct_size_refusal<T>(struct_size, min_size));
  }
  std::memcpy(out, &defaults, struct_size);
  out->struct_size = static_cast<std::uint32_t>(struct_size);
}

// Writes `values` (num_points points of dimension dim, row-major) to a caller's buffer with
// the count-query convention: *num_out always receives the point count; out = NULL with
// out_len = 0 asks for nothing more; otherwise out_len must hold every value (MOFB_ERANGE).
inline void write_points(double* out, std::size_t out_len, std::size_t* num_out,
                         const std::vector<double>& values, std::size_t dim, const char* out_name,
                         const char* len_name) {
  const std::size_t num_points = dim == 0 ? 0 : values.size() / dim;
  *num_out = num_points;
  if (out == nullptr && out_len == 0) return;
  require_arg(out, out_name);
  if (out_len < values.size()) {
    fail(MOFB_ERANGE, std::string(len_name) + " is " + std::to_string(out_len) + ", need " +
                          std::to_string(values.size()) + " (" + std::to_string(num_points) +
                          " points of dimension " + std::to_string(dim) + ")");
  }
  std::copy(values.begin(), values.end(), out);
}

// A boolean out-parameter that may be NULL (the caller does not want it).
inline void write_flag(int32_t* out, bool value) {
  if (out != nullptr) *out = value ? 1 : 0;
}

}  // namespace mofb::capi
