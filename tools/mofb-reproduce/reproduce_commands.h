// The subcommands of mofb-reproduce: `discrete` (the seed paper's DST and Fruit Tree protocol,
// its budget curve and the harder benchmarks, discrete_command.cpp) and `continuous` (the
// MO-MuJoCo protocol of morl-baselines, continuous.cpp). Each add_* function registers one
// subcommand and its options; the subcommand runs from its callback.
#pragma once

#include <CLI/CLI.hpp>

#include "reproduce_context.h"

namespace mofb_reproduce {

// `context` runs the command's tasks and says whether this process writes the results (one
// process: ReproduceContext(); mofb-mpi: one per pass). It must outlive app.parse().
void add_discrete_command(CLI::App& app, ReproduceContext& context);
// One process always: the continuous protocol has no tasks to share.
void add_continuous_command(CLI::App& app);

}  // namespace mofb_reproduce
