// Helpers shared by the CLI's commands: C API error handling and table output.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <mofb.h>

namespace mofb_cli {

// A failed libmofb call, carrying the library's message.
class ApiError : public std::runtime_error {
 public:
  ApiError(mofb_status status, const std::string& message)
      : std::runtime_error(message), status(status) {}
  mofb_status status;
};

// Throws ApiError with mofb_last_error() unless status is MOFB_OK.
void check(mofb_status status);

// Owns a mofb_env handle.
class Env {
 public:
  explicit Env(const std::string& id);
  ~Env() { mofb_env_destroy(env_); }
  Env(const Env&) = delete;
  Env& operator=(const Env&) = delete;
  mofb_env* get() const { return env_; }
  mofb_env_spec spec() const;
  std::vector<std::string> objective_names() const;

 private:
  mofb_env* env_ = nullptr;
};

// Owns a mofb_agent handle.
struct Agent {
  Agent() = default;
  ~Agent() { mofb_agent_destroy(handle); }
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;
  mofb_agent* handle = nullptr;
};

// Owns a mofb_job handle.
struct Job {
  Job() = default;
  ~Job() { mofb_job_destroy(handle); }
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;
  mofb_job* handle = nullptr;
};

// Applies --set assignments "name=value" with mofb_agent_set_param. Throws std::runtime_error
// on a malformed assignment and ApiError on an unknown name or a value out of range.
void set_agent_params(mofb_agent* agent, const std::vector<std::string>& assignments);

// True if every assignment's parameter already has that value in `agent` (a checkpoint that
// was trained with them).
bool agent_params_match(mofb_agent* agent, const std::vector<std::string>& assignments);

// Every built-in id, in library order.
std::vector<std::string> builtin_ids();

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
