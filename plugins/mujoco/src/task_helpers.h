// Pieces the locomotion tasks share.
#pragma once

#include <mujoco/mujoco.h>

#include <cstddef>
#include <stdexcept>
#include <string>

#include "mujoco_task.h"

namespace mofb::mujoco {

// sum(action²), numpy's np.sum(np.square(action)) in the same order.
inline double sum_of_squares(const double* values, std::size_t count) {
  double sum = 0.0;
  for (std::size_t i = 0; i < count; ++i) sum += values[i] * values[i];
  return sum;
}

// A model compiled from the wrong XML would index out of bounds: refuse it up front.
inline void require_dimensions(const mjModel& model, const std::string& task_id, int nq, int nv,
                               int nu) {
  if (model.nq != nq || model.nv != nv || model.nu != nu) {
    throw std::runtime_error(task_id + ": the model has nq " + std::to_string(model.nq) + ", nv " +
                             std::to_string(model.nv) + ", nu " + std::to_string(model.nu) +
                             "; expected " + std::to_string(nq) + ", " + std::to_string(nv) + ", " +
                             std::to_string(nu));
  }
}

// The action box is the actuators' ctrlrange, as Gymnasium's _set_action_space reads it.
inline void set_action_box_from_ctrlrange(const mjModel& model, TaskInfo& info) {
  info.action_dim = static_cast<std::size_t>(model.nu);
  info.action_low.resize(info.action_dim);
  info.action_high.resize(info.action_dim);
  for (int i = 0; i < model.nu; ++i) {
    info.action_low[i] = model.actuator_ctrlrange[2 * i];
    info.action_high[i] = model.actuator_ctrlrange[2 * i + 1];
  }
}

}  // namespace mofb::mujoco
