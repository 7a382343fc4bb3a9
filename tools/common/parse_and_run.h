// The end of a command-line tool's main (mofb, mofb-reproduce): parses the command line, which
// runs the chosen subcommand from its callback, and turns what it throws into the exit status:
// CLI11's own for a usage error (its message printed by CLI11), 1 with "TOOL: error: MESSAGE"
// on stderr for a library error (with its status name) or any other exception.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace mofb_cli {

int parse_and_run(CLI::App& app, int argc, char** argv, const std::string& tool);

}  // namespace mofb_cli
