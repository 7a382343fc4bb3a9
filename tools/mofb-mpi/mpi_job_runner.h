// Runs the CLI's extraction jobs over the ranks of MPI_COMM_WORLD: every rank builds the same
// job (the same command line), plans its first estimation stage, rolls out its shard, and
// the shards' returns are exchanged (MPI_Allgatherv) and imported on every rank, so that each
// rank's run gives the results one process gives alone (docs/scaling.md).
#pragma once

#include <string>

#include <mofb.hpp>

namespace mofb_mpi {

void run_job_on_all_ranks(mofb::Job& job, const mofb::JobProgressFn& progress);

}  // namespace mofb_mpi
