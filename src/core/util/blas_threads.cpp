#include "core/util/blas_threads.h"

// OpenBLAS's thread controls (declared in its cblas.h, which would also drag in the whole
// CBLAS interface; these two are all we need).
extern "C" {
void openblas_set_num_threads(int num_threads);
int openblas_get_num_threads(void);
}

namespace mofb::core {

ScopedBlasThreads::ScopedBlasThreads(int threads) : previous_(openblas_get_num_threads()) {
  openblas_set_num_threads(threads < 1 ? 1 : threads);
}

ScopedBlasThreads::~ScopedBlasThreads() { openblas_set_num_threads(previous_); }

}  // namespace mofb::core
