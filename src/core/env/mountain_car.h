// Multi-objective Mountain Car (MO-Gymnasium 1.3.2's mo-mountaincar-v0; see
// docs/environments.md).
//
// Gymnasium's MountainCar-v0 dynamics: a car in a valley, position in [-1.2, 0.6], velocity in
// [-0.07, 0.07]; action a in {0 reverse, 1 coast, 2 forward} adds (a - 1) * 0.001 and
// -0.0025 cos(3 position) to the velocity (clipped), then the velocity to the position
// (clipped; hitting the left wall stops the car). The episode terminates once position >= 0.5
// with velocity >= 0. Reward [time, reverse, forward]: -1 per step (0 on the terminating
// step), -1 when reversing, -1 when going forward. Starts at a position drawn uniformly from
// [-0.6, -0.4) with velocity 0. Registered with a 200-step limit. No reference front.
#pragma once

#include <memory>

#include "core/env/environment.h"

namespace mofb::core {

// Gymnasium's start of both mountain cars: a position uniform in [-0.6, -0.4), drawn from a
// stream of the reset seed (the same distribution as Gymnasium's seeded numpy generator, not
// the same numbers).
double draw_mountain_car_start(std::uint64_t seed);

class MountainCar final : public Environment {
 public:
  static constexpr double kMinPosition = -1.2, kMaxPosition = 0.6, kMaxSpeed = 0.07;
  static constexpr double kGoalPosition = 0.5, kGoalVelocity = 0.0;
  static constexpr double kForce = 0.001, kGravity = 0.0025;
  static constexpr std::uint32_t kRegisteredMaxSteps = 200;

  explicit MountainCar(const BuiltinOptions& options);

  std::unique_ptr<Environment> clone() const override;
  std::vector<double> hypervolume_reference() const override { return {-200.0, -200.0, -200.0}; }

  double position() const { return position_; }
  double velocity() const { return velocity_; }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override;
  StepOutcome do_step(int action, double* obs, double* reward) override;

 private:
  void write_observation(double* obs) const;

  BuiltinOptions options_;
  double position_ = 0.0, velocity_ = 0.0;
};

}  // namespace mofb::core
