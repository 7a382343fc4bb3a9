#include "reproduce_context.h"

#include <iostream>
#include <stdexcept>
#include <utility>

namespace mofb_reproduce {

ReproduceContext::ReproduceContext() : scheduler_(in_process_), writes_outputs_(true) {}

ReproduceContext::ReproduceContext(TaskScheduler& scheduler, bool writes_outputs)
    : scheduler_(scheduler), writes_outputs_(writes_outputs) {}

void ReproduceContext::run_task(const ReproduceOptions& o, const std::string& label,
                                const std::function<double(mofb::Agent&)>& make,
                                const std::function<mofb::Agent()>& stand_in,
                                const std::function<void(const mofb::Agent&, double)>& body) {
  const std::size_t index = next_index_++;
  active_ = true;
  mode_ = scheduler_.begin_task(index, label);
  record_ = TaskRecord{};
  replay_ = nullptr;
  replay_cursor_ = 0;
  struct EndTask {  // the task ends, whichever way
    bool& active;
    ~EndTask() { active = false; }
  } end_task{active_};
  mofb::Agent agent;
  double seconds = 0.0;
  if (mode_ == TaskMode::run) {
    making_agent_ = true;
    seconds = make(agent);
    making_agent_ = false;
    record_.pretrain_seconds = seconds;
  } else {
    agent = stand_in();
    if (mode_ == TaskMode::replay) {
      replay_ = scheduler_.replayed(index);
      if (replay_ == nullptr) throw std::runtime_error("task " + label + " has no record");
      seconds = replay_->pretrain_seconds;
      for (const std::string& line : replay_->agent_log) log(o, line);
    }
  }
  body(agent, seconds);
  if (mode_ == TaskMode::run) scheduler_.end_task(index, label, std::move(record_));
}

Outcome ReproduceContext::next_replayed_outcome() {
  if (mode_ == TaskMode::skip) return Outcome{};
  if (replay_ == nullptr || replay_cursor_ >= replay_->outcomes.size()) {
    throw std::runtime_error("a replayed task asked for more extractions than it recorded");
  }
  return replay_->outcomes[replay_cursor_++];
}

void ReproduceContext::record_outcome(const Outcome& outcome) {
  if (active_ && mode_ == TaskMode::run) record_.outcomes.push_back(outcome);
}

void ReproduceContext::log(const ReproduceOptions& o, const std::string& line) {
  if (active_ && mode_ == TaskMode::run && making_agent_) record_.agent_log.push_back(line);
  if (active_ && mode_ == TaskMode::skip) return;
  if (writes_outputs_ && !o.quiet) std::cerr << line << std::endl;
}

}  // namespace mofb_reproduce
