// Multi-objective continuous Mountain Car (MO-Gymnasium's mo-mountaincarcontinuous-v0; see
// docs/environments.md).
//
// Gymnasium's MountainCarContinuous-v0 dynamics: a car in a valley, position in [-1.2, 0.6],
// velocity in [-0.07, 0.07]; the one action, a force f in [-1, 1], adds 0.0015 f and
// -0.0025 cos(3 position) to the velocity (clipped), then the velocity to the position
// (clipped; hitting the left wall stops the car). The episode terminates once position >= 0.45
// with velocity >= 0. Reward [time, fuel]: -1 per step (0 on the terminating step) and -f^2.
// The state is stored in float32 after every step, as Gymnasium's numpy state is, and the
// reward in float32. Starts at a position drawn uniformly from [-0.6, -0.4) with velocity 0.
// Registered with a 999-step limit. No reference front.
#pragma once

#include <memory>

#include "core/env/environment.h"

namespace mofb::core {

class MountainCarContinuous final : public Environment {
 public:
  static constexpr double kMinPosition = -1.2, kMaxPosition = 0.6, kMaxSpeed = 0.07;
  static constexpr double kGoalPosition = 0.45, kGoalVelocity = 0.0;
  static constexpr double kPower = 0.0015, kGravity = 0.0025;
  static constexpr double kMinAction = -1.0, kMaxAction = 1.0;
  static constexpr std::uint32_t kRegisteredMaxSteps = 999;

  explicit MountainCarContinuous(const BuiltinOptions& options);

  std::unique_ptr<Environment> clone() const override;

  double position() const { return position_; }
  double velocity() const { return velocity_; }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override;
  StepOutcome do_step_continuous(const double* action, double* obs, double* reward) override;

 private:
  void write_observation(double* obs) const;

  BuiltinOptions options_;
  double position_ = 0.0, velocity_ = 0.0;
};

}  // namespace mofb::core
