// Deterministic grid worlds with collectable items and terminal cells: the common engine of
// Four-Room (MO-Gymnasium's four-room-v0) and the procedural mazes (core/env/maze.h).
//
// An agent moves on a rows x cols grid with walls, one cell per step (four moves whose order
// each world fixes). A move off the grid or into a wall leaves it in place. Entering a cell
// rewards, on top of the world's constant per-step reward:
//   - an item not yet collected: the item's reward vector, once per episode;
//   - a terminal cell: its reward vector, and the episode terminates.
// Standing still (a blocked move) enters nothing. The observation is [row, col] followed by
// one 0/1 flag per item (collected or not), in item order.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "core/env/environment.h"

namespace mofb::core {

struct GridObject {
  int row = 0, col = 0;
  std::vector<double> reward;  // reward_dim values, each >= 0
  bool terminal = false;       // true: entering ends the episode; false: an item
};

struct GridMap {
  std::string name;  // the environment id
  int rows = 0, cols = 0;
  std::vector<std::uint8_t> walls;  // rows * cols, row-major; 1 = wall
  int start_row = 0, start_col = 0;
  std::vector<GridObject> objects;  // items (collected once) and terminal cells
  std::vector<double> step_reward;  // added on every step, e.g. -1 for a time objective
  std::vector<std::string> objective_names;
  int moves[4][2] = {};         // (row, col) change of actions 0..3
  std::uint32_t max_steps = 0;  // the registered step limit (> 0)
  std::vector<double> hypervolume_reference;
  // The scaled observation divides row and col by these (MO-Gymnasium's float_state style).
  double row_scale = 1.0, col_scale = 1.0;

  std::size_t reward_dim() const { return step_reward.size(); }
  std::size_t cell(int row, int col) const { return static_cast<std::size_t>(row) * cols + col; }
  bool inside(int row, int col) const { return row >= 0 && row < rows && col >= 0 && col < cols; }
  bool is_wall(int row, int col) const { return walls[cell(row, col)] != 0; }
  std::size_t num_items() const;
  void set_moves(const int (&deltas)[4][2]) {
    for (int a = 0; a < 4; ++a) {
      moves[a][0] = deltas[a][0];
      moves[a][1] = deltas[a][1];
    }
  }

  // Checks the invariants above (sizes, start and objects on open cells, distinct object
  // cells, nonnegative object rewards, at most 64 items) and builds the lookup tables.
  // Throws Error(invalid_argument) naming the broken field.
  void finalize();

  // Lookups built by finalize(): the object index on each cell (-1 = none) and each object's
  // item slot (its flag's position in the observation; -1 for a terminal cell).
  std::vector<int> object_at;
  std::vector<int> item_slot;
};

class GridWorld final : public Environment {
 public:
  GridWorld(std::shared_ptr<const GridMap> map, const BuiltinOptions& options);

  std::unique_ptr<Environment> clone() const override;
  bool has_reference_front() const override { return true; }
  // The exact front of the world (core/env/grid_front.h), computed on first use per gamma
  // (Four-Room takes up to 2 s) and kept, shared by clones. Thread-safe.
  PointSet reference_front(double gamma) const override;
  bool deterministic() const override { return true; }
  std::vector<double> hypervolume_reference() const override { return map_->hypervolume_reference; }

  const GridMap& map() const { return *map_; }
  EnvLayout layout() const override;
  bool layout_position(int& row, int& col) const override {
    row = row_;
    col = col_;
    return true;
  }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override;
  StepOutcome do_step(int action, double* obs, double* reward) override;

 private:
  void write_observation(double* obs) const;

  struct FrontCache {
    std::mutex mutex;
    std::map<double, PointSet> fronts;  // by gamma, for this world's step limit
  };

  std::shared_ptr<const GridMap> map_;
  BuiltinOptions options_;
  std::shared_ptr<FrontCache> fronts_;
  int row_ = 0, col_ = 0;
  std::uint64_t collected_ = 0;  // bit i: item slot i collected
};

}  // namespace mofb::core
