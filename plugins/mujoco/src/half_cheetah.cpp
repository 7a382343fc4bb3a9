#include "half_cheetah.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "model_loading.h"
#include "random.h"
#include "task_helpers.h"

namespace mofb::mujoco {

HalfCheetahTask::HalfCheetahTask(std::shared_ptr<const mjModel> model)
    : simulation_(std::move(model)), dt_(simulation_.model().opt.timestep * kFrameSkip) {
  const mjModel& m = simulation_.model();
  require_dimensions(m, kId, 9, 9, 6);
  info_.id = kId;
  info_.obs_dim = kObsDim;
  set_action_box_from_ctrlrange(m, info_);
  info_.reward_dim = 2;
  info_.objective_names = {"velocity", "energy"};
  info_.feature_names = {"x_velocity"};
  info_.max_steps = 1000;  // MO-Gymnasium's registration; the task itself never ends
  info_.hypervolume_reference = {-100.0, -100.0};  // morl-baselines' (CONTINUOUS.md §3)
}

void HalfCheetahTask::reset(std::uint64_t seed, double* obs) {
  // HalfCheetahEnv.reset_model: init_qpos + U(-0.1, 0.1) on every qpos, then
  // init_qvel + 0.1 * N(0, 1) on every qvel, drawn in that order.
  const mjModel& m = simulation_.model();
  SplitMix64 random(seed);
  std::vector<double> qpos(m.nq), qvel(m.nv);
  for (int i = 0; i < m.nq; ++i) {
    qpos[i] = m.qpos0[i] + random.uniform(-kResetNoiseScale, kResetNoiseScale);
  }
  for (int i = 0; i < m.nv; ++i) qvel[i] = 0.0 + kResetNoiseScale * random.standard_normal();
  simulation_.reset(qpos.data(), qvel.data());
  observe(obs);
}

TaskStep HalfCheetahTask::step(const double* action, double* obs, double* reward,
                               double* features) {
  const mjData& d = simulation_.data();
  const double x_before = d.qpos[0];
  simulation_.advance(action, kFrameSkip);
  const double x_velocity = (d.qpos[0] - x_before) / dt_;

  // MOHalfCheehtahEnv.step: [info["reward_run"], info["reward_ctrl"]], that is
  // [forward_reward_weight * x_velocity, -ctrl_cost_weight * sum(action²)], which it casts to
  // float32; it stays double here.
  reward[0] = kForwardRewardWeight * x_velocity;
  reward[1] = -(kCtrlCostWeight * sum_of_squares(action, info_.action_dim));
  features[0] = x_velocity;

  observe(obs);
  return TaskStep{};  // never terminates: the 1000-step limit is a truncation
}

std::unique_ptr<Task> HalfCheetahTask::clone() const {
  return std::make_unique<HalfCheetahTask>(simulation_.shared_model());
}

void HalfCheetahTask::observe(double* obs) const {
  // HalfCheetahEnv._get_obs: qpos without x, then qvel, unclipped.
  const mjModel& m = simulation_.model();
  const mjData& d = simulation_.data();
  obs = std::copy(d.qpos + 1, d.qpos + m.nq, obs);
  std::copy(d.qvel, d.qvel + m.nv, obs);
}

std::unique_ptr<HalfCheetahTask> make_half_cheetah_task() {
  return std::make_unique<HalfCheetahTask>(load_model(models::kHalfCheetah));
}

}  // namespace mofb::mujoco
