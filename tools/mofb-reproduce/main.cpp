// mofb-reproduce: libmofb's research harness, the experiments behind docs/RESULTS.md, each
// against the untrained-network control. `mofb-reproduce discrete` runs the seed paper's DST and
// Fruit Tree protocol (--budget-curve: the candidate-budget curve; --harder: Four-Room, the
// MO-Gymnasium ports and the maze ladder); `mofb-reproduce continuous` the MO-MuJoCo protocol of
// morl-baselines. Built on the public API only (<mofb.hpp> over <mofb.h>), as the mofb tool is;
// mofb-mpi runs `discrete` over MPI ranks (tools/mofb-mpi).
#include <CLI/CLI.hpp>
#include <mofb.hpp>

#include "parse_and_run.h"
#include "reproduce_commands.h"
#include "reproduce_context.h"

int main(int argc, char** argv) {
  CLI::App app{
      "mofb-reproduce - the experiments of libmofb's results (docs/RESULTS.md), pretrained "
      "against the untrained control"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(mofb_version_string()));
  mofb_reproduce::ReproduceContext in_this_process;  // every task runs here; results are written
  mofb_reproduce::add_discrete_command(app, in_this_process);
  mofb_reproduce::add_continuous_command(app);
  return mofb_cli::parse_and_run(app, argc, argv, "mofb-reproduce");
}
