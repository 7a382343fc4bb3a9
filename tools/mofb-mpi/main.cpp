// mofb-mpi: the CLI's extraction and reproduction over MPI ranks, with the options of `mofb
// extract` and `mofb-reproduce discrete`.
// `mpirun -n N mofb-mpi extract ...`: every rank builds the same jobs, rolls out its shard of
// each one's candidates, and the ranks exchange the returns (mpi_job_runner.cpp).
// `mpirun -n N mofb-mpi reproduce discrete ...`: the ranks share the seed x environment tasks
// with dynamic load balancing (mpi_tasks.cpp). Rank 0 alone prints and writes the files, which
// are those `mofb extract` and `mofb-reproduce discrete` write (the timings aside). A rank that
// fails ends the run with a message naming it (MPI_Abort), so that none waits forever.
//
// Each command gets its context explicitly: `extract` an ExtractContext whose job runner shards
// over the ranks and which writes on rank 0; `reproduce discrete` one ReproduceContext per pass
// over the command line, over the ranks' shared task scheduler.
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "extract_context.h"
#include "mpi_job_runner.h"
#include "mpi_rank.h"
#include "mpi_tasks.h"
#include "reproduce_commands.h"
#include "reproduce_context.h"

namespace mofb_mpi {
namespace {

// Ranks other than 0 print nothing: the tables, progress lines and fronts come from rank 0.
void silence_if_not_root(const Rank& rank) {
  if (rank.is_root()) return;
  std::fflush(stdout);
  std::fflush(stderr);
  if (std::freopen("/dev/null", "w", stdout) == nullptr ||
      std::freopen("/dev/null", "w", stderr) == nullptr) {
    rank.fail("cannot silence this rank's output (/dev/null)");
  }
}

// A test of the failure path (tests/mpi): this rank fails as soon as the run starts.
void maybe_inject_failure(const Rank& rank) {
  const char* failing = std::getenv("MOFB_MPI_FAIL_RANK");
  if (failing != nullptr && std::string(failing) == std::to_string(rank.world_rank())) {
    rank.fail("failing on purpose (MOFB_MPI_FAIL_RANK)");
  }
}

// One pass over the command line: parses it and runs its subcommand in the given contexts.
// Returns the exit status.
int run_command_line(int argc, char** argv, const Rank& rank,
                     const mofb_cli::ExtractContext& extract,
                     mofb_reproduce::ReproduceContext& reproduce) {
  CLI::App app{
      "mofb-mpi - mofb extract and mofb-reproduce discrete over MPI ranks (mpirun -n N mofb-mpi "
      "extract ... | mpirun -n N mofb-mpi reproduce discrete ...)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(mofb_version_string()));
  mofb_cli::add_extract_command(app, extract);
  auto* reproduce_commands = app.add_subcommand(
      "reproduce", "The commands of mofb-reproduce whose tasks the ranks share: discrete");
  reproduce_commands->require_subcommand(1);
  mofb_reproduce::add_discrete_command(*reproduce_commands, reproduce);
  try {
    maybe_inject_failure(rank);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Every rank parses the same command line, so every rank stops here alike.
    return rank.is_root() ? app.exit(e) : (e.get_exit_code() != 0 ? 1 : 0);
  } catch (const mofb::Error& e) {
    rank.fail(std::string(e.what()) + " (" + mofb_status_str(e.status()) + ")");
  } catch (const std::exception& e) {
    rank.fail(e.what());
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

int run(int argc, char** argv) {
  const Rank rank;
  silence_if_not_root(rank);
  // extract: every rank runs every job, its rollouts sharded; rank 0 writes.
  const mofb_cli::ExtractContext sharded_extraction{
      [&rank](mofb::Job& job, const mofb::JobProgressFn& progress) {
        run_job_on_all_ranks(rank, job, progress);
      },
      rank.is_root()};
  if (!is_reproduce(argc, argv)) {
    // This pass runs extract (or prints the help); `reproduce` is registered for the help only.
    mofb_reproduce::ReproduceContext not_run;
    return run_command_line(argc, argv, rank, sharded_extraction, not_run);
  }
  // reproduce: a first pass in which the ranks share the tasks (nobody writes the tables),
  // then rank 0 replays them into the tables, files and plots; each pass numbers the tasks
  // from 0 in its own context.
  MpiTaskScheduler scheduler(rank);
  int status = 0;
  {
    mofb_reproduce::ReproduceContext shared_tasks(scheduler, /*writes_outputs=*/false);
    status = run_command_line(argc, argv, rank, sharded_extraction, shared_tasks);
  }
  scheduler.gather_records();
  if (rank.is_root() && status == 0) {
    mofb_reproduce::ReproduceContext replay(scheduler, /*writes_outputs=*/true);
    status = run_command_line(argc, argv, rank, sharded_extraction, replay);
  }
  return status;
}

}  // namespace
}  // namespace mofb_mpi

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const int status = mofb_mpi::run(argc, argv);  // every MPI object is gone before MPI_Finalize
  MPI_Finalize();
  return status;
}
