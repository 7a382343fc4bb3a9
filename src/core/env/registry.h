// The built-in environments by id, with MO-Gymnasium's ids as aliases.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/env/environment.h"

namespace mofb::core {

struct BuiltinInfo {
  const char* id;           // canonical id, e.g. "dst-convex"
  const char* alias;        // MO-Gymnasium id, or nullptr
  const char* description;  // one line
  bool continuous_actions = false;
};

// The built-in environments, in a fixed order: those with discrete actions first, then those
// with continuous actions (new ones of each kind are appended to their part).
const std::vector<BuiltinInfo>& builtin_environments();

// How many of builtin_environments() have discrete actions (they come first).
std::size_t discrete_builtin_count();

// The canonical id for an id or alias, or nullptr if unknown.
const char* canonical_builtin_id(const std::string& id_or_alias);

// Creates a built-in environment, or a procedural maze for a "maze-..." id (core/env/maze.h);
// throws Error(not_found) for an unknown id and the maze parser's errors for a bad maze id.
std::unique_ptr<Environment> make_builtin(const std::string& id_or_alias,
                                          const BuiltinOptions& options);

}  // namespace mofb::core
