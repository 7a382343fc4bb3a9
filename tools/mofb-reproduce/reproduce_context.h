// The context one pass of `mofb-reproduce discrete` runs in, handed by reference to everything
// that trains, extracts, logs or writes: the task scheduler, whether this process writes the
// result files, and the state of the running task (its mode, its record or the record it
// replays). The mofb-reproduce tool makes one that runs every task and writes; mofb-mpi makes
// one per pass (tools/mofb-mpi/main.cpp). Nothing of it is process-wide.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include <mofb.hpp>

#include "outcome.h"
#include "reproduce_options.h"
#include "task_scheduler.h"

namespace mofb_reproduce {

class ReproduceContext {
 public:
  // Every task runs here, in turn, and this process writes the results.
  ReproduceContext();
  // The tasks run, skip or replay as `scheduler` says (which must outlive the context); the
  // result files are written only if `writes_outputs`. Task numbers start at 0.
  ReproduceContext(TaskScheduler& scheduler, bool writes_outputs);
  ReproduceContext(const ReproduceContext&) = delete;
  ReproduceContext& operator=(const ReproduceContext&) = delete;

  // Whether this process writes the result files, tables and plots (false in the first pass of
  // an MPI run: rank 0 writes them when it replays).
  bool writes_outputs() const { return writes_outputs_; }

  // Runs the next task: body(agent, seconds) with the agent made by make (mode run) or a
  // stand-in made by stand_in (skip, replay), while mode(), run_job and log behave as the
  // task's mode says.
  void run_task(const ReproduceOptions& o, const std::string& label,
                const std::function<double(mofb::Agent&)>& make,
                const std::function<mofb::Agent()>& stand_in,
                const std::function<void(const mofb::Agent&, double)>& body);

  // The mode of the running task (run outside of any task).
  TaskMode mode() const { return active_ ? mode_ : TaskMode::run; }
  // For run_job (extraction_jobs.h): the next recorded outcome of a replayed task (zero in a
  // skipped one), and the record of an outcome of a task that runs.
  Outcome next_replayed_outcome();
  void record_outcome(const Outcome& outcome);

  // Prints a line of the per-seed log to stderr unless o.quiet, in a skipped task or in a pass
  // that writes nothing; while a task that runs makes its agent, the line is also recorded.
  void log(const ReproduceOptions& o, const std::string& line);

 private:
  InProcessScheduler in_process_;  // the scheduler of the first constructor
  TaskScheduler& scheduler_;
  const bool writes_outputs_;
  std::size_t next_index_ = 0;
  // The running task, if any.
  bool active_ = false;
  TaskMode mode_ = TaskMode::run;
  bool making_agent_ = false;
  TaskRecord record_;                   // mode run
  const TaskRecord* replay_ = nullptr;  // mode replay
  std::size_t replay_cursor_ = 0;
};

}  // namespace mofb_reproduce
