#include "core/nn/kernels.h"

#include <cstdlib>
#include <cstring>
#include <initializer_list>

namespace mofb::core::nn {

// One table per ISA, each defined by its own translation unit (kernels_impl.inc).
namespace baseline {
extern const ElementwiseKernels kKernels;
}
namespace avx2 {
extern const ElementwiseKernels kKernels;
}
namespace avx512 {
extern const ElementwiseKernels kKernels;
}

namespace {

// What the CPU and the operating system support (libgcc checks XGETBV for the vector state).
CpuIsa detect_cpu_isa() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl")) {
    return CpuIsa::avx512;
  }
  if (__builtin_cpu_supports("avx2")) return CpuIsa::avx2;
  return CpuIsa::baseline;
}

// The supported ISA, capped by MOFB_CPU_ISA (an unknown name is ignored: a library must not
// abort its host over an environment variable).
CpuIsa chosen_isa() {
  const CpuIsa supported = detect_cpu_isa();
  const char* cap = std::getenv("MOFB_CPU_ISA");
  if (cap == nullptr) return supported;
  for (const CpuIsa isa : {CpuIsa::baseline, CpuIsa::avx2, CpuIsa::avx512}) {
    if (std::strcmp(cap, cpu_isa_name(isa)) == 0) return isa < supported ? isa : supported;
  }
  return supported;
}

const ElementwiseKernels& table_of(CpuIsa isa) {
  switch (isa) {
    case CpuIsa::avx512:
      return avx512::kKernels;
    case CpuIsa::avx2:
      return avx2::kKernels;
    case CpuIsa::baseline:
      break;
  }
  return baseline::kKernels;
}

}  // namespace

const char* cpu_isa_name(CpuIsa isa) {
  switch (isa) {
    case CpuIsa::baseline:
      return "baseline";
    case CpuIsa::avx2:
      return "avx2";
    case CpuIsa::avx512:
      return "avx512";
  }
  return "unknown";
}

CpuIsa cpu_isa_supported() {
  static const CpuIsa supported = detect_cpu_isa();
  return supported;
}

CpuIsa kernels_isa() {
  static const CpuIsa isa = chosen_isa();
  return isa;
}

const ElementwiseKernels& kernels() {
  static const ElementwiseKernels& table = table_of(kernels_isa());
  return table;
}

const ElementwiseKernels* kernels_for(CpuIsa isa) {
  return isa <= cpu_isa_supported() ? &table_of(isa) : nullptr;
}

}  // namespace mofb::core::nn
