// Resource Gathering (MO-Gymnasium 1.3.2's resource-gathering-v0; see docs/environments.md).
//
// Barrett & Narayanan, "Learning All Optimal Policies with Multiple Criteria" (ICML 2008): a
// 5 x 5 grid with a home cell H (the start), gold R1, a gem R2 and two enemy cells E1, E2.
//
//     . . R1 E2 .
//     . . E1 .  R2
//     . . .  .  .
//     . . .  .  .
//     . . H  .  .
//
// Actions 0..3 are up, down, left, right; a move off the grid stays. After every move the cell
// the agent is on acts: R1 and R2 set the carried gold / gem flags; on an enemy cell the agent
// is killed with probability 0.1 (reward [-1, 0, 0], terminated); on H the episode terminates
// with reward [0, gold carried, gem carried]. The reward order is MO-Gymnasium's code's:
// [enemy, gold, gem] (its docstring lists another order). Observation [row, col, gold, gem].
// Registered with a 100-step limit.
#pragma once

#include <cstdint>
#include <memory>

#include "core/env/environment.h"
#include "core/util/random.h"

namespace mofb::core {

class ResourceGathering final : public Environment {
 public:
  static constexpr int kSize = 5;
  static constexpr double kEnemyKillProbability = 0.1;
  static constexpr std::uint32_t kRegisteredMaxSteps = 100;

  explicit ResourceGathering(const BuiltinOptions& options);

  std::unique_ptr<Environment> clone() const override;
  bool has_reference_front() const override { return true; }
  // The exact front of expected returns (resource_gathering_front) for this step limit.
  PointSet reference_front(double gamma) const override;
  std::vector<double> hypervolume_reference() const override { return {-1.0, -1.0, -1.0}; }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override;
  StepOutcome do_step(int action, double* obs, double* reward) override;

 private:
  void write_observation(double* obs) const;

  BuiltinOptions options_;
  int row_ = 0, col_ = 0;
  bool gold_ = false, gem_ = false;
  RandomStream encounters_{0, 0};
};

// The exact Pareto front of expected discounted returns over all policies of at most `horizon`
// steps, by multi-objective dynamic programming backwards over (steps left, cell, flags). Every
// stochastic outcome is a death that ends the episode, so a policy's continuation after
// surviving a step is one choice and the expected-value sets need no Minkowski sums.
PointSet resource_gathering_front(double gamma, std::uint32_t horizon);

}  // namespace mofb::core
