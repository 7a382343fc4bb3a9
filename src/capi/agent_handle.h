// The definition behind the opaque mofb_agent handle.
#pragma once

#include <memory>

#include "core/fb/fb_agent.h"
#include "mofb.h"

struct mofb_agent {
  // Shared with the extraction jobs that borrow the agent (mofb_job::agent), so that destroying
  // the handle first cannot leave a job with a dangling agent. Anything that changes the agent
  // refuses while a job holds it (agent_api.cpp, mutable_agent).
  std::shared_ptr<mofb::core::FbAgent> impl;
};
