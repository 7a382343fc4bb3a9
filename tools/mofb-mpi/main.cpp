// mofb-mpi: the CLI's extraction and reproduction over MPI ranks, with the options of `mofb`.
// `mpirun -n N mofb-mpi extract ...`: every rank builds the same jobs, rolls out its shard of
// each one's candidates, and the ranks exchange the returns (mpi_job_runner.cpp).
// `mpirun -n N mofb-mpi reproduce ...`: the ranks share the seed x environment tasks with dynamic
// load balancing (mpi_tasks.cpp). Rank 0 alone prints and writes the files, which are those
// `mofb` writes (the timings aside). A rank that fails ends the run with a message naming it
// (MPI_Abort), so that none waits forever.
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
#include "mpi_tasks.h"
#include "reproduce_tasks.h"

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

// One pass over the command line: parses it and runs its subcommand. Returns the exit status.
int run_command_line(int argc, char** argv) {
  CLI::App app{
      "mofb-mpi - mofb extract and mofb reproduce over MPI ranks (mpirun -n N mofb-mpi "
      "extract|reproduce ...)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(mofb_version_string()));
  mofb_cli::add_extract_command(app);
  mofb_cli::add_reproduce_command(app);
  try {
    maybe_inject_failure();
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Every rank parses the same command line, so every rank stops here alike.
    return world_rank() == 0 ? app.exit(e) : (e.get_exit_code() != 0 ? 1 : 0);
  } catch (const mofb::Error& e) {
    fail_on_this_rank(std::string(e.what()) + " (" + mofb_status_str(e.status()) + ")");
  } catch (const std::exception& e) {
    fail_on_this_rank(e.what());
  }
  return 0;
}

// Whether the subcommand (the first argument that is not an option) is `reproduce`.
bool is_reproduce(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] != '-') return std::string(argv[i]) == "reproduce";
  }
  return false;
}

}  // namespace
}  // namespace mofb_mpi

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  mofb_mpi::save_stderr();
  mofb_mpi::silence_if_not_root();
  const bool root = mofb_mpi::world_rank() == 0;
  int status = 0;
  if (!mofb_mpi::is_reproduce(argc, argv)) {
    // extract: every rank runs every job, its rollouts sharded; rank 0 writes.
    mofb_cli::set_writes_outputs(root);
    mofb_cli::set_job_runner(mofb_mpi::run_job_on_all_ranks);
    status = mofb_mpi::run_command_line(argc, argv);
  } else {
    // reproduce: a first pass in which the ranks share the tasks (nobody writes the tables),
    // then rank 0 replays them into the tables, files and plots.
    mofb_mpi::MpiTaskScheduler scheduler;
    mofb_cli::set_task_scheduler(&scheduler);
    mofb_cli::set_writes_outputs(false);
    status = mofb_mpi::run_command_line(argc, argv);
    scheduler.gather_records();
    if (root && status == 0) {
      mofb_cli::set_task_scheduler(&scheduler);  // the task numbers start again
      mofb_cli::set_writes_outputs(true);
      status = mofb_mpi::run_command_line(argc, argv);
    }
    mofb_cli::set_task_scheduler(nullptr);
  }
  MPI_Finalize();
  return status;
}
