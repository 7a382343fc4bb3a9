#include "core/env/grid_front.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <string>

#include "core/env/reference_front.h"
#include "core/pareto/dominance.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

constexpr std::size_t kMaxSolverItems = 20;

// The labels a node has received, pruned whenever they have doubled since the last pruning so
// that memory stays proportional to the non-dominated labels.
struct Inbox {
  PointSet labels;
  std::size_t pruned_size;

  void add(const double* label) {
    labels.push_back(label);
    if (labels.size() > 2 * pruned_size + 1024) {
      labels = nondominated_sorted(labels);
      pruned_size = labels.size();
    }
  }
};

struct Event {
  int object;  // index into map.objects
  int steps;   // shortest walk to it
};

// Shortest walks from `from` to every event reachable without passing through another one:
// uncollected items and terminal cells absorb, walls block.
std::vector<Event> next_events(const GridMap& map, std::size_t from, std::uint64_t collected,
                               std::uint32_t max_steps, std::vector<int>& distance) {
  std::fill(distance.begin(), distance.end(), -1);
  std::deque<std::size_t> queue{from};
  distance[from] = 0;
  std::vector<Event> events;
  while (!queue.empty()) {
    const std::size_t cell = queue.front();
    queue.pop_front();
    const int row = static_cast<int>(cell / map.cols), col = static_cast<int>(cell % map.cols);
    if (distance[cell] >= static_cast<int>(max_steps)) continue;
    for (const auto& move : map.moves) {
      const int r = row + move[0], c = col + move[1];
      if (!map.inside(r, c) || map.is_wall(r, c)) continue;
      const std::size_t next = map.cell(r, c);
      if (distance[next] >= 0) continue;
      distance[next] = distance[cell] + 1;
      const int object = map.object_at[next];
      const bool absorbs = object >= 0 && (map.objects[object].terminal ||
                                           ((collected >> map.item_slot[object]) & 1U) == 0);
      if (absorbs) {
        events.push_back({object, distance[next]});
      } else {
        queue.push_back(next);
      }
    }
  }
  return events;
}

// The worlds the solver is exact for: per-step rewards <= 0 (zero when the world has items) and
// at most kMaxSolverItems items.
void check_solvable(const GridMap& map) {
  const std::size_t items = map.num_items();
  const bool step_free = std::all_of(map.step_reward.begin(), map.step_reward.end(),
                                     [](double r) { return r == 0.0; });
  const bool step_cost = std::all_of(map.step_reward.begin(), map.step_reward.end(),
                                     [](double r) { return r <= 0.0; });
  require(step_cost, ErrorKind::not_supported,
          "grid '" + map.name + "': the exact front needs per-step rewards <= 0");
  require(items == 0 || step_free, ErrorKind::not_supported,
          "grid '" + map.name +
              "': the exact front of a world with items needs a zero per-step reward");
  require(items <= kMaxSolverItems, ErrorKind::not_supported,
          "grid '" + map.name + "': the exact front supports at most " +
              std::to_string(kMaxSolverItems) + " items, the world has " + std::to_string(items));
}

// The label-setting search behind exact_grid_front. Labels are rows [return..., -time], so that
// label dominance is plain dominance. layers_[k] holds the nodes with k items collected, keyed
// by (cell, collected); std::map keeps the processing order, and so the output, deterministic.
class GridFrontSolver {
 public:
  GridFrontSolver(const GridMap& map, double gamma, std::uint32_t horizon)
      : map_(map),
        gamma_(gamma),
        horizon_(horizon),
        dim_(map.reward_dim()),
        layers_(map.num_items() + 1),
        finals_(dim_),
        distance_(map.walls.size()),
        row_(dim_ + 1) {
    Inbox root{PointSet(dim_ + 1), 0};
    root.labels.values.assign(dim_ + 1, 0.0);
    layers_[0].emplace(NodeKey{map.cell(map.start_row, map.start_col), 0}, std::move(root));
  }

  PointSet solve() {
    for (std::size_t k = 0; k < layers_.size(); ++k) {
      for (auto& [key, inbox] : layers_[k]) expand(k, key, inbox);
      layers_[k].clear();
      if (finals_.size() > 2 * finals_pruned_ + 4096) {
        finals_ = nondominated_sorted(finals_);
        finals_pruned_ = finals_.size();
      }
    }
    return nondominated_sorted(finals_);
  }

 private:
  using NodeKey = std::pair<std::size_t, std::uint64_t>;

  // gamma^t and gamma^t + ... + gamma^(u-1) in closed form, so that a huge step limit costs
  // nothing (no table of horizon entries).
  double power(std::uint32_t t) const { return std::pow(gamma_, static_cast<double>(t)); }
  double steps_between(std::uint32_t t, std::uint32_t u) const {
    return gamma_ == 1.0 ? static_cast<double>(u - t) : (power(t) - power(u)) / (1.0 - gamma_);
  }

  // Every non-dominated label of the node (cell, collected) in layer k, ended here or carried
  // on to each event reachable from the cell.
  void expand(std::size_t k, const NodeKey& key, Inbox& inbox) {
    const PointSet labels = nondominated_sorted(inbox.labels);
    inbox.labels = PointSet(dim_ + 1);  // release the memory
    const std::vector<Event> events = next_events(map_, key.first, key.second, horizon_, distance_);
    for (std::size_t l = 0; l < labels.size(); ++l) {
      const double* label = labels.point(l);
      const auto t = static_cast<std::uint32_t>(-label[dim_]);
      // Ending here: walk without events until the step limit.
      for (std::size_t j = 0; j < dim_; ++j) {
        row_[j] = label[j] + map_.step_reward[j] * steps_between(t, horizon_);
      }
      finals_.push_back(row_.data());
      for (const Event& event : events) reach(k, key, label, t, event);
    }
  }

  // The label, at time t, walking to `event`: a final return at a terminal object, else a new
  // label of the node in layer k + 1 with the item collected.
  void reach(std::size_t k, const NodeKey& key, const double* label, std::uint32_t t,
             const Event& event) {
    const std::uint32_t arrival = t + static_cast<std::uint32_t>(event.steps);
    if (arrival > horizon_) return;
    const GridObject& object = map_.objects[event.object];
    for (std::size_t j = 0; j < dim_; ++j) {
      row_[j] = label[j] + map_.step_reward[j] * steps_between(t, arrival) +
                power(arrival - 1) * object.reward[j];
    }
    if (object.terminal) {
      finals_.push_back(row_.data());
      return;
    }
    row_[dim_] = -static_cast<double>(arrival);
    const std::uint64_t collected = key.second | (std::uint64_t{1} << map_.item_slot[event.object]);
    auto [it, inserted] = layers_[k + 1].try_emplace(
        NodeKey{map_.cell(object.row, object.col), collected}, Inbox{PointSet(dim_ + 1), 0});
    it->second.add(row_.data());
  }

  const GridMap& map_;
  const double gamma_;
  const std::uint32_t horizon_;
  const std::size_t dim_;
  std::vector<std::map<NodeKey, Inbox>> layers_;
  PointSet finals_;
  std::size_t finals_pruned_ = 0;
  std::vector<int> distance_;
  std::vector<double> row_;
};

}  // namespace

PointSet exact_grid_front(const GridMap& map, double gamma, std::uint32_t horizon) {
  check_discount(gamma);
  require(horizon >= 1, ErrorKind::invalid_argument, "horizon must be >= 1");
  check_solvable(map);
  return GridFrontSolver(map, gamma, horizon).solve();
}

}  // namespace mofb::core
