#include "core/env/grid_world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/env/grid_front.h"
#include "core/util/error.h"

namespace mofb::core {

std::size_t GridMap::num_items() const {
  std::size_t n = 0;
  for (const GridObject& object : objects) n += object.terminal ? 0 : 1;
  return n;
}

void GridMap::finalize() {
  const std::string where = "grid '" + name + "': ";
  require(rows >= 1 && cols >= 1, ErrorKind::invalid_argument,
          where + "rows and cols must be >= 1");
  require(walls.size() == static_cast<std::size_t>(rows) * cols, ErrorKind::invalid_argument,
          where + "walls must hold rows * cols cells");
  require(inside(start_row, start_col) && !is_wall(start_row, start_col),
          ErrorKind::invalid_argument, where + "the start must be an open cell inside the grid");
  require(!step_reward.empty(), ErrorKind::invalid_argument, where + "reward_dim must be >= 1");
  require(objective_names.size() == step_reward.size(), ErrorKind::invalid_argument,
          where + "objective_names must have reward_dim entries");
  require(max_steps >= 1, ErrorKind::invalid_argument, where + "max_steps must be >= 1");
  require(num_items() <= 64, ErrorKind::invalid_argument, where + "at most 64 items are supported");
  object_at.assign(walls.size(), -1);
  item_slot.assign(objects.size(), -1);
  int next_slot = 0;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const GridObject& object = objects[i];
    const std::string which = where + "object " + std::to_string(i) + ": ";
    require(inside(object.row, object.col) && !is_wall(object.row, object.col),
            ErrorKind::invalid_argument, which + "must lie on an open cell inside the grid");
    require(object.row != start_row || object.col != start_col, ErrorKind::invalid_argument,
            which + "must not lie on the start cell");
    require(object.reward.size() == reward_dim(), ErrorKind::invalid_argument,
            which + "its reward must have reward_dim values");
    for (double value : object.reward) {
      require(std::isfinite(value) && value >= 0.0, ErrorKind::invalid_argument,
              which + "rewards must be finite and >= 0");
    }
    int& slot = object_at[cell(object.row, object.col)];
    require(slot < 0, ErrorKind::invalid_argument, which + "shares its cell with another object");
    slot = static_cast<int>(i);
    if (!object.terminal) item_slot[i] = next_slot++;
  }
}

namespace {

EnvSpec grid_spec(const GridMap& map, const BuiltinOptions& options) {
  const bool scaled = options.obs_mode == ObsMode::scaled;
  const std::size_t items = map.num_items();
  EnvSpec spec;
  spec.name = map.name;
  spec.obs_dim = 2 + items;
  spec.num_actions = 4;
  spec.reward_dim = map.reward_dim();
  spec.max_steps = options.max_steps != 0 ? options.max_steps : map.max_steps;
  spec.objective_names = map.objective_names;
  spec.obs_low.assign(spec.obs_dim, 0.0);
  spec.obs_high.assign(spec.obs_dim, 1.0);
  spec.obs_high[0] = scaled ? (map.rows - 1) / map.row_scale : map.rows - 1;
  spec.obs_high[1] = scaled ? (map.cols - 1) / map.col_scale : map.cols - 1;
  // Per-step bounds: the constant step reward plus the largest object reward.
  spec.reward_low = map.step_reward;
  spec.reward_high = map.step_reward;
  for (const GridObject& object : map.objects) {
    for (std::size_t j = 0; j < spec.reward_dim; ++j) {
      spec.reward_high[j] = std::max(spec.reward_high[j], map.step_reward[j] + object.reward[j]);
    }
  }
  return spec;
}

}  // namespace

GridWorld::GridWorld(std::shared_ptr<const GridMap> map, const BuiltinOptions& options)
    : Environment(grid_spec(*map, options)),
      map_(std::move(map)),
      options_(options),
      fronts_(std::make_shared<FrontCache>()) {}

EnvLayout GridWorld::layout() const {
  const GridMap& m = *map_;
  EnvLayout out;
  out.kind = EnvLayout::Kind::grid;
  out.rows = m.rows;
  out.cols = m.cols;
  out.walls = m.walls;
  for (const GridObject& o : m.objects) {
    // The label names the objectives the object rewards, by their first letters.
    std::string label;
    for (std::size_t k = 0; k < o.reward.size(); ++k) {
      if (o.reward[k] != 0 && k < m.objective_names.size() && !m.objective_names[k].empty()) {
        label += m.objective_names[k][0];
      }
    }
    out.marks.push_back({o.row, o.col, label.empty() ? "*" : label, o.terminal});
  }
  return out;
}

std::unique_ptr<Environment> GridWorld::clone() const {
  auto copy = std::make_unique<GridWorld>(map_, options_);
  copy->fronts_ = fronts_;
  return copy;
}

void GridWorld::write_observation(double* obs) const {
  if (options_.obs_mode == ObsMode::scaled) {
    obs[0] = row_ / map_->row_scale;
    obs[1] = col_ / map_->col_scale;
  } else {
    obs[0] = row_;
    obs[1] = col_;
  }
  const std::size_t items = spec().obs_dim - 2;
  for (std::size_t i = 0; i < items; ++i) obs[2 + i] = (collected_ >> i) & 1U ? 1.0 : 0.0;
}

void GridWorld::do_reset(std::uint64_t, double* obs) {
  row_ = map_->start_row;
  col_ = map_->start_col;
  collected_ = 0;
  write_observation(obs);
}

StepOutcome GridWorld::do_step(int action, double* obs, double* reward) {
  const GridMap& map = *map_;
  const std::size_t dim = map.reward_dim();
  for (std::size_t j = 0; j < dim; ++j) reward[j] = map.step_reward[j];
  StepOutcome outcome;
  const int row = row_ + map.moves[action][0];
  const int col = col_ + map.moves[action][1];
  if (map.inside(row, col) && !map.is_wall(row, col)) {
    row_ = row;
    col_ = col;
    const int index = map.object_at[map.cell(row, col)];
    if (index >= 0) {
      const GridObject& object = map.objects[index];
      const int slot = map.item_slot[index];
      const std::uint64_t bit = slot >= 0 ? std::uint64_t{1} << slot : 0;
      if (object.terminal || (collected_ & bit) == 0) {
        for (std::size_t j = 0; j < dim; ++j) reward[j] += object.reward[j];
      }
      collected_ |= bit;
      outcome.terminated = object.terminal;
    }
  }
  write_observation(obs);
  return outcome;
}

PointSet GridWorld::reference_front(double gamma) const {
  const std::lock_guard<std::mutex> lock(fronts_->mutex);
  auto it = fronts_->fronts.find(gamma);
  if (it == fronts_->fronts.end()) {
    it = fronts_->fronts.emplace(gamma, exact_grid_front(*map_, gamma, spec().max_steps)).first;
  }
  return it->second;
}

}  // namespace mofb::core
