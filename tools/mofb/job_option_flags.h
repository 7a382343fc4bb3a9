// The command line's flags for the fields of mofb_job_options: the one table of `mofb extract`'s
// job options (src/README.md, "How to add a job option"). Each entry binds a flag to a field, so
// that a selection protocol's presets can be laid under the options given explicitly.
#pragma once

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>
#include <mofb.hpp>

namespace mofb_cli {

class JobOptionFlags {
 public:
  // Adds every flag to `cmd`, each bound to its field of `parsed` (which must outlive the
  // parse), with `parsed`'s values as the defaults shown by --help.
  JobOptionFlags(CLI::App& cmd, mofb_job_options& parsed);
  // `base` (the defaults, or a protocol's presets over them) with every field whose flag was
  // given on the command line taken from `parsed`.
  mofb_job_options given_over(mofb_job_options base, const mofb_job_options& parsed) const;

 private:
  struct Given {
    const CLI::Option* option;
    std::function<void(mofb_job_options& to, const mofb_job_options& from)> copy;
  };
  std::vector<Given> given_;

  template <typename Field>
  void add(CLI::App& cmd, mofb_job_options& parsed, const char* flag,
           Field mofb_job_options::*field, const char* help, bool show_default = true);
};

}  // namespace mofb_cli
