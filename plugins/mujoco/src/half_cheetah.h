// mo-halfcheetah-v4: MO-Gymnasium's MOHalfCheehtahEnv (half_cheetah_v4.py) on Gymnasium's
// HalfCheetahEnv v4 (half_cheetah_v4.py) and models/half_cheetah.xml.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>

#include "mujoco_task.h"
#include "simulation.h"

namespace mofb::mujoco {

class HalfCheetahTask final : public Task {
 public:
  static constexpr const char* kId = "mo-halfcheetah-v4";
  // Gymnasium's HalfCheetahEnv v4 defaults (half_cheetah_v4.py).
  static constexpr int kFrameSkip = 5;
  static constexpr double kForwardRewardWeight = 1.0;
  static constexpr double kCtrlCostWeight = 0.1;
  static constexpr double kResetNoiseScale = 0.1;
  static constexpr std::size_t kObsDim = 17;

  // Checks that the model is a half-cheetah (nq 9, nv 9, nu 6).
  explicit HalfCheetahTask(std::shared_ptr<const mjModel> model);

  const TaskInfo& info() const override { return info_; }
  void reset(std::uint64_t seed, double* obs) override;
  TaskStep step(const double* action, double* obs, double* reward, double* features) override;
  std::unique_ptr<Task> clone() const override;

  // For tests and diagnostics: the state the task steps.
  const Simulation& simulation() const { return simulation_; }
  double dt() const { return dt_; }

 private:
  void observe(double* obs) const;

  Simulation simulation_;
  TaskInfo info_;
  double dt_;  // timestep * frame_skip, MujocoEnv.dt
};

// A half-cheetah on the embedded models/half_cheetah.xml.
std::unique_ptr<HalfCheetahTask> make_half_cheetah_task();

}  // namespace mofb::mujoco
