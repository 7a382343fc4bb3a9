// Deep Sea Treasure (MO-Gymnasium 1.3.2 semantics; see docs/environments.md).
//
// A submarine starts at the surface and moves up/down/left/right (actions 0..3) on a grid of
// sea, rock and treasure cells. Moves off the grid or into rock leave it in place. Each step
// gives the reward [treasure value of the cell entered (0 if none), -1]; entering a treasure
// ends the episode. Registered with a 100-step limit.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/env/environment.h"

namespace mofb::core {

enum class DstVariant { convex, concave, mirrored };

struct DstTreasure {
  int row, col;
  double value;
  int shortest_steps;  // length of the shortest path from the start (the front's time cost)
};

struct DstMap {
  int rows = 0, cols = 0;
  int start_row = 0, start_col = 0;
  std::vector<std::string> layout;  // '.' sea, '#' rock, 'T' treasure
  std::vector<DstTreasure> treasures;

  bool is_rock(int row, int col) const { return layout[row][col] == '#'; }
  // The treasure at (row, col), or nullptr.
  const DstTreasure* treasure_at(int row, int col) const;
};

// The map of a variant (static storage).
const DstMap& dst_map(DstVariant variant);

class DeepSeaTreasure final : public Environment {
 public:
  static constexpr std::uint32_t kRegisteredMaxSteps = 100;

  DeepSeaTreasure(DstVariant variant, const BuiltinOptions& options);

  std::unique_ptr<Environment> clone() const override;
  bool has_reference_front() const override { return true; }
  PointSet reference_front(double gamma) const override;
  bool deterministic() const override { return true; }
  std::vector<double> hypervolume_reference() const override { return {0.0, -25.0}; }
  EnvLayout layout() const override;
  bool layout_position(int& row, int& col) const override {
    row = row_;
    col = col_;
    return true;
  }

  DstVariant variant() const { return variant_; }
  const DstMap& map() const { return map_; }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override;
  StepOutcome do_step(int action, double* obs, double* reward) override;

 private:
  void write_observation(double* obs) const;

  DstVariant variant_;
  BuiltinOptions options_;
  const DstMap& map_;
  int row_ = 0, col_ = 0;
};

}  // namespace mofb::core
