#include "simulation.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace mofb::mujoco {

Simulation::Simulation(std::shared_ptr<const mjModel> model)
    : model_(std::move(model)), data_(mj_makeData(model_.get())) {
  if (data_ == nullptr) throw std::runtime_error("MuJoCo could not allocate mjData");
}

void Simulation::reset(const double* qpos, const double* qvel) {
  mj_resetData(model_.get(), data_.get());
  std::copy(qpos, qpos + model_->nq, data_->qpos);
  std::copy(qvel, qvel + model_->nv, data_->qvel);
  mj_forward(model_.get(), data_.get());
}

void Simulation::advance(const double* ctrl, int frame_skip) {
  std::copy(ctrl, ctrl + model_->nu, data_->ctrl);
  for (int i = 0; i < frame_skip; ++i) mj_step(model_.get(), data_.get());
  mj_rnePostConstraint(model_.get(), data_.get());
}

}  // namespace mofb::mujoco
