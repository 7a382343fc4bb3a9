// Speed of extraction's hot path: the batched forward pass that picks every candidate's greedy
// action, and whole lockstep rollouts (RolloutEngine), against the single-thread sgemm peak.
//
// Usage: mofb_bench_rollouts [checkpoint=PATH] [env=dst-convex] [candidates=8192]
//                            [threads=1] [peak=GFLOPS] [seconds=0.5]
//
// Without a checkpoint the agent has the library's default architecture for env (untrained:
// the speed does not depend on the weights, only the episode lengths do). peak is the
// single-thread sgemm GFLOP/s of `mofb_bench_gemm_peak` (its "peak threads=1" line); 0 or
// absent measures a 1024^3 product here instead.
//
// (1) forward: FbAgent::greedy_actions on batches of 16 ... 1024 (s, z) pairs (observations
//     from resets and random steps, Gaussian latents): evaluations/s, GFLOP/s (2 x the
//     multiply-adds of F's trunk, both heads and Q = F z per pair), share of the peak.
// (2) rollouts: RolloutEngine::evaluate of `candidates` Gaussian latents at chunk sizes
//     16 ... 512 and the library's own choice (chunk_size_for) on `threads` threads: env steps/s,
//     forward evaluations/s per core (one per env step), wall time. The last lines are
//     machine-readable RESULT lines.
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/env/registry.h"
#include "core/extract/candidates.h"
#include "core/extract/job.h"
#include "core/extract/rollouts.h"
#include "core/fb/checkpoint.h"
#include "core/fb/fb_agent.h"
#include "core/pareto/weights.h"
#include "core/util/random.h"

using namespace mofb::core;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Multiply-adds of one (s, z) forward evaluation: the trunk over [encode(s); z], both heads,
// and Q(s, a, z) = F(s, a, z)^T z for every action.
double forward_macs(const FbAgent& agent) {
  const FbArchitecture& a = agent.architecture();
  const double x = static_cast<double>(agent.encoder().output_dim()),
               d = static_cast<double>(a.z_dim);
  const double h = static_cast<double>(a.f_hidden), actions = static_cast<double>(a.num_actions);
  const double trunk = (x + d) * h + 2 * h * h;
  const double head = h * h + h * d * actions;
  return trunk + 2 * head + 2 * d * actions;
}

double measure_sgemm_peak(double seconds) {
  const Eigen::Index n = 1024;
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n), c(n, n);
  double best = 0;
  for (int batch = 0; batch < 3; ++batch) {
    int reps = 0;
    const double start = now();
    do {
      c.noalias() = a * b;
      ++reps;
    } while (now() - start < seconds);
    best = std::max(best, 2.0 * n * n * n * reps / (now() - start) / 1e9);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> args = {{"env", "dst-convex"}, {"candidates", "8192"},
                                             {"threads", "1"},      {"peak", "0"},
                                             {"seconds", "0.5"},    {"checkpoint", ""}};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto eq = arg.find('=');
    if (eq == std::string::npos || !args.count(arg.substr(0, eq))) {
      std::fprintf(stderr, "unknown argument '%s' (see the header of bench/rollouts.cpp)\n",
                   arg.c_str());
      return 2;
    }
    args[arg.substr(0, eq)] = arg.substr(eq + 1);
  }
  try {
    auto env = make_builtin(args["env"], {});
    std::unique_ptr<FbAgent> agent;
    if (!args["checkpoint"].empty()) {
      agent = load_agent(args["checkpoint"]);
    } else {
      FbArchitecture arch;
      arch.obs_dim = env->spec().obs_dim;
      arch.num_actions = env->spec().num_actions;
      arch.obs_low = env->spec().obs_low;
      arch.obs_high = env->spec().obs_high;
      agent = std::make_unique<FbAgent>(arch, FbHyperparameters{}, env->spec().reward_dim);
    }
    agent->set_threads(1);
    const int threads = std::stoi(args["threads"]);
    const double seconds = std::stod(args["seconds"]);
    double peak = std::stod(args["peak"]);
    if (peak <= 0) peak = measure_sgemm_peak(seconds);
    const double macs = forward_macs(*agent);
    const std::size_t d = agent->z_dim(), obs_dim = env->spec().obs_dim;
    std::printf(
        "env %s, d %zu, F hidden %zu, encoded input %zu, %zu actions: %.0f multiply-adds per "
        "(s, z) evaluation; sgemm peak (1 thread) %.1f GFLOP/s\n",
        args["env"].c_str(), d, agent->architecture().f_hidden, agent->encoder().output_dim(),
        agent->architecture().num_actions, macs, peak);

    // (1) The batched forward alone.
    const std::size_t max_batch = 1024;
    std::vector<double> obs(max_batch * obs_dim), reward(env->spec().reward_dim);
    RandomStream stream(1, kPurposeWeights, 0);
    for (std::size_t i = 0; i < max_batch; ++i) {
      env->reset(i, obs.data() + i * obs_dim);
      for (std::size_t t = 0; t < i % 8; ++t) {
        std::vector<double> next(obs_dim);
        const StepOutcome o = env->step(static_cast<int>(stream.below(env->spec().num_actions)),
                                        next.data(), reward.data());
        if (o.terminated || o.truncated) break;
        std::copy(next.begin(), next.end(), obs.begin() + static_cast<std::ptrdiff_t>(i * obs_dim));
      }
    }
    const std::vector<double> z = gaussian_latents(max_batch, d, 7);
    std::vector<int> actions(max_batch);
    FbAgent::QueryWorkspace work;
    std::printf("\n(1) batched forward, 1 thread\n%8s %16s %10s %8s\n", "batch", "evaluations/s",
                "GFLOP/s", "of peak");
    for (std::size_t batch : {16, 32, 64, 128, 256, 512, 1024}) {
      agent->greedy_actions(obs.data(), z.data(), batch, actions.data(), work);  // warm up
      double best = 0;
      for (int rep = 0; rep < 3; ++rep) {
        std::size_t calls = 0;
        const double start = now();
        do {
          agent->greedy_actions(obs.data(), z.data(), batch, actions.data(), work);
          ++calls;
        } while (now() - start < seconds / 3);
        best = std::max(best, static_cast<double>(calls * batch) / (now() - start));
      }
      const double gflops = best * 2 * macs / 1e9;
      std::printf("%8zu %16.0f %10.1f %7.0f%%\n", batch, best, gflops, 100 * gflops / peak);
      std::printf("RESULT forward batch=%zu evals_per_s=%.0f gflops=%.2f share_of_peak=%.3f\n",
                  batch, best, gflops, gflops / peak);
    }

    // (2) Whole rollouts.
    const std::size_t count = std::stoul(args["candidates"]);
    const std::vector<double> latents = gaussian_latents(count, d, 11);
    RolloutSpec spec;
    spec.horizon = env->spec().max_steps != 0 ? env->spec().max_steps : 1000;
    spec.gamma = 0.99;
    std::printf(
        "\n(2) rollouts of %zu candidates, horizon %llu, %d thread%s\n%8s %12s %14s %18s %10s\n",
        count, static_cast<unsigned long long>(spec.horizon), threads, threads == 1 ? "" : "s",
        "chunk", "env steps", "env steps/s", "evaluations/s/core", "seconds");
    for (std::size_t chunk : {16, 32, 64, 128, 256, 512, 0}) {  // 0: the library's choice
      const auto policies = policies_of(*agent);
      const RolloutEngine engine(*policies, *env, threads, nullptr, chunk);
      double best = 1e30;
      std::uint64_t steps = 0;
      for (int rep = 0; rep < 3; ++rep) {
        const double start = now();
        steps = engine.evaluate(latents.data(), count, spec, nullptr).env_steps;
        best = std::min(best, now() - start);
      }
      const double rate = static_cast<double>(steps) / best;
      const std::string label =
          chunk != 0 ? std::to_string(chunk) : "auto " + std::to_string(chunk_size_for(count));
      std::printf("%8s %12llu %14.0f %18.0f %10.3f\n", label.c_str(),
                  static_cast<unsigned long long>(steps), rate, rate / threads, best);
      std::printf(
          "RESULT rollouts chunk=%zu threads=%d env_steps=%llu env_steps_per_s=%.0f seconds=%.4f\n",
          chunk, threads, static_cast<unsigned long long>(steps), rate, best);
    }

    // (3) Re-weighting from the cache.
    std::printf("\n(3) re-weighting from the cache, %d thread%s\n", threads,
                threads == 1 ? "" : "s");
    for (const bool adaptive : {false, true}) {
      ExtractionConfig config;
      config.threads = threads;
      if (adaptive) {
        config.strategy = CandidateStrategy::adaptive;
        config.pool.episodes = 128;
        config.pool.pool_size = 256;
      } else {
        config.pool.episodes = 512;
        config.pool.pool_size = 1000;
        config.gaussian_count = 16384;
      }
      ExtractionJob job(*agent, *env, config);
      job.set_utility(Utility::chebyshev({}));
      job.set_weights(evenly_spaced_weights(121));
      job.run(nullptr);
      std::vector<double> ms;
      for (int rep = 0; rep < 9; ++rep) {
        job.set_weights(random_weights(121, 2, static_cast<std::uint64_t>(rep)));
        const double start = now();
        job.run(nullptr);
        ms.push_back(1e3 * (now() - start));
        if (job.results().env_steps != 0) throw std::runtime_error("a re-selection took env steps");
      }
      std::sort(ms.begin(), ms.end());
      const char* name = adaptive ? "adaptive" : "pool+16384";
      std::printf("  %-12s %6zu candidates: 121 weights re-selected in %.2f ms (median of 9)\n",
                  name, job.num_candidates(), ms[4]);
      std::printf("RESULT reweight strategy=%s candidates=%zu weights=121 ms=%.3f\n", name,
                  job.num_candidates(), ms[4]);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mofb_bench_rollouts: %s\n", e.what());
    return 1;
  }
  return 0;
}
