// Compiles an embedded MJCF model into an mjModel shared by every task made from it.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>

#include "embedded_models.h"

namespace mofb::mujoco {

// The compiled model, deleted with mj_deleteModel when its last user goes. Nothing writes to
// it after compilation, so tasks and their clones share it across threads. Throws
// std::runtime_error with MuJoCo's message if the XML does not compile.
std::shared_ptr<const mjModel> load_model(const models::EmbeddedModel& model);

}  // namespace mofb::mujoco
