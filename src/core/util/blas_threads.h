// The thread count of the BLAS behind Eigen's large products (OpenBLAS). It is a process-wide
// setting, so it is changed only for the duration of a training call and then restored.
#pragma once

namespace mofb::core {

class ScopedBlasThreads {
 public:
  explicit ScopedBlasThreads(int threads);
  ~ScopedBlasThreads();
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

 private:
  int previous_;
};

}  // namespace mofb::core
