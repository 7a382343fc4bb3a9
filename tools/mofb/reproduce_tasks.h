// The tasks of `mofb reproduce`: one per (experiment, seed, agent role) — making the agent
// (pretraining or the control) and every extraction of it. By default each runs in turn in this
// process. The MPI driver (tools/mofb-mpi) spreads them over ranks in two passes over the same
// command: in the first every rank runs the tasks it claims and skips the others, recording what
// each run task produced (TaskRecord); in the second rank 0 replays every task from the records
// and builds the tables, files and plots that one process would, without running anything.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reproduce_common.h"

namespace mofb_cli {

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

// The scheduler of the tasks that follow (nullptr: every task runs here); the task numbering
// starts again at 0.
void set_task_scheduler(TaskScheduler* scheduler);

// Runs one task: body(agent, seconds) with the agent made by make (mode run), a stand-in
// made by stand_in (skip, replay), and run_job / create_job / the log behaving as the mode
// says while it runs.
void run_task(const ReproduceOptions& o, const std::string& label,
              const std::function<double(Agent&)>& make, const std::function<Agent()>& stand_in,
              const std::function<void(const Agent&, double)>& body);

// For run_job, create_job and ReproduceOptions::log: the mode of the running task (run when
// none), the next recorded outcome of a replayed one, and the record of one that runs.
TaskMode current_task_mode();
Outcome next_replayed_outcome();
void record_outcome(const Outcome& outcome);
// Whether a log line should be printed (false in a skipped task and during a first MPI pass);
// in a task that runs, the lines of making its agent are also recorded.
bool log_line(const std::string& line);

}  // namespace mofb_cli
