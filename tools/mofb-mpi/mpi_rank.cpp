#include "mpi_rank.h"

#include <mpi.h>
#include <unistd.h>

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

}  // namespace mofb_mpi
