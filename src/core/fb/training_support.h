// What the agent's training loops share (fb_agent.cpp: updates and offline training;
// fb_collection.cpp: online collection). Internal to the fb module.
#pragma once

#include <chrono>
#include <cstdint>

#include "core/fb/fb_agent.h"
#include "core/fb/fb_loss.h"
#include "core/util/blas_threads.h"
#include "core/util/parallel.h"

namespace mofb::core::detail {

// What every computation of the agent runs under: its own fixed-chunk threads over a
// single-threaded BLAS, so the result does not depend on either thread count.
struct ComputeScope {
  explicit ComputeScope(int threads) : parallel(threads) {}
  ScopedSingleThreadedBlas single_threaded_blas;
  ScopedParallelism parallel;
};

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Accumulates loss terms between progress reports.
struct LossMean {
  FbLossTerms sum;
  std::uint64_t count = 0;
  void add(const FbLossTerms& t) {
    sum.fb_offdiag += t.fb_offdiag;
    sum.fb_diag += t.fb_diag;
    sum.ortho += t.ortho;
    sum.q_loss += t.q_loss;
    sum.ortho_error += t.ortho_error;
    sum.later_steps += t.later_steps;
    ++count;
  }
  FbLossTerms take() {
    FbLossTerms mean;
    if (count != 0) {
      mean.fb_offdiag = sum.fb_offdiag / count;
      mean.fb_diag = sum.fb_diag / count;
      mean.ortho = sum.ortho / count;
      mean.q_loss = sum.q_loss / count;
      mean.ortho_error = sum.ortho_error / count;
      mean.later_steps = sum.later_steps / count;
    }
    *this = LossMean{};
    return mean;
  }
};

// A training call's progress reports: one each time the count of steps (online) or updates
// (offline) done crosses a multiple of report_every before the end, and one at the end.
class ProgressReporter {
 public:
  ProgressReporter(const ProgressFn& progress, std::uint64_t report_every, std::uint64_t total)
      : progress_(progress), report_every_(report_every), start_(std::chrono::steady_clock::now()) {
    report_.chunk_total = total;
  }
  // After the call's count went from `before` to `done` (one step, one update, or a round of
  // lanes): false if the callback asked to stop.
  bool after(std::uint64_t before, std::uint64_t done, const FbAgent& agent, LossMean& losses) {
    if (!progress_ || report_every_ == 0 || done >= report_.chunk_total) return true;
    if (done / report_every_ == before / report_every_) return true;
    return progress_(fill(done, agent, losses));
  }
  void finish(const FbAgent& agent, LossMean& losses) {
    if (progress_) progress_(fill(report_.chunk_total, agent, losses));
  }

 private:
  const TrainProgress& fill(std::uint64_t done, const FbAgent& agent, LossMean& losses) {
    report_.env_steps = agent.env_steps();
    report_.updates = agent.updates();
    report_.episodes = agent.episodes();
    report_.chunk_done = done;
    report_.elapsed_seconds = seconds_since(start_);
    report_.loss = losses.take();
    return report_;
  }

  const ProgressFn& progress_;
  std::uint64_t report_every_;
  std::chrono::steady_clock::time_point start_;
  TrainProgress report_;
};

}  // namespace mofb::core::detail
