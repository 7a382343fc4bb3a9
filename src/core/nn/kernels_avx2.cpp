// The element-wise kernels compiled for avx2 (flags in src/CMakeLists.txt); see kernels.h.
#define MOFB_KERNEL_NAMESPACE avx2
#include "core/nn/kernels_impl.inc"
