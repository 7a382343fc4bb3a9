// mofb: the libmofb command-line tool. Built on the public API only (<mofb.hpp> over <mofb.h>).
#include <CLI/CLI.hpp>
#include <mofb.hpp>

#include "commands.h"
#include "parse_and_run.h"

int main(int argc, char** argv) {
  CLI::App app{"mofb - zero-shot multi-objective RL with Forward-Backward agents"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(mofb_version_string()));
  mofb_cli::add_version_command(app);
  mofb_cli::add_envs_command(app);
  mofb_cli::add_front_command(app);
  mofb_cli::add_pretrain_command(app);
  mofb_cli::add_info_command(app);
  const mofb_cli::ExtractContext in_this_process;  // every job runs here; results are written
  mofb_cli::add_extract_command(app, in_this_process);
  mofb_cli::add_moved_commands(app);
  return mofb_cli::parse_and_run(app, argc, argv, "mofb");
}
