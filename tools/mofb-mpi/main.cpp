// mofb-mpi: the CLI's extraction over MPI ranks. `mpirun -n N mofb-mpi extract ...` takes the
// options of `mofb extract`; every rank builds the same jobs, rolls out its shard of each one's
// candidates, and the ranks exchange the returns (mpi_job_runner.cpp); rank 0 alone prints and
// writes the files, which are those `mofb extract` writes (the seconds aside). A rank that fails
// ends the run with a message naming it (MPI_Abort), so that none waits forever.
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "job_runner.h"
#include "mpi_job_runner.h"
#include "mpi_rank.h"

namespace mofb_mpi {
namespace {

// Ranks other than 0 print nothing: the tables, progress lines and fronts come from rank 0.
void silence_if_not_root() {
  if (world_rank() == 0) return;
  std::fflush(stdout);
  std::fflush(stderr);
  if (std::freopen("/dev/null", "w", stdout) == nullptr ||
      std::freopen("/dev/null", "w", stderr) == nullptr) {
    fail_on_this_rank("cannot silence this rank's output (/dev/null)");
  }
}

// A test of the failure path (tests/mpi): this rank fails as soon as the run starts.
void maybe_inject_failure() {
  const char* rank = std::getenv("MOFB_MPI_FAIL_RANK");
  if (rank != nullptr && std::string(rank) == std::to_string(world_rank())) {
    fail_on_this_rank("failing on purpose (MOFB_MPI_FAIL_RANK)");
  }
}

}  // namespace

void fail_on_this_rank(const std::string& message) {
  std::fprintf(saved_stderr(), "mofb-mpi: rank %d of %d: %s\n", world_rank(), world_size(),
               message.c_str());
  std::fflush(saved_stderr());
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();  // MPI_Abort does not return
}

}  // namespace mofb_mpi

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  mofb_mpi::save_stderr();
  mofb_mpi::silence_if_not_root();
  mofb_cli::set_writes_outputs(mofb_mpi::world_rank() == 0);
  mofb_cli::set_job_runner(mofb_mpi::run_job_on_all_ranks);
  CLI::App app{"mofb-mpi - mofb extract over MPI ranks (mpirun -n N mofb-mpi extract ...)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(mofb_version_string()));
  mofb_cli::add_extract_command(app);
  int status = 0;
  try {
    mofb_mpi::maybe_inject_failure();
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Every rank parses the same command line, so every rank stops here alike.
    status = mofb_mpi::world_rank() == 0 ? app.exit(e) : (e.get_exit_code() != 0 ? 1 : 0);
  } catch (const mofb::Error& e) {
    mofb_mpi::fail_on_this_rank(std::string(e.what()) + " (" + mofb_status_str(e.status()) + ")");
  } catch (const std::exception& e) {
    mofb_mpi::fail_on_this_rank(e.what());
  }
  MPI_Finalize();
  return status;
}
