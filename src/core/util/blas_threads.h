// The thread count of the BLAS behind Eigen's large products (OpenBLAS). It is a process-wide
// setting, so it is changed only while at least one libmofb computation runs and restored
// when the last one ends: concurrent callers share one reference-counted override.
#pragma once

namespace mofb::core {

// Runs OpenBLAS on one thread while it lives (libmofb parallelises above the BLAS, in fixed
// chunks, so that results do not depend on the thread count).
class ScopedSingleThreadedBlas {
 public:
  ScopedSingleThreadedBlas();
  ~ScopedSingleThreadedBlas();
  ScopedSingleThreadedBlas(const ScopedSingleThreadedBlas&) = delete;
  ScopedSingleThreadedBlas& operator=(const ScopedSingleThreadedBlas&) = delete;
};

// The host's setting, as an application would change it (tests).
void set_host_blas_threads(int threads);
int host_blas_threads();

}  // namespace mofb::core
