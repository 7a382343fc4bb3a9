// Summaries and result files of the reproductions: mean and standard deviation, fixed-point
// cells, wall times, output directories, the plotting scripts, and the results' JSON and
// markdown with the front explorer's index.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "reproduce_context.h"
#include "reproduce_options.h"

namespace mofb_reproduce {

// Mean and sample standard deviation (0 and 0 for no value, a standard deviation of 0 for one).
std::pair<double, double> mean_std(const std::vector<double>& v);
std::string fixed(double v, int digits);
double seconds_since(std::chrono::steady_clock::time_point t);
void make_dir(const std::string& path);
bool file_exists(const std::string& path);  // a regular file

// Runs /usr/bin/python3 SCRIPT ARGS (a plotting script found next to the sources or where
// `make install` put it); a missing interpreter or matplotlib only skips the plots.
void run_plot_script(const std::string& script_name, const std::string& args, bool quiet);

// Unless the context writes nothing: writes OUT/STEM.json and OUT/STEM.md atomically, prints
// the table, draws the plots with plot_script (unless o.plots is off), writes the front
// explorer's index and prints the wall time since `start`.
void finish_results(const ReproduceOptions& o, const ReproduceContext& context,
                    const std::string& stem, nlohmann::json& doc, const std::string& markdown,
                    const std::string& plot_script, const std::string& plot_args,
                    const std::string& plot_note, std::chrono::steady_clock::time_point start);

}  // namespace mofb_reproduce
