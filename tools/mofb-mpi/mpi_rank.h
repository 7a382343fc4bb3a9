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

}  // namespace mofb_mpi
