// How the CLI's commands run an extraction job and write their results: in this process (the
// mofb tool), or with the job's first estimation stage sharded over MPI ranks (mofb-mpi,
// tools/mofb-mpi), where only rank 0 writes files and prints.
#pragma once

#include <functional>

#include <mofb.hpp>

namespace mofb_cli {

using JobRunner = std::function<void(mofb::Job& job, const mofb::JobProgressFn& progress)>;

// Replaces how run_extraction() runs a job (the default: job.run(progress)).
void set_job_runner(JobRunner runner);
void run_extraction(mofb::Job& job, const mofb::JobProgressFn& progress);

// Whether this process writes result files and tables (false on MPI ranks other than 0).
void set_writes_outputs(bool writes);
bool writes_outputs();

}  // namespace mofb_cli
