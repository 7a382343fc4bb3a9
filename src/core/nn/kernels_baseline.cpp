// The element-wise kernels compiled for baseline (flags in src/CMakeLists.txt); see kernels.h.
#define MOFB_KERNEL_NAMESPACE baseline
#include "core/nn/kernels_impl.inc"
