// Environment steps per second of each MuJoCo task on one core, with uniform random actions
// and a reset whenever an episode terminates or reaches the task's step limit. The figure is
// the whole Task::step: physics, observation, reward and termination.
// Usage: mofb_bench_mujoco_task_speed [seconds per task, default 3]
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "mujoco_task.h"
#include "random.h"

namespace {

double steps_per_second(const std::string& id, double seconds) {
  using Clock = std::chrono::steady_clock;
  const std::unique_ptr<mofb::mujoco::Task> task = mofb::mujoco::make_task(id);
  const mofb::mujoco::TaskInfo& info = task->info();
  std::vector<double> obs(info.obs_dim), action(info.action_dim), reward(info.reward_dim),
      features(info.feature_names.size());
  mofb::mujoco::SplitMix64 random(12345);
  std::uint64_t episode = 0;
  task->reset(episode, obs.data());
  std::uint32_t episode_steps = 0;
  std::uint64_t steps = 0;
  const Clock::time_point start = Clock::now();
  const Clock::time_point end =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  Clock::time_point now = start;
  // The clock is read every 256 steps: a step costs tens of microseconds.
  while (now < end) {
    for (int i = 0; i < 256; ++i) {
      for (std::size_t j = 0; j < info.action_dim; ++j) {
        action[j] = random.uniform(info.action_low[j], info.action_high[j]);
      }
      const mofb::mujoco::TaskStep outcome =
          task->step(action.data(), obs.data(), reward.data(), features.data());
      ++steps;
      if (outcome.terminated || ++episode_steps == info.max_steps) {
        task->reset(++episode, obs.data());
        episode_steps = 0;
      }
    }
    now = Clock::now();
  }
  const double elapsed = std::chrono::duration<double>(now - start).count();
  std::printf("%-20s %10.0f steps/s  (%llu steps, %llu episodes, %.1f s)\n", id.c_str(),
              steps / elapsed, static_cast<unsigned long long>(steps),
              static_cast<unsigned long long>(episode + 1), elapsed);
  return steps / elapsed;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 3.0;
  if (!(seconds > 0.0)) {
    std::fprintf(stderr, "usage: %s [seconds per task > 0]\n", argv[0]);
    return 2;
  }
  for (const std::string& id : mofb::mujoco::task_ids()) steps_per_second(id, seconds);
  return 0;
}
