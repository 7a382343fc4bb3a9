// The task registry behind mujoco_task.h.
#include <stdexcept>
#include <string>
#include <vector>

#include "half_cheetah.h"
#include "hopper.h"
#include "mujoco_task.h"

namespace mofb::mujoco {

const std::vector<std::string>& task_ids() {
  static const std::vector<std::string> ids = {HopperTask::kId, HalfCheetahTask::kId};
  return ids;
}

std::unique_ptr<Task> make_task(const std::string& id) {
  if (id == HopperTask::kId) return make_hopper_task();
  if (id == HalfCheetahTask::kId) return make_half_cheetah_task();
  throw std::invalid_argument("unknown MuJoCo task '" + id + "'");
}

}  // namespace mofb::mujoco
