// Zero-shot Pareto extraction on a user-defined environment, in C++ (<mofb.hpp>).
//
// The "mine shaft" of examples/c/extract_custom_env.c, written as a C++ class: a miner starts
// at the surface (depth 0) of a shaft kDepth cells deep. Action 0 digs one level deeper (one
// hour, objective 1 = -hours), action 1 cashes in the ore of the current level (objective 0)
// and ends the episode. Deeper levels hold more ore, so every depth is a Pareto-optimal
// trade-off between ore and time: the front has kDepth + 1 points.
//
// The program pretrains a reward-free FB agent on the shaft, extracts its Pareto front
// zero-shot for 21 preferences, and does the same with the untrained-network control (the same
// architecture and seed, no training), so that what pretraining adds can be read off. The class
// is copyable, so mofb::Env::custom clones it and the extraction steps copies on two threads.
//
// Build it against an installed libmofb:
//   c++ -std=c++17 extract_custom_env.cpp $(pkg-config --cflags --libs mofb) -o extract_custom_env
// Usage: extract_custom_env [pretraining env steps, default 6000]
#include <mofb.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

constexpr int kDepth = 7;
constexpr std::array<double, kDepth + 1> kOre = {1, 2, 4, 7, 11, 16, 22, 29};

class MineShaft {
 public:
  void reset(std::uint64_t /*seed: deterministic*/, mofb::span<double> obs) {
    depth_ = 0;
    obs[0] = 0.0;
  }

  // libmofb checks the lengths against the spec, enforces max_steps and pre-sets the reward
  // and the flags to 0.
  mofb::StepFlags step(std::int32_t action, mofb::span<double> obs, mofb::span<double> reward) {
    mofb::StepFlags flags;
    if (action == 0 && depth_ < kDepth) {
      ++depth_;
      reward[1] = -1.0;
    } else if (action == 1) {
      reward[0] = kOre[static_cast<std::size_t>(depth_)];
      flags.terminated = true;
    }
    obs[0] = static_cast<double>(depth_) / kDepth;  // scaled to [0, 1] for the raw encoding
    return flags;
  }

 private:
  int depth_ = 0;
};

mofb::EnvSpec shaft_spec() {
  mofb::EnvSpec spec;
  spec.obs_dim = 1;
  spec.num_actions = 2;
  spec.reward_dim = 2;
  spec.max_steps = 3 * kDepth;
  spec.name = "mine-shaft";
  spec.objective_names = {"ore", "time"};
  return spec;
}

// Extracts the front of `agent` on `env` and prints it; returns the Pareto-optimal points found.
int extract_and_print(const char* label, const mofb::Agent& agent, mofb::Env& env, bool untrained) {
  mofb_job_options options = mofb::job_options();
  options.pool_episodes = 32;
  options.gaussian_count = 1024;
  options.num_threads = 2;
  if (untrained) options.flags |= MOFB_JOB_ALLOW_UNTRAINED;
  mofb::Job job(agent, env, options);
  job.generate_weights(MOFB_WEIGHTS_EVENLY_SPACED, 21);
  job.set_utility(MOFB_UTILITY_CHEBYSHEV);
  job.run();
  const mofb_job_info info = job.info();
  const mofb::Points front = job.front(MOFB_FRONT_SELECTED);
  std::printf("%s: %llu candidates, %llu env steps, hypervolume %.2f\n", label,
              static_cast<unsigned long long>(info.num_candidates),
              static_cast<unsigned long long>(info.last_run_env_steps),
              job.metrics(MOFB_FRONT_SELECTED).hypervolume);
  int recovered = 0;
  for (std::size_t i = 0; i < front.size(); ++i) {
    const double ore = front[i][0], hours = 0.0 - front[i][1];
    const bool optimal =
        hours >= 0 && hours <= kDepth && kOre[static_cast<std::size_t>(hours)] == ore;
    recovered += optimal ? 1 : 0;
    std::printf("  ore %4.0f  time %3.0f h  %s\n", ore, hours, optimal ? "Pareto-optimal" : "");
  }
  std::printf("%s: recovered %d of the %d Pareto-optimal trade-offs\n", label, recovered,
              kDepth + 1);
  return recovered;
}

}  // namespace

int main(int argc, char** argv) {
  const unsigned long steps = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 6000;
  try {
    mofb::Env env = mofb::Env::custom(shaft_spec(), MineShaft{});
    mofb_agent_options options = mofb::agent_options();
    options.encoding = MOFB_ENCODING_RAW;  // user-defined environments are unbounded
    options.z_dim = 32;
    options.f_hidden = 64;
    options.b_hidden = 64;
    options.num_threads = 2;
    const mofb::Agent control(env, options);  // the same architecture and seed, untrained
    mofb::Agent agent(env, options);
    agent.set_param("random_steps", 1000);
    agent.train(env, steps);
    std::printf("pretrained on mine-shaft: %lu reward-free env steps\n", steps);
    const int pretrained = extract_and_print("pretrained", agent, env, false);
    const int by_control = extract_and_print("untrained control", control, env, true);
    if (by_control >= pretrained) {
      std::printf(
          "the control does as well: this small front is within reach of random latents, so "
          "it shows the API, not what pretraining adds (docs/RESULTS.md has benchmarks "
          "where the control falls short)\n");
    }
    return pretrained > 0 ? 0 : 1;
  } catch (const mofb::Error& e) {
    std::fprintf(stderr, "libmofb: %s (%s)\n", e.what(), mofb_status_str(e.status()));
    return 1;
  }
}
