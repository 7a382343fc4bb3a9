#include "core/util/blas_threads.h"

#include <mutex>

// OpenBLAS's thread controls (declared in its cblas.h, which would also drag in the whole
// CBLAS interface; these two are all we need).
extern "C" {
void openblas_set_num_threads(int num_threads);
int openblas_get_num_threads(void);
}

namespace mofb::core {
namespace {

std::mutex g_mutex;
int g_active = 0;    // live ScopedBlasThreads objects
int g_previous = 0;  // the host's setting before the first of them

}  // namespace

ScopedSingleThreadedBlas::ScopedSingleThreadedBlas() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  if (g_active++ == 0) {
    g_previous = openblas_get_num_threads();
    openblas_set_num_threads(1);
  }
}

ScopedSingleThreadedBlas::~ScopedSingleThreadedBlas() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  if (--g_active == 0) openblas_set_num_threads(g_previous);
}

void set_host_blas_threads(int threads) { openblas_set_num_threads(threads); }
int host_blas_threads() { return openblas_get_num_threads(); }

}  // namespace mofb::core
