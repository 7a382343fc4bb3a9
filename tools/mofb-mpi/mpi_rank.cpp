#include "mpi_rank.h"

#include <mpi.h>
#include <unistd.h>

#include <cstdlib>

namespace mofb_mpi {

Rank::Rank() {
  MPI_Comm_rank(MPI_COMM_WORLD, &world_rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &world_size_);
  const int copy = dup(fileno(stderr));
  if (copy >= 0) {
    std::FILE* file = fdopen(copy, "w");
    if (file != nullptr) log_ = file;
  }
}

void Rank::fail(const std::string& message) const {
  std::fprintf(log_, "mofb-mpi: rank %d of %d: %s\n", world_rank_, world_size_, message.c_str());
  std::fflush(log_);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();  // MPI_Abort does not return
}

}  // namespace mofb_mpi
