// The element-wise kernels compiled for avx512 (flags in src/CMakeLists.txt); see kernels.h.
#define MOFB_KERNEL_NAMESPACE avx512
#include "core/nn/kernels_impl.inc"
