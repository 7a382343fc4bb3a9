// The definition behind the opaque mofb_agent handle.
#pragma once

#include <memory>

#include "core/fb/fb_agent.h"
#include "mofb.h"

struct mofb_agent {
  std::unique_ptr<mofb::core::FbAgent> impl;
};
