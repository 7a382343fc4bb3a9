// The definition behind the opaque mofb_env handle.
#pragma once

#include <memory>
#include <vector>

#include "core/env/environment.h"
#include "mofb.h"

struct mofb_env {
  explicit mofb_env(std::unique_ptr<mofb::core::Environment> environment);

  // Shared with a job that uses this environment in place (one that cannot be cloned), so that
  // destroying the handle first cannot leave the job with a dangling environment.
  std::shared_ptr<mofb::core::Environment> impl;
  // Borrowed C views of the spec's names, valid for the handle's lifetime.
  std::vector<const char*> objective_name_ptrs;
  std::vector<const char*> feature_name_ptrs;
};

namespace mofb::capi {

// Wraps `environment` in a new handle stored in *out.
void publish_env(mofb_env** out, std::unique_ptr<core::Environment> environment);

}  // namespace mofb::capi
