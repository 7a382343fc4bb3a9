// The front explorer: an extraction job's last run as one self-contained HTML page (no network)
// to inspect the fronts, revise preferences and pick a policy (docs/explorer.md). The page's
// script and style (web/explorer) are compiled into the library; the job's data are embedded
// as JSON, with every distinct candidate estimate the weights chose from, so that the page
// re-selects for new weights with the library's rule, and the traced episodes of the
// candidates a weight can select (their path on a grid or tree world, their returns over time).
#pragma once

#include <cstddef>
#include <string>

#include "core/extract/job.h"

namespace mofb::core {

struct ExplorerOptions {
  std::string library_version;  // the core does not know its own (the C layer passes it)
  // Distinct candidate estimates the page carries. Beyond it only the non-dominated ones are
  // kept (no linear or automatic Chebyshev utility selects another; the page says so), and
  // beyond it again the page is refused with Error(out_of_range).
  std::size_t max_choices = 50000;
  // Candidates whose first evaluation episode is traced: the job's selections first, then the
  // non-dominated candidates in the page's order.
  std::size_t max_traces = 256;
  // Points of each trace's return curve (its steps down-sampled evenly; paths are kept whole).
  std::size_t max_trace_points = 400;
};

// The page of the job's last successful run (Error bad_state otherwise). Traces candidates on
// a clone of the environment (the job and its caches are unchanged); when it cannot be
// cloned, the page has no traces and says why. `trace_steps` receives the env steps traced.
std::string results_to_html(const ExtractionJob& job, const ExplorerOptions& options,
                            std::uint64_t& trace_steps);

}  // namespace mofb::core
