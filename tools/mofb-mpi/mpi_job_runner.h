// Runs the CLI's extraction jobs over the ranks of MPI_COMM_WORLD: every rank builds the same
// job (the same command line), plans its first estimation stage, rolls out its shard, and
// the shards' returns are exchanged (MPI_Allgatherv) and imported on every rank, so that each
// rank's run gives the results one process gives alone (docs/scaling.md).
#pragma once

#include <mofb.hpp>

#include "mpi_rank.h"

namespace mofb_mpi {

// A mofb_cli::JobRunner once bound to `rank` (tools/mofb-mpi/main.cpp).
void run_job_on_all_ranks(const Rank& rank, mofb::Job& job, const mofb::JobProgressFn& progress);

}  // namespace mofb_mpi
