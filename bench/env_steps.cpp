// Cost of one environment step as the rollouts of training and extraction pay it:
// Environment::step (argument and state checks, the environment's own transition, the finite
// checks of observation and reward) on the built-in environments, with seeded random actions
// and a reset whenever an episode ends. Prints ns per step and steps per second, the median of
// `reps` repetitions of `steps` steps each.
//
// Usage: mofb_bench_env_steps [env-id ...] [steps=N] [reps=N]
//   default: dst-convex dst-mirrored ftn-6, steps=2000000, reps=5
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/env/registry.h"
#include "core/util/random.h"

namespace {

using Clock = std::chrono::steady_clock;

double ns_per_step(mofb::core::Environment& env, std::uint64_t steps, std::uint64_t seed) {
  const auto& spec = env.spec();
  std::vector<double> obs(spec.obs_dim), reward(spec.reward_dim);
  mofb::core::RandomStream actions(seed, mofb::core::kPurposeCollection, 0);
  env.reset(seed, obs.data());
  // Actions drawn up front, so that the timed loop is the step and the reset only.
  std::vector<std::int64_t> drawn(std::min<std::uint64_t>(steps, 1 << 16));
  for (auto& a : drawn) a = static_cast<std::int64_t>(actions.below(spec.num_actions));
  const auto start = Clock::now();
  for (std::uint64_t t = 0; t < steps; ++t) {
    const auto outcome = env.step(drawn[t % drawn.size()], obs.data(), reward.data());
    if (outcome.terminated || outcome.truncated) env.reset(seed + t, obs.data());
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return 1e9 * seconds / static_cast<double>(steps);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> ids;
  std::uint64_t steps = 2000000;
  int reps = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("steps=", 0) == 0)
      steps = std::strtoull(arg.c_str() + 6, nullptr, 10);
    else if (arg.rfind("reps=", 0) == 0)
      reps = std::atoi(arg.c_str() + 5);
    else
      ids.push_back(arg);
  }
  if (ids.empty()) ids = {"dst-convex", "dst-mirrored", "ftn-6"};
  if (steps == 0 || reps < 1) {
    std::fprintf(stderr, "steps and reps must be >= 1\n");
    return 2;
  }
  std::printf("%-14s %12s %14s   (median of %d x %llu steps, 1 thread)\n", "env", "ns/step",
              "steps/s", reps, static_cast<unsigned long long>(steps));
  for (const std::string& id : ids) {
    auto env = mofb::core::make_builtin(id, {});
    std::vector<double> ns;
    for (int r = 0; r < reps; ++r)
      ns.push_back(ns_per_step(*env, steps, static_cast<std::uint64_t>(r)));
    std::sort(ns.begin(), ns.end());
    const double median = ns[ns.size() / 2];
    std::printf("%-14s %12.1f %14.0f\n", id.c_str(), median, 1e9 / median);
    std::printf("RESULT env=%s ns_per_step=%.2f\n", id.c_str(), median);
  }
  return 0;
}
