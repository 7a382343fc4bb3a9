// Trained agents that several tests share, trained once per build instead of once per test.
// ctest runs each discovered GoogleTest test in a process of its own, so an agent held in a
// function-local static was trained again by every test that used it (under AddressSanitizer,
// most of each such test's time). The first process trains the agent and saves it, atomically,
// in MOFB_TEST_AGENT_DIR (<build>/tests/cpp/agents); the others load it. Training is
// deterministic and a checkpoint holds all that extraction reads (the networks, the
// configuration, the transitions: all of them below kCheckpointTransitions), so the loaded agent
// acts as the trained one; CachedAgent.ExtractsAsTheAgentItWasSavedFrom checks that. Every
// relink of the test binary empties the directory (tests/cpp/CMakeLists.txt), so a changed core
// never meets an agent that the previous one trained.
#pragma once

#include <exception>
#include <memory>
#include <string>

#include "core/fb/checkpoint.h"

namespace mofb::core {

template <typename Train>
std::unique_ptr<FbAgent> cached_agent(const std::string& name, Train train) {
#ifdef MOFB_TEST_AGENT_DIR
  const std::string path = std::string(MOFB_TEST_AGENT_DIR) + "/" + name + ".mofb";
  try {
    return load_agent(path);
  } catch (const std::exception&) {
    // Not saved yet (or the directory is gone): train it, and save it for the next test.
  }
  std::unique_ptr<FbAgent> agent = train();
  try {
    save_agent(path, *agent, "tests");
  } catch (const std::exception&) {
    // Another test may be saving the same agent; the next one loads whichever file won.
  }
  return agent;
#else
  (void)name;
  return train();
#endif
}

}  // namespace mofb::core
