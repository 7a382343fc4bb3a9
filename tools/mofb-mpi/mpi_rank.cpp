#include "mpi_rank.h"

#include <mpi.h>
#include <unistd.h>

#include <cstdlib>

namespace mofb_mpi {
namespace {

std::FILE* g_saved_stderr = stderr;

}  // namespace

int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int world_size() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

std::FILE* saved_stderr() { return g_saved_stderr; }

void save_stderr() {
  const int copy = dup(fileno(stderr));
  if (copy >= 0) {
    std::FILE* file = fdopen(copy, "w");
    if (file != nullptr) g_saved_stderr = file;
  }
}

void fail_on_this_rank(const std::string& message) {
  std::fprintf(saved_stderr(), "mofb-mpi: rank %d of %d: %s\n", world_rank(), world_size(),
               message.c_str());
  std::fflush(saved_stderr());
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();  // MPI_Abort does not return
}

}  // namespace mofb_mpi
