#include "reproduce_tasks.h"

#include <stdexcept>
#include <utility>

#include "job_runner.h"

namespace mofb_cli {
namespace {

// Every task runs here, in turn.
class InProcess final : public TaskScheduler {
 public:
  TaskMode begin_task(std::size_t, const std::string&) override { return TaskMode::run; }
  void end_task(std::size_t, const std::string&, TaskRecord) override {}
  const TaskRecord* replayed(std::size_t) const override { return nullptr; }
};

struct TaskState {
  TaskScheduler* scheduler = nullptr;
  std::size_t next_index = 0;
  // The running task, if any.
  bool active = false;
  TaskMode mode = TaskMode::run;
  bool making_agent = false;
  TaskRecord record;                   // mode run
  const TaskRecord* replay = nullptr;  // mode replay
  std::size_t replay_cursor = 0;
};

TaskState& state() {
  static TaskState s;
  return s;
}

TaskScheduler& scheduler() {
  static InProcess in_process;
  return state().scheduler != nullptr ? *state().scheduler : in_process;
}

nlohmann::json outcome_record_json(const Outcome& o) {
  nlohmann::json j = outcome_json(o);
  j["hv_reference"] = o.hv_reference;
  return j;
}

Outcome outcome_from_json(const nlohmann::json& j) {
  Outcome o;
  o.recovered = j.at("recovered").get<uint64_t>();
  o.archive_recovered = j.at("archive_recovered").get<uint64_t>();
  o.reference_size = j.at("reference_size").get<uint64_t>();
  o.candidates = j.at("candidates").get<uint64_t>();
  o.hypervolume = j.at("hypervolume").get<double>();
  o.archive_hypervolume = j.at("archive_hypervolume").get<double>();
  o.env_steps = j.at("env_steps").get<uint64_t>();
  o.seconds = j.at("seconds").get<double>();
  o.hv_reference = j.at("hv_reference").get<std::vector<double>>();
  return o;
}

}  // namespace

nlohmann::json task_record_json(const TaskRecord& record) {
  nlohmann::json outcomes = nlohmann::json::array();
  for (const Outcome& o : record.outcomes) outcomes.push_back(outcome_record_json(o));
  return {{"pretrain_seconds", record.pretrain_seconds},
          {"agent_log", record.agent_log},
          {"outcomes", outcomes}};
}

TaskRecord task_record_from_json(const nlohmann::json& j) {
  TaskRecord record;
  record.pretrain_seconds = j.at("pretrain_seconds").get<double>();
  record.agent_log = j.at("agent_log").get<std::vector<std::string>>();
  for (const nlohmann::json& o : j.at("outcomes")) record.outcomes.push_back(outcome_from_json(o));
  return record;
}

void set_task_scheduler(TaskScheduler* replacement) {
  state().scheduler = replacement;
  state().next_index = 0;
}

void run_task(const ReproduceOptions& o, const std::string& label,
              const std::function<double(Agent&)>& make, const std::function<Agent()>& stand_in,
              const std::function<void(const Agent&, double)>& body) {
  TaskState& s = state();
  const std::size_t index = s.next_index++;
  s.active = true;
  s.mode = scheduler().begin_task(index, label);
  s.record = TaskRecord{};
  s.replay = nullptr;
  s.replay_cursor = 0;
  struct Reset {  // the task ends, whichever way
    ~Reset() { state().active = false; }
  } reset;
  Agent agent;
  double seconds = 0.0;
  if (s.mode == TaskMode::run) {
    s.making_agent = true;
    seconds = make(agent);
    s.making_agent = false;
    s.record.pretrain_seconds = seconds;
  } else {
    agent = stand_in();
    if (s.mode == TaskMode::replay) {
      s.replay = scheduler().replayed(index);
      if (s.replay == nullptr) throw std::runtime_error("task " + label + " has no record");
      seconds = s.replay->pretrain_seconds;
      for (const std::string& line : s.replay->agent_log) o.log(line);
    }
  }
  body(agent, seconds);
  if (s.mode == TaskMode::run) scheduler().end_task(index, label, std::move(s.record));
}

TaskMode current_task_mode() { return state().active ? state().mode : TaskMode::run; }

Outcome next_replayed_outcome() {
  TaskState& s = state();
  if (s.mode == TaskMode::skip) return Outcome{};
  if (s.replay == nullptr || s.replay_cursor >= s.replay->outcomes.size()) {
    throw std::runtime_error("a replayed task asked for more extractions than it recorded");
  }
  return s.replay->outcomes[s.replay_cursor++];
}

void record_outcome(const Outcome& outcome) {
  if (state().active && state().mode == TaskMode::run) state().record.outcomes.push_back(outcome);
}

bool log_line(const std::string& line) {
  TaskState& s = state();
  if (s.active && s.mode == TaskMode::run && s.making_agent) s.record.agent_log.push_back(line);
  if (s.active && s.mode == TaskMode::skip) return false;
  return writes_outputs();
}

}  // namespace mofb_cli
