// What the agents' training loops share (fb_agent.cpp: updates and offline training;
// fb_collection.cpp: online collection; core/actor: the continuous agent's). Internal to the
// core.
#pragma once

#include <chrono>
#include <cstdint>

#include "core/fb/fb_loss.h"
#include "core/fb/train_progress.h"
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
  double actor_sum = 0;  // the continuous agent's actor loss
  std::uint64_t count = 0;
  void add(const FbLossTerms& t, double actor_loss = 0) {
    actor_sum += actor_loss;
    sum.fb_offdiag += t.fb_offdiag;
    sum.fb_diag += t.fb_diag;
    sum.ortho += t.ortho;
    sum.q_loss += t.q_loss;
    sum.ortho_error += t.ortho_error;
    sum.later_steps += t.later_steps;
    ++count;
  }
  // The mean terms since the last take(), and the mean actor loss into *actor_mean if given.
  FbLossTerms take(double* actor_mean = nullptr) {
    FbLossTerms mean;
    if (actor_mean != nullptr) *actor_mean = count != 0 ? actor_sum / count : 0.0;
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
  // Agent: FbAgent or ActorFbAgent (env_steps(), updates(), episodes()).
  template <class Agent>
  bool after(std::uint64_t before, std::uint64_t done, const Agent& agent, LossMean& losses) {
    if (!progress_ || report_every_ == 0 || done >= report_.chunk_total) return true;
    if (done / report_every_ == before / report_every_) return true;
    return progress_(fill(done, agent, losses));
  }
  template <class Agent>
  void finish(const Agent& agent, LossMean& losses) {
    if (progress_) progress_(fill(report_.chunk_total, agent, losses));
  }

 private:
  template <class Agent>
  const TrainProgress& fill(std::uint64_t done, const Agent& agent, LossMean& losses) {
    report_.env_steps = agent.env_steps();
    report_.updates = agent.updates();
    report_.episodes = agent.episodes();
    report_.chunk_done = done;
    report_.elapsed_seconds = seconds_since(start_);
    report_.loss = losses.take(&report_.actor_loss);
    return report_;
  }

  const ProgressFn& progress_;
  std::uint64_t report_every_;
  std::chrono::steady_clock::time_point start_;
  TrainProgress report_;
};

}  // namespace mofb::core::detail
