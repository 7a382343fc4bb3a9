// The definition behind the opaque mofb_job handle.
#pragma once

#include <memory>
#include <string>

#include "core/extract/job.h"
#include "mofb.h"

struct mofb_job {
  // What the core job refers to, kept alive for as long as it exists: the agent always, the
  // environment when the job uses the caller's in place. Declared before impl, so destroyed
  // after it.
  std::shared_ptr<const void> agent;  // an FbAgent or an ActorFbAgent
  std::shared_ptr<mofb::core::Environment> env_in_place;
  std::unique_ptr<mofb::core::ExtractionJob> impl;
  // The C utility callback, kept so that set_utility_fn can be validated and rebound.
  mofb_utility_fn utility_fn = nullptr;
  void* utility_user_data = nullptr;
  // mofb_job_error()'s storage: a copy of the core job's message, refreshed on each call so
  // the pointer stays valid while the job is not run again.
  mutable std::string error_text;
};
