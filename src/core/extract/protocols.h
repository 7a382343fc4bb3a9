// Selection protocols: presets of the options a published protocol fixes, kept here once so
// that the C API (mofb_job_options_apply_protocol), the command-line tool and the Python
// package apply the same values (docs/extraction.md, "The paper's protocol").
#pragma once

#include "core/extract/job_config.h"

namespace mofb::core {

// The values are those of the C API's mofb_job_protocol.
enum class SelectionProtocol {
  whole_pool,  // every weight chooses from every candidate, one estimation and one evaluation
               // episode (the defaults)
  paper        // the seed paper's: per weight a seeded random subset of 96 candidates, 3
               // estimation episodes per candidate, 20 evaluation episodes per selection
};

// Sets the options `protocol` fixes (subset_size, episodes_per_candidate, eval_episodes) and
// leaves every other. Episodes only matter on a stochastic environment (a deterministic one
// needs one), and the protocol's utility, linear, is a preference (the default).
void apply_protocol(ExtractionConfig& config, SelectionProtocol protocol);

}  // namespace mofb::core
