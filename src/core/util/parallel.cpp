#include "core/util/parallel.h"

#include <exception>
#include <mutex>

namespace mofb::core {
namespace {

thread_local int t_threads = 1;
// Set while this thread runs a chunk: work nested inside a chunk runs serially, so a parallel
// caller (an extraction job's rollouts) and a parallel callee (the agent's products) never
// multiply their threads.
thread_local bool t_in_chunk = false;

// Runs one chunk with nesting disabled on this thread.
void run_one(const std::function<void(int)>& chunk, int c) {
  const bool was_in_chunk = t_in_chunk;
  const int threads = t_threads;
  t_in_chunk = true;
  t_threads = 1;
  try {
    chunk(c);
  } catch (...) {
    t_in_chunk = was_in_chunk;
    t_threads = threads;
    throw;
  }
  t_in_chunk = was_in_chunk;
  t_threads = threads;
}

}  // namespace

int parallel_threads() { return t_threads; }

ScopedParallelism::ScopedParallelism(int threads) : previous_(t_threads) {
  t_threads = t_in_chunk || threads < 1 ? 1 : threads;
}

ScopedParallelism::~ScopedParallelism() { t_threads = previous_; }

void run_chunks(int chunks, const std::function<void(int)>& chunk) {
  const int threads = t_threads < chunks ? t_threads : chunks;
  if (threads <= 1) {
    for (int c = 0; c < chunks; ++c) run_one(chunk, c);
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
      run_one(chunk, c);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace mofb::core
