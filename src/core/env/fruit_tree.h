// Fruit Tree Navigation (MO-Gymnasium 1.3.2 semantics; see docs/environments.md).
//
// A full binary tree of the given depth (5, 6 or 7). From the root [0, 0], action 0 goes to
// [row + 1, 2 pos] and action 1 to [row + 1, 2 pos + 1]. Every step rewards the 6-vector of
// the node entered: zero at inner nodes, the leaf's nutrients (Protein, Carbs, Fats, Vitamins,
// Minerals, Water) at a leaf, where the episode terminates after exactly `depth` steps.
#pragma once

#include <memory>

#include "core/env/environment.h"

namespace mofb::core {

// The 2^depth x 6 leaf table in leaf order (row-major), or nullptr for an unsupported depth.
// Leaf i is reached by the depth-bit binary expansion of i, first action = most significant.
const double* fruit_tree_leaf_table(int depth);

class FruitTree final : public Environment {
 public:
  static constexpr int kRewardDim = 6;

  FruitTree(int depth, const BuiltinOptions& options);

  std::unique_ptr<Environment> clone() const override;
  bool has_reference_front() const override { return true; }
  PointSet reference_front(double gamma) const override;
  bool deterministic() const override { return true; }
  std::vector<double> hypervolume_reference() const override { return std::vector<double>(6, 0.0); }
  EnvLayout layout() const override;
  bool layout_position(int& row, int& col) const override {
    row = row_;
    col = static_cast<int>(pos_);
    return true;
  }

  int depth() const { return depth_; }
  std::size_t num_leaves() const { return std::size_t{1} << depth_; }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override;
  StepOutcome do_step(int action, double* obs, double* reward) override;

 private:
  void write_observation(double* obs) const;

  int depth_;
  BuiltinOptions options_;
  const double* leaves_;
  int row_ = 0;
  long pos_ = 0;
};

}  // namespace mofb::core
