// Helpers shared by the command-line tools (mofb, mofb-reproduce, mofb-mpi): hyperparameter
// assignments, enum names as options, tables, files, progress.
#pragma once

#include <string>
#include <vector>

#include <mofb.hpp>

namespace mofb_cli {

// The library's C++ layer: handles that own their C handle, calls that throw mofb::Error.
using mofb::Agent;
using mofb::check;
using mofb::Env;
using mofb::Job;

// Applies --set assignments "name=value" with mofb_agent_set_param. Throws std::runtime_error
// on a malformed assignment and mofb::Error on an unknown name or a value out of range.
void set_agent_params(Agent& agent, const std::vector<std::string>& assignments);

// True if every assignment's parameter already has that value in `agent` (a checkpoint that
// was trained with them).
bool agent_params_match(const Agent& agent, const std::vector<std::string>& assignments);

// The value of an option's name among the library's names of `kind` (mofb_enum_value: the
// CLI spells no name of its own); std::runtime_error naming the option and listing the names.
int32_t enum_option(mofb_enum_kind kind, const std::string& name, const char* option);
// The library's names of `kind`, comma-separated, for help texts and errors.
std::string joined_names(mofb_enum_kind kind);
// The mofb_candidate_strategy of a --strategy name.
int32_t strategy_from(const std::string& name);

// Formats a number compactly for a table (shortest round-trip up to 10 significant digits).
std::string format_number(double value);

// Writes `text` to `path` through a temporary file in the same directory and a rename, so a
// crash mid-write leaves the previous file intact. Throws std::runtime_error naming the path.
void write_text_file_atomically(const std::string& path, const std::string& text);

// Live progress on stderr. On a terminal each call redraws the line in place ("\r") and
// end_progress() moves past it. In a log file or a pipe, where "\r" would pile every redraw into
// one line, only milestones are written, one per line, and end_progress() writes nothing.
void progress_line(const char* text, bool milestone);
void end_progress();

// Prints rows as an aligned text table with a header line.
void print_table(const std::vector<std::string>& header,
                 const std::vector<std::vector<std::string>>& rows);

}  // namespace mofb_cli
