#include "core/env/mountain_car.h"

#include <algorithm>
#include <cmath>

#include "core/util/random.h"

namespace mofb::core {
namespace {

EnvSpec mountain_car_spec(const BuiltinOptions& options) {
  EnvSpec spec;
  spec.name = "mo-mountaincar";
  spec.obs_dim = 2;
  spec.num_actions = 3;
  spec.reward_dim = 3;
  spec.max_steps = options.max_steps != 0 ? options.max_steps : MountainCar::kRegisteredMaxSteps;
  spec.objective_names = {"time", "reverse", "forward"};
  if (options.obs_mode == ObsMode::scaled) {
    spec.obs_low = {0.0, 0.0};
    spec.obs_high = {1.0, 1.0};
  } else {
    spec.obs_low = {MountainCar::kMinPosition, -MountainCar::kMaxSpeed};
    spec.obs_high = {MountainCar::kMaxPosition, MountainCar::kMaxSpeed};
  }
  spec.reward_low = {-1.0, -1.0, -1.0};
  spec.reward_high = {0.0, 0.0, 0.0};
  return spec;
}

}  // namespace

MountainCar::MountainCar(const BuiltinOptions& options)
    : Environment(mountain_car_spec(options)), options_(options) {}

std::unique_ptr<Environment> MountainCar::clone() const {
  return std::make_unique<MountainCar>(options_);
}

void MountainCar::write_observation(double* obs) const {
  if (options_.obs_mode == ObsMode::scaled) {
    obs[0] = (position_ - kMinPosition) / (kMaxPosition - kMinPosition);
    obs[1] = (velocity_ + kMaxSpeed) / (2.0 * kMaxSpeed);
  } else {
    obs[0] = position_;
    obs[1] = velocity_;
  }
}

double draw_mountain_car_start(std::uint64_t seed) {
  RandomStream stream(seed, kPurposeEnvReset);
  return -0.6 + 0.2 * stream.uniform();
}

void MountainCar::do_reset(std::uint64_t seed, double* obs) {
  position_ = draw_mountain_car_start(seed);
  velocity_ = 0.0;
  write_observation(obs);
}

StepOutcome MountainCar::do_step(int action, double* obs, double* reward) {
  velocity_ += (action - 1) * kForce + std::cos(3.0 * position_) * (-kGravity);
  velocity_ = std::clamp(velocity_, -kMaxSpeed, kMaxSpeed);
  position_ += velocity_;
  position_ = std::clamp(position_, kMinPosition, kMaxPosition);
  if (position_ == kMinPosition && velocity_ < 0.0) velocity_ = 0.0;
  StepOutcome outcome;
  outcome.terminated = position_ >= kGoalPosition && velocity_ >= kGoalVelocity;
  reward[0] = outcome.terminated ? 0.0 : -1.0;
  reward[1] = action == 0 ? -1.0 : 0.0;
  reward[2] = action == 2 ? -1.0 : 0.0;
  write_observation(obs);
  return outcome;
}

}  // namespace mofb::core
