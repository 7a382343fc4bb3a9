// How `extract` runs its jobs and whether it writes their results: in this process, writing
// (the mofb tool), or with each job's first estimation stage sharded over MPI ranks, where only
// rank 0 writes files and prints (mofb-mpi, tools/mofb-mpi). The caller owns the context and
// hands it to add_extract_command; nothing about it is process-wide.
#pragma once

#include <functional>

#include <mofb.hpp>

namespace mofb_cli {

using JobRunner = std::function<void(mofb::Job& job, const mofb::JobProgressFn& progress)>;

struct ExtractContext {
  JobRunner run_job = [](mofb::Job& job, const mofb::JobProgressFn& progress) {
    job.run(progress);
  };
  // False on MPI ranks other than 0: they run every job but write no file and print no table.
  bool writes_outputs = true;
};

}  // namespace mofb_cli
