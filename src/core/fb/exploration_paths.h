// Go-Explore restarts ("First return, then explore", Ecoffet et al.) for deterministic
// environments: for every distinct observation collection has entered, the shortest action
// path from a reset found so far, and the choice of a rarely entered one to return to. The
// agent replays the path (real environment steps, stored and counted like any other), then
// explores from there (FbHyperparameters::restart_ratio, docs/fb-training.md, "Collection").
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/util/random.h"

namespace mofb::core {

class ExplorationPaths {
 public:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  // At most this many observations are tracked (continuous spaces make every one distinct);
  // past it, new observations get no node and the steps after them none either.
  static constexpr std::size_t kMaxNodes = std::size_t{1} << 18;

  ExplorationPaths() = default;
  explicit ExplorationPaths(std::size_t obs_dim) : obs_dim_(obs_dim) {}

  std::size_t size() const { return nodes_.size(); }
  // The node of an episode's first observation, after a reset with `seed` (a root: its path
  // is that reset alone).
  std::size_t root(const double* obs, std::uint64_t seed);
  // The node of `obs`, entered from node `from` (kNone: untracked) by `action`: created at
  // first sight, moved onto this path if it is shorter than the one known. Counts the visit.
  std::size_t step(std::size_t from, int action, const double* obs);
  // A node to return to, drawn with weight 1 / sqrt(visits) over the entered observations
  // (rarely entered ones most), or kNone if there is none.
  std::size_t choose(RandomStream& stream) const;
  // The reset seed and the actions after it that lead to `node`.
  std::uint64_t path(std::size_t node, std::vector<int>& actions) const;
  std::uint64_t visits(std::size_t node) const { return nodes_[node].visits; }

 private:
  struct Node {
    std::size_t parent = kNone;  // kNone for a root
    int action = -1;             // the action from the parent
    std::uint64_t seed = 0;      // a root's reset seed
    std::uint64_t visits = 0;    // steps that entered it
  };
  std::size_t find_or_add(const double* obs, bool& added);
  std::size_t depth(std::size_t node) const;
  bool descends_from(std::size_t node, std::size_t ancestor) const;

  std::size_t obs_dim_ = 0;
  std::vector<Node> nodes_;
  std::unordered_map<std::string, std::size_t> index_;
};

}  // namespace mofb::core
