#include "core/env/mountain_car_continuous.h"

#include <algorithm>
#include <cmath>

#include "core/env/mountain_car.h"
#include "core/util/float32.h"

namespace mofb::core {
namespace {

using Car = MountainCarContinuous;

EnvSpec mountain_car_continuous_spec(const BuiltinOptions& options) {
  EnvSpec spec;
  spec.name = "mo-mountaincarcontinuous";
  spec.obs_dim = 2;
  spec.action_dim = 1;
  spec.action_low = {Car::kMinAction};
  spec.action_high = {Car::kMaxAction};
  spec.reward_dim = 2;
  spec.max_steps = options.max_steps != 0 ? options.max_steps : Car::kRegisteredMaxSteps;
  spec.objective_names = {"time", "fuel"};
  if (options.obs_mode == ObsMode::scaled) {
    spec.obs_low = {0.0, 0.0};
    spec.obs_high = {1.0, 1.0};
  } else {
    // The float32 rounding of the limits, which is what the state can hold.
    spec.obs_low = {round_to_float32(Car::kMinPosition), round_to_float32(-Car::kMaxSpeed)};
    spec.obs_high = {round_to_float32(Car::kMaxPosition), round_to_float32(Car::kMaxSpeed)};
  }
  spec.reward_low = {-1.0, -1.0};
  spec.reward_high = {0.0, 0.0};
  return spec;
}

}  // namespace

MountainCarContinuous::MountainCarContinuous(const BuiltinOptions& options)
    : Environment(mountain_car_continuous_spec(options)), options_(options) {}

std::unique_ptr<Environment> MountainCarContinuous::clone() const {
  return std::make_unique<MountainCarContinuous>(options_);
}

void MountainCarContinuous::write_observation(double* obs) const {
  // Gymnasium returns the state as float32.
  const double position = round_to_float32(position_), velocity = round_to_float32(velocity_);
  if (options_.obs_mode == ObsMode::scaled) {
    obs[0] = std::clamp((position - kMinPosition) / (kMaxPosition - kMinPosition), 0.0, 1.0);
    obs[1] = std::clamp((velocity + kMaxSpeed) / (2.0 * kMaxSpeed), 0.0, 1.0);
  } else {
    obs[0] = position;
    obs[1] = velocity;
  }
}

void MountainCarContinuous::do_reset(std::uint64_t seed, double* obs) {
  // Gymnasium's state is float64 until the first step stores it as float32.
  position_ = draw_mountain_car_start(seed);
  velocity_ = 0.0;
  write_observation(obs);
}

StepOutcome MountainCarContinuous::do_step_continuous(const double* action, double* obs,
                                                      double* reward) {
  // The protocol has checked the action against [-1, 1]; Gymnasium clips it to the same box,
  // and charges the fuel of the unclipped action.
  const double force = std::clamp(action[0], kMinAction, kMaxAction);
  double velocity = velocity_ + force * kPower - kGravity * std::cos(3.0 * position_);
  velocity = std::clamp(velocity, -kMaxSpeed, kMaxSpeed);
  double position = std::clamp(position_ + velocity, kMinPosition, kMaxPosition);
  if (position == kMinPosition && velocity < 0.0) velocity = 0.0;
  StepOutcome outcome;
  outcome.terminated = position >= kGoalPosition && velocity >= kGoalVelocity;
  reward[0] = outcome.terminated ? 0.0 : -1.0;
  reward[1] = round_to_float32(-action[0] * action[0]);
  position_ = round_to_float32(position);
  velocity_ = round_to_float32(velocity);
  write_observation(obs);
  return outcome;
}

}  // namespace mofb::core
