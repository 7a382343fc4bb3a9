// `mofb-mpi reproduce discrete`: the tasks of `mofb-reproduce discrete` (task_scheduler.h) spread
// over the ranks
// with dynamic load balancing. Every rank walks the same command; a rank that is free claims the
// next task number from a counter on rank 0 (MPI_Fetch_and_op on a one-sided window), so tasks
// of very different sizes (a 100k-step pretraining, a control that trains nothing) keep every
// rank busy; it runs the tasks it claimed and skips the others. The records then go to rank 0,
// which walks the command again, replaying every task, and writes what one process writes.
#pragma once

#include <map>
#include <string>

#include "mpi_rank.h"
#include "task_scheduler.h"

namespace mofb_mpi {

class MpiTaskScheduler final : public mofb_reproduce::TaskScheduler {
 public:
  explicit MpiTaskScheduler(const Rank& rank);  // collective; `rank` must outlive it
  ~MpiTaskScheduler() override;
  MpiTaskScheduler(const MpiTaskScheduler&) = delete;
  MpiTaskScheduler& operator=(const MpiTaskScheduler&) = delete;

  mofb_reproduce::TaskMode begin_task(std::size_t index, const std::string& label) override;
  void end_task(std::size_t index, const std::string& label,
                mofb_reproduce::TaskRecord record) override;
  const mofb_reproduce::TaskRecord* replayed(std::size_t index) const override;

  // Collective, after the first pass: frees the counter and sends every record to rank 0,
  // whose later passes replay them.
  void gather_records();

 private:
  std::size_t claim();

  const Rank& rank_;
  void* window_ = nullptr;  // an MPI_Win, kept opaque so that this header needs no <mpi.h>
  void* counter_ = nullptr;
  std::size_t claimed_ = 0;
  bool replaying_ = false;
  double task_start_ = 0.0;
  std::map<std::size_t, mofb_reproduce::TaskRecord> records_;
};

}  // namespace mofb_mpi
