// A MuJoCo task as a core Environment, for the benchmarks that link the core directly
// (bench/actor_fb.cpp). Users reach the tasks through the plugin (src/plugin.cpp), which goes
// through the public C API instead.
#pragma once

#include <memory>
#include <string>

#include "core/env/environment.h"
#include "mujoco_task.h"

namespace mofb::mujoco {

class TaskEnvironment final : public core::Environment {
 public:
  explicit TaskEnvironment(std::unique_ptr<Task> task)
      : core::Environment(spec_of(task->info())), task_(std::move(task)) {}

  std::unique_ptr<core::Environment> clone() const override {
    return std::make_unique<TaskEnvironment>(task_->clone());
  }
  std::vector<double> hypervolume_reference() const override {
    return task_->info().hypervolume_reference;
  }
  void outcome_features(double* features) const override {
    std::copy(features_.begin(), features_.end(), features);
  }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override { task_->reset(seed, obs); }
  core::StepOutcome do_step_continuous(const double* action, double* obs, double* reward) override {
    features_.resize(task_->info().feature_names.size());
    core::StepOutcome outcome;
    outcome.terminated = task_->step(action, obs, reward, features_.data()).terminated;
    return outcome;
  }

 private:
  static core::EnvSpec spec_of(const TaskInfo& info) {
    core::EnvSpec spec;
    spec.name = info.id;
    spec.obs_dim = info.obs_dim;
    spec.action_dim = info.action_dim;
    spec.action_low = info.action_low;
    spec.action_high = info.action_high;
    spec.reward_dim = info.reward_dim;
    spec.objective_names = info.objective_names;
    spec.feature_dim = info.feature_names.size();
    spec.feature_names = info.feature_names;
    spec.max_steps = info.max_steps;
    return spec;
  }

  std::unique_ptr<Task> task_;
  std::vector<double> features_;
};

}  // namespace mofb::mujoco
