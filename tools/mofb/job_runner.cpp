#include "job_runner.h"

#include <utility>

namespace mofb_cli {
namespace {

JobRunner& runner() {
  static JobRunner current = [](mofb::Job& job, const mofb::JobProgressFn& progress) {
    job.run(progress);
  };
  return current;
}

bool& writer() {
  static bool writes = true;
  return writes;
}

}  // namespace

void set_job_runner(JobRunner replacement) { runner() = std::move(replacement); }
void run_extraction(mofb::Job& job, const mofb::JobProgressFn& progress) {
  runner()(job, progress);
}
void set_writes_outputs(bool writes) { writer() = writes; }
bool writes_outputs() { return writer(); }

}  // namespace mofb_cli
