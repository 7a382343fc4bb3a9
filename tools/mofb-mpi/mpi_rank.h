// This process's place in MPI_COMM_WORLD, and the stderr kept for its failure messages when
// ranks other than 0 are silenced.
#pragma once

#include <cstdio>
#include <string>

namespace mofb_mpi {

int world_rank();
int world_size();
// A copy of the process's original stderr (taken before it is silenced).
std::FILE* saved_stderr();
void save_stderr();

// Ends the whole run from one rank: "mofb-mpi: rank R of N: <message>" on the rank's saved
// stderr, then MPI_Abort, so that no other rank waits forever in a collective.
[[noreturn]] void fail_on_this_rank(const std::string& message);

}  // namespace mofb_mpi
