// This process's place in MPI_COMM_WORLD and where its failure messages go: a copy of the
// process's original stderr, taken before ranks other than 0 are silenced. main makes one after
// MPI_Init and hands it to what reports per rank (the job runner, the task scheduler).
#pragma once

#include <cstdio>
#include <string>

namespace mofb_mpi {

class Rank {
 public:
  Rank();  // after MPI_Init
  int world_rank() const { return world_rank_; }
  int world_size() const { return world_size_; }
  bool is_root() const { return world_rank_ == 0; }
  // The process's original stderr, which silencing the rank leaves open.
  std::FILE* log() const { return log_; }

  // Ends the whole run from this rank: "mofb-mpi: rank R of N: <message>" on log(), then
  // MPI_Abort, so that no other rank waits forever in a collective.
  [[noreturn]] void fail(const std::string& message) const;

 private:
  int world_rank_ = 0;
  int world_size_ = 1;
  std::FILE* log_ = stderr;
};

}  // namespace mofb_mpi
