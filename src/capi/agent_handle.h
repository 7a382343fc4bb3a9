// The definition behind the opaque mofb_agent handle.
#pragma once

#include <memory>

#include "capi/guard.h"
#include "core/actor/actor_agent.h"
#include "core/fb/fb_agent.h"
#include "mofb.h"

struct mofb_agent {
  // Exactly one is set: a discrete agent, or a continuous one (an actor). Shared with the
  // extraction jobs that borrow the agent (mofb_job::agent), so that destroying the handle
  // first cannot leave a job with a dangling agent. Anything that changes the agent refuses
  // while a job holds it (agent_api.cpp, mutable_agent).
  std::shared_ptr<mofb::core::FbAgent> impl;
  std::shared_ptr<mofb::core::ActorFbAgent> actor;

  bool continuous() const { return actor != nullptr; }
  // Extraction jobs holding the agent.
  long borrowers() const { return (continuous() ? actor.use_count() : impl.use_count()) - 1; }
};

namespace mofb::capi {

// The discrete agent behind `agent` (MOFB_EINVAL for NULL, or for a continuous agent, naming
// `instead`: the function that serves continuous agents).
const mofb::core::FbAgent& discrete_agent(const mofb_agent* agent, const char* instead);
// The continuous agent (MOFB_EINVAL for NULL or a discrete agent, naming `instead`).
const mofb::core::ActorFbAgent& continuous_agent(const mofb_agent* agent, const char* instead);

// The agent for a call that changes it: MOFB_EINVAL for NULL, MOFB_ESTATE while extraction
// jobs borrow it (agent_api.cpp says why).
mofb_agent& mutable_agent(mofb_agent* agent);
// mutable_agent's discrete agent (MOFB_EINVAL for a continuous one, naming `instead`).
mofb::core::FbAgent& mutable_discrete(mofb_agent* agent, const char* instead);

// Calls f with the agent of either kind (FbAgent or ActorFbAgent), for what both do alike;
// MOFB_EINVAL for NULL.
template <class Function>
void visit_agent(const mofb_agent* agent, Function&& f) {
  if (agent == nullptr) fail(MOFB_EINVAL, "agent is NULL");
  if (agent->continuous()) {
    f(static_cast<const mofb::core::ActorFbAgent&>(*agent->actor));
  } else {
    f(static_cast<const mofb::core::FbAgent&>(*agent->impl));
  }
}

}  // namespace mofb::capi
