// The CLI's subcommands. Each add_* function registers one subcommand and its options on the
// application; the subcommand runs from its callback.
#pragma once

#include <CLI/CLI.hpp>

namespace mofb_cli {

void add_version_command(CLI::App& app);
void add_envs_command(CLI::App& app);
void add_front_command(CLI::App& app);
void add_pretrain_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_extract_command(CLI::App& app);
void add_reproduce_command(CLI::App& app);
// `mofb reproduce-continuous` (reproduce_continuous.cpp): the MO-MuJoCo protocol.
void add_reproduce_continuous_command(CLI::App& app);

}  // namespace mofb_cli
