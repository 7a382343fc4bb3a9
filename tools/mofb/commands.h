// The mofb tool's subcommands. Each add_* function registers one subcommand and its options on
// the application; the subcommand runs from its callback. The research harness (the paper's
// protocol, the budget curve, the harder and the continuous benchmarks) is another tool,
// mofb-reproduce (tools/mofb-reproduce).
#pragma once

#include <CLI/CLI.hpp>

#include "extract_context.h"

namespace mofb_cli {

void add_version_command(CLI::App& app);
void add_envs_command(CLI::App& app);
void add_front_command(CLI::App& app);
void add_pretrain_command(CLI::App& app);
void add_info_command(CLI::App& app);
// `context` says how jobs run and whether results are written; it must outlive app.parse().
void add_extract_command(CLI::App& app, const ExtractContext& context);
// Hidden `reproduce` and `reproduce-continuous`: they exit 2, naming the mofb-reproduce command
// that replaced each, so that an old script fails clearly (commands_moved.cpp).
void add_moved_commands(CLI::App& app);

}  // namespace mofb_cli
