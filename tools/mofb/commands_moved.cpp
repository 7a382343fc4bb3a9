// `mofb reproduce` and `mofb reproduce-continuous` moved to their own tool, mofb-reproduce
// (`mofb-reproduce discrete` and `mofb-reproduce continuous`, the same options). The old names
// stay as hidden commands that accept any arguments (--help included) and fail with exit status
// 2 and the command to run instead, rather than CLI11's "The following arguments were not
// expected".
#include <iostream>
#include <string>

#include "commands.h"

namespace mofb_cli {
namespace {

constexpr int kMovedExitStatus = 2;  // the conventional status of a command-line usage error

void add_moved_command(CLI::App& app, const std::string& old_name, const std::string& new_name) {
  auto* cmd = app.add_subcommand(old_name, "");
  cmd->group("");        // hidden from `mofb --help`
  cmd->set_help_flag();  // `mofb reproduce --help` gets the message too
  cmd->allow_extras();
  cmd->callback([old_name, new_name] {
    std::cerr << "mofb " << old_name << " moved to mofb-reproduce: run `mofb-reproduce " << new_name
              << " ...` (the same options)\n";
    throw CLI::RuntimeError(kMovedExitStatus);  // CLI11's exit status, with no message of its own
  });
}

}  // namespace

void add_moved_commands(CLI::App& app) {
  add_moved_command(app, "reproduce", "discrete");
  add_moved_command(app, "reproduce-continuous", "continuous");
}

}  // namespace mofb_cli
