// The tasks of `mofb-reproduce discrete`: one per (experiment, seed, agent role) — making the
// agent (pretraining or the control) and every extraction of it. A TaskScheduler says, task by
// task, whether this process runs it, skips it or replays it from a record. In the mofb-reproduce
// tool every task runs here, in turn (InProcessScheduler). The MPI driver (tools/mofb-mpi,
// mpi_tasks.h) spreads them over ranks in two passes over the same command: in the first every
// rank runs the tasks it claims and skips the others, recording what each run task produced
// (TaskRecord); in the second rank 0 replays every task from the records and builds the tables,
// files and plots that one process would, without running anything.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "outcome.h"

namespace mofb_reproduce {

// What a task produced: the pretraining's wall time, the log lines of making its agent, and
// the outcome of each extraction in the order the command ran them.
struct TaskRecord {
  double pretrain_seconds = 0.0;
  std::vector<std::string> agent_log;
  std::vector<Outcome> outcomes;
};
nlohmann::json task_record_json(const TaskRecord& record);
TaskRecord task_record_from_json(const nlohmann::json& j);

enum class TaskMode {
  run,     // make the agent and run the extractions (and record them)
  skip,    // another process runs it: a stand-in agent, zero outcomes, nothing written
  replay,  // return the recorded outcomes: nothing trained, run or written
};

class TaskScheduler {
 public:
  virtual ~TaskScheduler() = default;
  // Task `index` (in the command's order; `label` names it) is about to start.
  virtual TaskMode begin_task(std::size_t index, const std::string& label) = 0;
  // A task that ran in this process ended with `record`.
  virtual void end_task(std::size_t index, const std::string& label, TaskRecord record) = 0;
  // The record of task `index` for a replay (nullptr if there is none).
  virtual const TaskRecord* replayed(std::size_t index) const = 0;
};

// Every task runs here, in turn; nothing is recorded.
class InProcessScheduler final : public TaskScheduler {
 public:
  TaskMode begin_task(std::size_t, const std::string&) override { return TaskMode::run; }
  void end_task(std::size_t, const std::string&, TaskRecord) override {}
  const TaskRecord* replayed(std::size_t) const override { return nullptr; }
};

}  // namespace mofb_reproduce
