// One simulation state (mjData) on a shared model, stepped and reset the way Gymnasium's
// MujocoEnv does it, so that MO-Gymnasium's dynamics are reproduced call for call.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>

namespace mofb::mujoco {

class Simulation {
 public:
  // A fresh state at the model's reference configuration (mj_makeData resets it).
  explicit Simulation(std::shared_ptr<const mjModel> model);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const mjModel& model() const { return *model_; }
  const std::shared_ptr<const mjModel>& shared_model() const { return model_; }
  const mjData& data() const { return *data_; }

  // MujocoEnv.reset then set_state: mj_resetData (time, controls, warm starts back to zero),
  // then qpos (nq values) and qvel (nv values), then mj_forward so that every derived
  // quantity matches the new state.
  void reset(const double* qpos, const double* qvel);

  // MujocoEnv.do_simulation: ctrl = `ctrl` (nu values; MuJoCo clamps them to ctrlrange), then
  // `frame_skip` calls of mj_step, then mj_rnePostConstraint, which Gymnasium calls because
  // mj_step leaves cacc, cfrc_int and cfrc_ext stale.
  void advance(const double* ctrl, int frame_skip);

 private:
  struct DataDeleter {
    void operator()(mjData* data) const { mj_deleteData(data); }
  };

  std::shared_ptr<const mjModel> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
};

}  // namespace mofb::mujoco
