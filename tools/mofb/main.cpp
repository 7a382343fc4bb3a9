// mofb: the libmofb command-line tool. Built on the public API only (<mofb.hpp> over <mofb.h>).
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "output.h"

int main(int argc, char** argv) {
  CLI::App app{"mofb - zero-shot multi-objective RL with Forward-Backward agents"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(mofb_version_string()));
  mofb_cli::add_version_command(app);
  mofb_cli::add_envs_command(app);
  mofb_cli::add_front_command(app);
  mofb_cli::add_pretrain_command(app);
  mofb_cli::add_info_command(app);
  mofb_cli::add_extract_command(app);
  mofb_cli::add_reproduce_command(app);
  mofb_cli::add_reproduce_continuous_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const mofb::Error& e) {
    std::cerr << "mofb: error: " << e.what() << " (" << mofb_status_str(e.status()) << ")\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "mofb: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
