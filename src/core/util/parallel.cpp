#include "core/util/parallel.h"

#include <exception>
#include <mutex>

namespace mofb::core {
namespace {

thread_local int t_threads = 1;

}  // namespace

int parallel_threads() { return t_threads; }

ScopedParallelism::ScopedParallelism(int threads) : previous_(t_threads) {
  t_threads = threads < 1 ? 1 : threads;
}

ScopedParallelism::~ScopedParallelism() { t_threads = previous_; }

void run_chunks(int chunks, const std::function<void(int)>& chunk) {
  const int threads = t_threads < chunks ? t_threads : chunks;
  if (threads <= 1) {
    for (int c = 0; c < chunks; ++c) chunk(c);
    return;
  }
  std::exception_ptr failure;
  std::mutex failure_mutex;
  // Static round-robin assignment: which thread runs which chunk is fixed, though nothing
  // depends on it. Exceptions must not leave an OpenMP region, so each is caught here.
#if defined(MOFB_USE_OPENMP)
#pragma omp parallel for num_threads(threads) schedule(static, 1)
#endif
  for (int c = 0; c < chunks; ++c) {
    try {
      chunk(c);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace mofb::core
