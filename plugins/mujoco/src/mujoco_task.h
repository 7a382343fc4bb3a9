// One MO-MuJoCo task on MuJoCo's C API: the model, one simulation state, and MO-Gymnasium's
// observation, reward, termination and reset for it. Knows nothing of libmofb: plugin.cpp
// turns a task into a libmofb environment through the public C API.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mofb::mujoco {

// What a task declares; libmofb's spec is built from it.
struct TaskInfo {
  std::string id;  // e.g. "mo-hopper-2d-v4"
  std::size_t obs_dim = 0;
  std::size_t action_dim = 0;
  std::vector<double> action_low, action_high;  // the actuators' ctrlrange
  std::size_t reward_dim = 0;
  std::vector<std::string> objective_names;
  // Outcome features reported after each step (libmofb's EnvSpec::feature_dim): quantities
  // the objectives depend on that the observation leaves out (the forward velocity dx/dt).
  std::vector<std::string> feature_names;
  std::uint32_t max_steps = 1000;             // Gymnasium's TimeLimit
  std::vector<double> hypervolume_reference;  // morl-baselines' reference point
};

struct TaskStep {
  bool terminated = false;  // unhealthy (hopper); never for halfcheetah
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const TaskInfo& info() const = 0;
  // Starts an episode with MO-Gymnasium's reset noise drawn from `seed` alone.
  virtual void reset(std::uint64_t seed, double* obs) = 0;
  // One environment step (frame_skip physics steps) with `action` (action_dim values, already
  // inside the box): the next observation, the reward vector and the features.
  virtual TaskStep step(const double* action, double* obs, double* reward, double* features) = 0;
  // An independent task of the same kind (its own simulation state), not yet reset.
  virtual std::unique_ptr<Task> clone() const = 0;
};

// The ids this library provides, in order.
const std::vector<std::string>& task_ids();
// A new task for one of task_ids(); throws std::invalid_argument for another id and
// std::runtime_error (with MuJoCo's message) if the model does not load.
std::unique_ptr<Task> make_task(const std::string& id);

}  // namespace mofb::mujoco
