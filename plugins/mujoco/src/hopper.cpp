#include "hopper.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "model_loading.h"
#include "random.h"
#include "task_helpers.h"

namespace mofb::mujoco {

HopperTask::HopperTask(std::shared_ptr<const mjModel> model)
    : simulation_(std::move(model)), dt_(simulation_.model().opt.timestep * kFrameSkip) {
  const mjModel& m = simulation_.model();
  require_dimensions(m, kId, 6, 6, 3);
  info_.id = kId;
  info_.obs_dim = kObsDim;
  set_action_box_from_ctrlrange(m, info_);
  info_.reward_dim = 2;
  info_.objective_names = {"velocity", "height"};
  info_.feature_names = {"x_velocity"};
  info_.max_steps = 1000;                          // MO-Gymnasium's registration
  info_.hypervolume_reference = {-100.0, -100.0};  // morl-baselines' (CONTINUOUS.md §3)
}

void HopperTask::reset(std::uint64_t seed, double* obs) {
  // HopperEnv.reset_model: init_qpos + U(-0.005, 0.005) on every qpos, then the same on qvel
  // (init_qvel is zero), drawn in that order. init_qpos is the model's qpos0 (rootz has
  // ref 1.25, so the torso starts at its modelled height).
  const mjModel& m = simulation_.model();
  SplitMix64 random(seed);
  std::vector<double> qpos(m.nq), qvel(m.nv);
  for (int i = 0; i < m.nq; ++i) {
    qpos[i] = m.qpos0[i] + random.uniform(-kResetNoiseScale, kResetNoiseScale);
  }
  for (int i = 0; i < m.nv; ++i) {
    qvel[i] = 0.0 + random.uniform(-kResetNoiseScale, kResetNoiseScale);
  }
  simulation_.reset(qpos.data(), qvel.data());
  observe(obs);
}

TaskStep HopperTask::step(const double* action, double* obs, double* reward, double* features) {
  const mjData& d = simulation_.data();
  const double x_before = d.qpos[0];
  simulation_.advance(action, kFrameSkip);
  const double x_velocity = (d.qpos[0] - x_before) / dt_;

  // MOHopperEnv.step with cost_objective=False: [x_velocity, height], minus the control cost
  // on both, plus the healthy reward on both. v4's healthy_reward is
  // float(is_healthy or terminate_when_unhealthy) * 1, which is 1 on every step, the
  // terminating one included (MO-Gymnasium issue #88, Gymnasium issue #526). MO-Gymnasium
  // computes the vector in float32 (and Gymnasium's actions are float32); it stays double here.
  const double height = kHeightWeight * (d.qpos[1] - simulation_.model().qpos0[1]);
  const double ctrl_cost = kCtrlCostWeight * sum_of_squares(action, info_.action_dim);
  reward[0] = (x_velocity - ctrl_cost) + kHealthyReward;
  reward[1] = (height - ctrl_cost) + kHealthyReward;
  features[0] = x_velocity;

  observe(obs);
  TaskStep result;
  result.terminated = !is_healthy();  // terminate_when_unhealthy=True
  return result;
}

std::unique_ptr<Task> HopperTask::clone() const {
  return std::make_unique<HopperTask>(simulation_.shared_model());
}

bool HopperTask::is_healthy() const {
  // Strict inequalities as in HopperEnv.is_healthy, so a NaN state is unhealthy.
  const mjModel& m = simulation_.model();
  const mjData& d = simulation_.data();
  const double z = d.qpos[1];
  const double angle = d.qpos[2];
  const auto in_state_range = [](double value) {
    return -kHealthyStateLimit < value && value < kHealthyStateLimit;
  };
  // state_vector()[2:] = qpos[2:] followed by all of qvel.
  const bool healthy_state = std::all_of(d.qpos + 2, d.qpos + m.nq, in_state_range) &&
                             std::all_of(d.qvel, d.qvel + m.nv, in_state_range);
  const bool healthy_z = kHealthyZMin < z && z < std::numeric_limits<double>::infinity();
  const bool healthy_angle = -kHealthyAngleLimit < angle && angle < kHealthyAngleLimit;
  return healthy_state && healthy_z && healthy_angle;
}

void HopperTask::observe(double* obs) const {
  // HopperEnv._get_obs: qpos without x, then qvel clipped to [-10, 10].
  const mjModel& m = simulation_.model();
  const mjData& d = simulation_.data();
  obs = std::copy(d.qpos + 1, d.qpos + m.nq, obs);
  for (int i = 0; i < m.nv; ++i) obs[i] = std::clamp(d.qvel[i], -kVelocityClip, kVelocityClip);
}

std::unique_ptr<HopperTask> make_hopper_task() {
  return std::make_unique<HopperTask>(load_model(models::kHopper));
}

}  // namespace mofb::mujoco
