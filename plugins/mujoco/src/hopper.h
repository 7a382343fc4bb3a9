// mo-hopper-2d-v4: MO-Gymnasium's MOHopperEnv (hopper_v4.py) with cost_objective=False, on
// Gymnasium's HopperEnv v4 (hopper_v4.py) and models/hopper.xml.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <limits>
#include <memory>

#include "mujoco_task.h"
#include "simulation.h"

namespace mofb::mujoco {

class HopperTask final : public Task {
 public:
  static constexpr const char* kId = "mo-hopper-2d-v4";
  // Gymnasium's HopperEnv v4 defaults (hopper_v4.py).
  static constexpr int kFrameSkip = 4;
  static constexpr double kCtrlCostWeight = 1e-3;
  static constexpr double kHealthyReward = 1.0;
  static constexpr double kHealthyStateLimit = 100.0;  // |state_vector()[2:]| < 100
  static constexpr double kHealthyZMin = 0.7;          // z > 0.7 (no upper bound)
  static constexpr double kHealthyAngleLimit = 0.2;    // |angle| < 0.2
  static constexpr double kResetNoiseScale = 5e-3;
  static constexpr double kVelocityClip = 10.0;  // _get_obs clips qvel to [-10, 10]
  // MOHopperEnv: height = 10 * (z - init_qpos[1]).
  static constexpr double kHeightWeight = 10.0;
  static constexpr std::size_t kObsDim = 11;

  // Checks that the model is a hopper (nq 6, nv 6, nu 3).
  explicit HopperTask(std::shared_ptr<const mjModel> model);

  const TaskInfo& info() const override { return info_; }
  void reset(std::uint64_t seed, double* obs) override;
  TaskStep step(const double* action, double* obs, double* reward, double* features) override;
  std::unique_ptr<Task> clone() const override;

  // For tests and diagnostics: the state the task steps.
  const Simulation& simulation() const { return simulation_; }
  double dt() const { return dt_; }
  // HopperEnv.is_healthy on the current state.
  bool is_healthy() const;

 private:
  void observe(double* obs) const;

  Simulation simulation_;
  TaskInfo info_;
  double dt_;  // timestep * frame_skip, MujocoEnv.dt
};

// A hopper on the embedded models/hopper.xml.
std::unique_ptr<HopperTask> make_hopper_task();

}  // namespace mofb::mujoco
