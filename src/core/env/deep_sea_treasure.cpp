#include "core/env/deep_sea_treasure.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/env/reference_front.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

// Layouts transcribed from MO-Gymnasium 1.3.2 (DEFAULT_MAP, CONCAVE_MAP, MIRRORED_MAP).
const std::vector<std::string> kLayout11x11 = {
    "...........", "T..........", "#T.........", "##T........", "###TTT.....", "######.....",
    "######.....", "######TT...", "########...", "########T..", "#########T.",
};

const std::vector<std::string> kLayoutMirrored = {
    "....................", "..........T.........", ".........##T........", "........####T.......",
    ".......######TTT....", "....############....", "....############....", "....############TT..",
    "..################..", "..################T.", ".##################T",
};

// Treasure cells of the 11x11 maps in treasure order, with their shortest step counts.
struct Cell {
  int row, col, steps;
};
const Cell kTreasureCells[10] = {{1, 0, 1}, {2, 1, 3},  {3, 2, 5},  {4, 3, 7},  {4, 4, 8},
                                 {4, 5, 9}, {7, 6, 13}, {7, 7, 14}, {9, 8, 17}, {10, 9, 19}};
const double kConvexValues[10] = {0.7, 8.2, 11.5, 14.0, 15.1, 16.1, 19.6, 20.3, 22.4, 23.7};
const double kConcaveValues[10] = {1, 2, 3, 5, 8, 16, 24, 50, 74, 124};

DstMap make_map(DstVariant variant) {
  DstMap map;
  const bool mirrored = variant == DstVariant::mirrored;
  map.layout = mirrored ? kLayoutMirrored : kLayout11x11;
  map.rows = static_cast<int>(map.layout.size());
  map.cols = static_cast<int>(map.layout[0].size());
  map.start_row = 0;
  // The mirrored map's right half is the concave map shifted by 10 columns.
  const int col_offset = mirrored ? 10 : 0;
  map.start_col = col_offset;
  const double* values = variant == DstVariant::convex ? kConvexValues : kConcaveValues;
  for (int i = 0; i < 10; ++i) {
    const Cell& c = kTreasureCells[i];
    map.treasures.push_back({c.row, c.col + col_offset, values[i], c.steps});
  }
  return map;
}

}  // namespace

const DstTreasure* DstMap::treasure_at(int row, int col) const {
  if (layout[row][col] != 'T') return nullptr;
  for (const DstTreasure& t : treasures) {
    if (t.row == row && t.col == col) return &t;
  }
  return nullptr;
}

// A treasure's value as its label: the shortest decimal that reads back as the same double.
static std::string value_label(double v) {
  char text[32];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(text, sizeof text, "%.*g", precision, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

EnvLayout DeepSeaTreasure::layout() const {
  EnvLayout out;
  out.kind = EnvLayout::Kind::grid;
  out.rows = map_.rows;
  out.cols = map_.cols;
  out.walls.resize(static_cast<std::size_t>(map_.rows * map_.cols));
  for (int r = 0; r < map_.rows; ++r) {
    for (int c = 0; c < map_.cols; ++c) out.walls[r * map_.cols + c] = map_.is_rock(r, c) ? 1 : 0;
  }
  for (const DstTreasure& t : map_.treasures)
    out.marks.push_back({t.row, t.col, value_label(t.value), true});
  return out;
}

const DstMap& dst_map(DstVariant variant) {
  static const DstMap convex = make_map(DstVariant::convex);
  static const DstMap concave = make_map(DstVariant::concave);
  static const DstMap mirrored = make_map(DstVariant::mirrored);
  switch (variant) {
    case DstVariant::convex:
      return convex;
    case DstVariant::concave:
      return concave;
    case DstVariant::mirrored:
      return mirrored;
  }
  throw Error(ErrorKind::internal, "unknown DST variant");
}

namespace {

const char* variant_id(DstVariant variant) {
  switch (variant) {
    case DstVariant::convex:
      return "dst-convex";
    case DstVariant::concave:
      return "dst-concave";
    case DstVariant::mirrored:
      return "dst-mirrored";
  }
  return "dst";
}

EnvSpec dst_spec(DstVariant variant, const BuiltinOptions& options) {
  const DstMap& map = dst_map(variant);
  const double scale = options.obs_mode == ObsMode::scaled ? 0.1 : 1.0;
  EnvSpec spec;
  spec.name = variant_id(variant);
  spec.obs_dim = 2;
  spec.num_actions = 4;
  spec.reward_dim = 2;
  spec.max_steps =
      options.max_steps != 0 ? options.max_steps : DeepSeaTreasure::kRegisteredMaxSteps;
  spec.objective_names = {"treasure", "time"};
  spec.obs_low = {0.0, 0.0};
  spec.obs_high = {(map.rows - 1) * scale, (map.cols - 1) * scale};
  double max_value = 0.0;
  for (const DstTreasure& t : map.treasures) max_value = std::max(max_value, t.value);
  spec.reward_low = {0.0, -1.0};
  spec.reward_high = {max_value, -1.0};
  return spec;
}

// (row, col) change of each action: up, down, left, right.
const int kMoves[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};

}  // namespace

DeepSeaTreasure::DeepSeaTreasure(DstVariant variant, const BuiltinOptions& options)
    : Environment(dst_spec(variant, options)),
      variant_(variant),
      options_(options),
      map_(dst_map(variant)) {}

std::unique_ptr<Environment> DeepSeaTreasure::clone() const {
  return std::make_unique<DeepSeaTreasure>(variant_, options_);
}

void DeepSeaTreasure::write_observation(double* obs) const {
  if (options_.obs_mode == ObsMode::scaled) {
    obs[0] = row_ * 0.1;
    obs[1] = col_ * 0.1;
  } else {
    obs[0] = row_;
    obs[1] = col_;
  }
}

void DeepSeaTreasure::do_reset(std::uint64_t, double* obs) {
  row_ = map_.start_row;
  col_ = map_.start_col;
  write_observation(obs);
}

StepOutcome DeepSeaTreasure::do_step(int action, double* obs, double* reward) {
  const int row = row_ + kMoves[action][0];
  const int col = col_ + kMoves[action][1];
  if (row >= 0 && row < map_.rows && col >= 0 && col < map_.cols && !map_.is_rock(row, col)) {
    row_ = row;
    col_ = col;
  }
  const DstTreasure* treasure = map_.treasure_at(row_, col_);
  reward[0] = treasure != nullptr ? treasure->value : 0.0;
  reward[1] = -1.0;
  write_observation(obs);
  StepOutcome outcome;
  outcome.terminated = treasure != nullptr;
  return outcome;
}

PointSet DeepSeaTreasure::reference_front(double gamma) const {
  check_discount(gamma);
  PointSet front(2);
  for (const DstTreasure& t : map_.treasures) {
    const double point[2] = {t.value * discount_power(gamma, t.shortest_steps - 1),
                             -discounted_step_count(gamma, t.shortest_steps)};
    front.push_back(point);
  }
  return front;
}

}  // namespace mofb::core
