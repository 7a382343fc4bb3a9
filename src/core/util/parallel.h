// Deterministic parallelism for the training and query hot paths.
//
// Work is cut into chunks whose number and bounds depend only on the problem's shape, never on
// the thread count; threads merely execute chunks. Every chunk does the same arithmetic
// whichever thread runs it, so results are bit-identical for 1, 2 or any number of threads.
// (OpenBLAS's own multi-threaded sgemm splits the work by thread count and rounds differently
// from its single-threaded path - measured - so the BLAS itself always runs single-threaded
// inside a chunk.)
//
// The thread count is a per-calling-thread setting, installed for the duration of a call by
// ScopedParallelism; by default it is 1. Inside a chunk it is 1: nested work runs serially. Chunks
// run on OpenMP threads (libgomp) when the library is built with it, otherwise one after another on
// the caller's thread.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <functional>

namespace mofb::core {

// The maximum number of threads run_chunks() uses on the calling thread.
int parallel_threads();

class ScopedParallelism {
 public:
  explicit ScopedParallelism(int threads);
  ~ScopedParallelism();
  ScopedParallelism(const ScopedParallelism&) = delete;
  ScopedParallelism& operator=(const ScopedParallelism&) = delete;

 private:
  int previous_;
};

// Calls chunk(i) for every i in [0, chunks), on up to parallel_threads() threads, and returns
// when all are done. Chunks must write disjoint memory. An exception thrown by a chunk is
// rethrown on the caller's thread (the first one, if several throw).
void run_chunks(int chunks, const std::function<void(int)>& chunk);

// Calls block(begin, count) over [0, n) cut into fixed blocks of kElementBlock elements (the
// last one shorter), on up to parallel_threads() threads: for element-wise passes over large
// arrays (optimiser steps, target-network averaging).
// 256K values: a small network's arrays (the DST default has 68K parameters per head) stay one
// block on the calling thread, where waking a second thread for half of them cost more than it
// saved (measured in the whole pretraining loop, bench/README.md).
constexpr Eigen::Index kElementBlock = Eigen::Index{1} << 18;
template <typename Block>
void for_each_block(Eigen::Index n, const Block& block) {
  const Eigen::Index blocks = (n + kElementBlock - 1) / kElementBlock;
  if (blocks <= 1) {
    if (n > 0) block(Eigen::Index{0}, n);
    return;
  }
  run_chunks(static_cast<int>(blocks), [&](int c) {
    const Eigen::Index begin = static_cast<Eigen::Index>(c) * kElementBlock;
    block(begin, std::min(kElementBlock, n - begin));
  });
}

// Calls block(begin, count) over the rows [0, rows) of a rows x cols matrix, cut into fixed
// blocks of about kRowBlockElements values, on up to parallel_threads() threads: for row-wise
// passes (LayerNorm) over a batch.
constexpr Eigen::Index kRowBlockElements = Eigen::Index{1} << 14;
template <typename Block>
void for_each_row_block(Eigen::Index rows, Eigen::Index cols, const Block& block) {
  const Eigen::Index block_rows =
      std::max<Eigen::Index>(8, kRowBlockElements / std::max<Eigen::Index>(cols, 1));
  const Eigen::Index blocks = (rows + block_rows - 1) / block_rows;
  if (blocks <= 1) {
    if (rows > 0) block(Eigen::Index{0}, rows);
    return;
  }
  run_chunks(static_cast<int>(blocks), [&](int c) {
    const Eigen::Index begin = static_cast<Eigen::Index>(c) * block_rows;
    block(begin, std::min(block_rows, rows - begin));
  });
}

// The number of row blocks product_by_rows() (nn/gemm.h) splits a (rows x depth) * (depth x cols)
// product into: 1 for products too small to gain from threads, otherwise kProductChunks. A function
// of the shape only.
constexpr int kProductChunks = 2;
inline int product_chunks(Eigen::Index rows, Eigen::Index cols, Eigen::Index depth) {
  // Below these, waking a thread costs more than it saves. Measured with oneDNN (about 240
  // GFLOP/s per core): 256 x 256 x 32 ran slower on two threads than on one and 128^3 only 1.2x
  // faster (mofb_bench_gemm_peak), and the DST default's pretraining loop (batch 128) ran
  // faster on one thread than with its 128-row products cut in two (bench/README.md).
  constexpr double kMinMultiplyAdds = 1 << 22;
  constexpr Eigen::Index kMinRowsPerChunk = 128;
  return rows >= kMinRowsPerChunk * kProductChunks && static_cast<double>(rows) *
                                                              static_cast<double>(cols) *
                                                              static_cast<double>(depth) >=
                                                          kMinMultiplyAdds
             ? kProductChunks
             : 1;
}

}  // namespace mofb::core
