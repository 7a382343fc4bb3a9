#include "core/fb/exploration_paths.h"

#include <algorithm>
#include <cmath>

namespace mofb::core {

std::size_t ExplorationPaths::find_or_add(const double* obs, bool& added) {
  std::string key(reinterpret_cast<const char*>(obs), obs_dim_ * sizeof(double));
  added = false;
  const auto found = index_.find(key);
  if (found != index_.end()) return found->second;
  if (nodes_.size() >= kMaxNodes) return kNone;
  index_.emplace(std::move(key), nodes_.size());
  nodes_.emplace_back();
  added = true;
  return nodes_.size() - 1;
}

std::size_t ExplorationPaths::depth(std::size_t node) const {
  std::size_t steps = 0;
  for (; nodes_[node].parent != kNone; node = nodes_[node].parent) ++steps;
  return steps;
}

bool ExplorationPaths::descends_from(std::size_t node, std::size_t ancestor) const {
  for (; node != kNone; node = nodes_[node].parent) {
    if (node == ancestor) return true;
  }
  return false;
}

std::size_t ExplorationPaths::root(const double* obs, std::uint64_t seed) {
  bool added = false;
  const std::size_t node = find_or_add(obs, added);
  if (node == kNone) return kNone;
  // A reset is the shortest path there is: the observation becomes (or stays) a root.
  nodes_[node].parent = kNone;
  nodes_[node].action = -1;
  nodes_[node].seed = seed;
  return node;
}

std::size_t ExplorationPaths::step(std::size_t from, int action, const double* obs) {
  bool added = false;
  const std::size_t node = find_or_add(obs, added);
  if (node == kNone) return kNone;
  ++nodes_[node].visits;
  if (from == kNone || from == node) return node;
  // A new observation takes this path; a known one moves to it when it is shorter (and does
  // not pass through the observation itself, which would make a cycle).
  if (added || (nodes_[node].parent != kNone && depth(from) + 1 < depth(node) &&
                !descends_from(from, node))) {
    nodes_[node].parent = from;
    nodes_[node].action = action;
  }
  return node;
}

std::size_t ExplorationPaths::choose(RandomStream& stream) const {
  double total = 0;
  for (const Node& n : nodes_) total += n.visits == 0 ? 0.0 : 1.0 / std::sqrt(n.visits);
  if (total == 0) return kNone;
  double pick = stream.uniform() * total;
  std::size_t last = kNone;
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    if (nodes_[k].visits == 0) continue;
    last = k;
    pick -= 1.0 / std::sqrt(static_cast<double>(nodes_[k].visits));
    if (pick < 0) return k;
  }
  return last;  // rounding left a remainder: the last entered observation
}

std::uint64_t ExplorationPaths::path(std::size_t node, std::vector<int>& actions) const {
  actions.clear();
  for (; nodes_[node].parent != kNone; node = nodes_[node].parent) {
    actions.push_back(nodes_[node].action);
  }
  std::reverse(actions.begin(), actions.end());
  return nodes_[node].seed;
}

}  // namespace mofb::core
