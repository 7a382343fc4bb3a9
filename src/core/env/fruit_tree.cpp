#include "core/env/fruit_tree.h"

#include <string>

#include "core/env/reference_front.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

EnvSpec fruit_tree_spec(int depth, const BuiltinOptions& options) {
  require(fruit_tree_leaf_table(depth) != nullptr, ErrorKind::invalid_argument,
          "fruit tree depth must be 5, 6 or 7, got " + std::to_string(depth));
  const double last_pos = static_cast<double>((1L << depth) - 1);
  EnvSpec spec;
  spec.name = "ftn-" + std::to_string(depth);
  spec.obs_dim = 2;
  spec.num_actions = 2;
  spec.reward_dim = FruitTree::kRewardDim;
  // Every episode ends at a leaf after `depth` steps; MO-Gymnasium registers no limit.
  spec.max_steps = options.max_steps;
  spec.objective_names = {"Protein", "Carbs", "Fats", "Vitamins", "Minerals", "Water"};
  spec.obs_low = {0.0, 0.0};
  if (options.obs_mode == ObsMode::scaled) {
    spec.obs_high = {1.0, 1.0};
  } else {
    spec.obs_high = {static_cast<double>(depth), last_pos};
  }
  spec.reward_low.assign(FruitTree::kRewardDim, 0.0);
  spec.reward_high.assign(FruitTree::kRewardDim, 10.0);
  return spec;
}

}  // namespace

FruitTree::FruitTree(int depth, const BuiltinOptions& options)
    : Environment(fruit_tree_spec(depth, options)),
      depth_(depth),
      options_(options),
      leaves_(fruit_tree_leaf_table(depth)) {}

std::unique_ptr<Environment> FruitTree::clone() const {
  return std::make_unique<FruitTree>(depth_, options_);
}

EnvLayout FruitTree::layout() const {
  EnvLayout out;
  out.kind = EnvLayout::Kind::tree;
  out.rows = depth_ + 1;
  out.cols = 1 << depth_;
  // Each leaf's label is its index: its nutrients are in the page's reference front.
  for (int leaf = 0; leaf < out.cols; ++leaf)
    out.marks.push_back({depth_, leaf, std::to_string(leaf), true});
  return out;
}

void FruitTree::write_observation(double* obs) const {
  if (options_.obs_mode == ObsMode::scaled) {
    obs[0] = static_cast<double>(row_) / depth_;
    obs[1] = static_cast<double>(pos_) / static_cast<double>((1L << depth_) - 1);
  } else {
    obs[0] = row_;
    obs[1] = static_cast<double>(pos_);
  }
}

void FruitTree::do_reset(std::uint64_t, double* obs) {
  row_ = 0;
  pos_ = 0;
  write_observation(obs);
}

StepOutcome FruitTree::do_step(int action, double* obs, double* reward) {
  ++row_;
  pos_ = 2 * pos_ + action;
  const bool at_leaf = row_ == depth_;
  for (int j = 0; j < kRewardDim; ++j) {
    reward[j] = at_leaf ? leaves_[pos_ * kRewardDim + j] : 0.0;
  }
  write_observation(obs);
  StepOutcome outcome;
  outcome.terminated = at_leaf;
  return outcome;
}

PointSet FruitTree::reference_front(double gamma) const {
  check_discount(gamma);
  // The reward arrives on step `depth`, i.e. at t = depth - 1.
  const double discount = discount_power(gamma, depth_ - 1);
  PointSet front(kRewardDim);
  front.values.reserve(num_leaves() * kRewardDim);
  for (std::size_t i = 0; i < num_leaves() * kRewardDim; ++i) {
    front.values.push_back(leaves_[i] * discount);
  }
  return front;
}

}  // namespace mofb::core
