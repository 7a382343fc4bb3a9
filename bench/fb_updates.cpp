// Speed of Forward-Backward training: gradient updates per second at two network sizes, their
// achieved GFLOP/s against the machine's measured FP32 limit, and env steps per second of the whole
// pretraining loop (FbAgent::train_online) on dst-convex.
//
// Usage: mofb_bench_fb_updates [key=value ...]
//   peak1=G peak2=G    the FP32 limit in GFLOP/s on 1 and 2 threads (the peak lines of
//                      mofb_bench_gemm_peak); measured here (fma_limit.h) when absent
//   only=a,b,loop      which parts to run (default all three)
//   seconds=5          minimum length of one timed repetition of updates
//   reps=3             repetitions; the median is reported
//   min_updates=20     minimum updates per repetition (the reference size needs it)
//   fill=20000         random-policy transitions collected before timing updates
//   threads=1,2        agent thread counts (FbAgent::set_threads, mofb_agent_options
//                      .num_threads) to time the updates with
//   loop_threads=2     agent threads for the whole loop
//   loop_steps=4000    env steps per timed repetition of the whole loop
//   loop_reps=3
//   any hyperparameter name of `mofb pretrain --help`: overrides of the library defaults
//                      (config.h) for every part (batch_size: the whole loop only, (a) and
//                      (b) fix their own), e.g. the 1.0 defaults mix_ratio=0.5
//                      replay_balance=0 absorbing_terminals=0 learning_rate_half_life=0
//   z_dim / f_hidden / b_hidden: architecture overrides for the whole loop
//
// Configurations, on dst-convex's one-hot input (11 x 11 = 121 features, 4 actions), with the
// library's default hyperparameters otherwise (or the overrides):
//   (a) F hidden 256, B hidden 256, d 32, batch 256
//   (b) F hidden 1024, B hidden 526, d 50, batch 1024 (the reference [CA] size; B 526 as the
//       PyTorch anchor ran it, bench/README.md "The PyTorch anchor", so the ratios compare
//       identical computations)
//
// One timed update is exactly what training runs: FbAgent::train_offline, with the agent's
// own threads running fixed chunks of every large product over a single-threaded OpenBLAS
// (core/util/parallel.h), so every thread count gives bit-identical results.
//
// Machine-readable lines start with "RESULT ".
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/env/registry.h"
#include "core/fb/encoder.h"
#include "core/fb/fb_agent.h"
#include "core/fb/hyperparameters.h"
#include "fma_limit.h"

extern "C" {
void openblas_set_num_threads(int num_threads);
int openblas_get_num_threads(void);
char* openblas_get_corename(void);
}

using namespace mofb::core;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Shape {
  const char* name;
  std::size_t f_hidden, b_hidden, z_dim, batch;
};

// Floating-point operations of one update, counted from the layer shapes: 2 M N K per GEMM
// of the forward pass; online networks count forward + backward as 3 x forward (the input
// gradient of the first layer is not computed by the library, so this slightly overcounts
// what runs: the "executed" figure below subtracts it). Element-wise work (LayerNorm, tanh,
// Adam, Polyak) is not counted.
struct FlopCount {
  double f_macs_per_row = 0, b_macs_per_row = 0, first_layer_macs_per_row = 0;
  double online = 0, target = 0, mixing = 0, nxn = 0, total = 0, executed = 0;
};

FlopCount count_flops(std::size_t in, std::size_t actions, const Shape& s, double mix_ratio,
                      TwinReduction reduction) {
  const double n = static_cast<double>(s.batch), d = static_cast<double>(s.z_dim);
  const double h = static_cast<double>(s.f_hidden), hb = static_cast<double>(s.b_hidden);
  const double a = static_cast<double>(actions), x = static_cast<double>(in);
  FlopCount c;
  const double trunk = (x + d) * h + h * h + h * h;
  const double head = h * h + h * d * a;
  c.f_macs_per_row = trunk + 2 * head;
  c.b_macs_per_row = x * hb + hb * hb + hb * d;
  c.first_layer_macs_per_row = (x + d) * h + x * hb;
  // Online: F (trunk + 2 heads) at (s, z) and B at s', forward + backward.
  c.online = 3 * 2 * n * (c.f_macs_per_row + c.b_macs_per_row);
  // Target: F-bar at (s', z) and B-bar at s', forward only.
  c.target = 2 * n * (c.f_macs_per_row + c.b_macs_per_row);
  // Latent mixing: online B of a share mix_ratio of the batch's next observations.
  c.mixing = 2 * (mix_ratio * n) * c.b_macs_per_row;
  // N x N products (2 N^2 d each): T = f-bar B-bar^T (one with the mean reduction, one per
  // head with min); per head M = f B^T, dL/df = G B, dL/dB += G^T f; ortho C = B B^T and
  // 2 H B; plus the d x d covariance B^T B of the diagnostic (2 N d^2).
  const double target_products = reduction == TwinReduction::mean ? 1 : 2;
  c.nxn = (target_products + 2 * 3 + 2) * 2 * n * n * d + 2 * n * d * d;
  c.total = c.online + c.target + c.mixing + c.nxn;
  c.executed = c.total - 2 * n * c.first_layer_macs_per_row;
  return c;
}

FbArchitecture dst_architecture(const Environment& env) {
  FbArchitecture arch;
  arch.encoding = ObsEncoding::one_hot;
  arch.obs_dim = env.spec().obs_dim;
  arch.num_actions = env.spec().num_actions;
  arch.obs_low = env.spec().obs_low;
  arch.obs_high = env.spec().obs_high;
  arch.seed = 0;
  return arch;
}

// The limit when none is given: the FP32 FMA loops of the widest vector unit (fma_limit.h).
double quick_peak(int threads) {
  using mofb_bench::LimitKind;
  const LimitKind kind = mofb_bench::limit_supported(LimitKind::avx512_fma_fp32)
                             ? LimitKind::avx512_fma_fp32
                             : LimitKind::avx2_fma_fp32;
  return mofb_bench::measure_limit(kind, threads, 0.3, 3);
}

struct Options {
  std::map<std::string, std::string> values;
  std::string get(const std::string& key, const std::string& fallback) const {
    const auto it = values.find(key);
    return it == values.end() ? fallback : it->second;
  }
  double num(const std::string& key, double fallback) const {
    const auto it = values.find(key);
    return it == values.end() ? fallback : std::atof(it->second.c_str());
  }
};

// Times updates until `seconds` and `min_updates` are both reached; returns updates/s.
double time_updates(FbAgent& agent, int threads, double seconds, std::uint64_t min_updates) {
  std::uint64_t count = 0;
  agent.set_threads(threads);
  const auto start = Clock::now();
  agent.train_offline(
      ~std::uint64_t{0} >> 1,
      [&](const TrainProgress& p) {
        count = p.chunk_done;
        return !(count >= min_updates && since(start) >= seconds);
      },
      1);
  return static_cast<double>(count) / since(start);
}

// The key=value options that are not the program's own: architecture keys (into *arch, when
// given) and hyperparameter names.
void apply_overrides(const Options& opt, FbArchitecture* arch, FbHyperparameters& hp) {
  for (const auto& [key, value] : opt.values) {
    static const char* ours[] = {"peak1",        "peak2",       "only",     "seconds",
                                 "reps",         "min_updates", "fill",     "threads",
                                 "loop_threads", "loop_steps",  "loop_reps"};
    if (std::find_if(std::begin(ours), std::end(ours), [&](const char* k) { return key == k; }) !=
        std::end(ours)) {
      continue;
    }
    const bool arch_key = key == "z_dim" || key == "f_hidden" || key == "b_hidden";
    if (arch_key && arch == nullptr) continue;
    if (key == "z_dim")
      arch->z_dim = std::stoul(value);
    else if (key == "f_hidden")
      arch->f_hidden = std::stoul(value);
    else if (key == "b_hidden")
      arch->b_hidden = std::stoul(value);
    else
      set_hyperparameter(hp, key, std::stod(value));
  }
}

void run_updates(const Shape& shape, const Options& opt, double peak1, double peak2) {
  auto env = make_builtin("dst-convex", {});
  FbArchitecture arch = dst_architecture(*env);
  arch.z_dim = shape.z_dim;
  arch.f_hidden = shape.f_hidden;
  arch.b_hidden = shape.b_hidden;
  FbHyperparameters hp;
  apply_overrides(opt, nullptr, hp);
  hp.batch_size = shape.batch;
  const auto fill = static_cast<std::uint64_t>(opt.num("fill", 20000));
  hp.random_steps = fill + 1;  // a random-policy collection: no update during the fill
  FbAgent agent(arch, hp, env->spec().reward_dim);
  const std::size_t in = agent.encoder().output_dim();
  const FlopCount flops =
      count_flops(in, arch.num_actions, shape, hp.mix_ratio, hp.target_reduction);
  std::printf(
      "\n== (%s) one-hot %zu inputs, %zu actions, F hidden %zu, B hidden %zu, d %zu, batch %zu "
      "==\n",
      shape.name, in, arch.num_actions, shape.f_hidden, shape.b_hidden, shape.z_dim, shape.batch);
  std::printf("parameters: F trunk %zu, heads 2 x %zu, B %zu\n",
              agent.online().f_trunk.num_parameters(), agent.online().f_heads[0].num_parameters(),
              agent.online().b.num_parameters());
  std::printf(
      "FLOP per update: online fwd+bwd %.3f G, target fwd %.3f G, z mixing %.3f G, NxN %.3f G"
      " = total %.3f GFLOP (executed, without the first layers' unused input gradient: %.3f)\n",
      flops.online / 1e9, flops.target / 1e9, flops.mixing / 1e9, flops.nxn / 1e9,
      flops.total / 1e9, flops.executed / 1e9);
  std::fflush(stdout);
  const auto fill_start = Clock::now();
  agent.train_online(*env, fill, nullptr, 0);
  std::printf("filled the buffer with %zu random-policy transitions in %.2f s\n",
              agent.buffer().size(), since(fill_start));
  const double seconds = opt.num("seconds", 5);
  const int reps = static_cast<int>(opt.num("reps", 3));
  const auto min_updates = static_cast<std::uint64_t>(opt.num("min_updates", 20));
  // Warm-up: workspaces, OpenBLAS buffers, page faults.
  agent.train_offline(3, nullptr, 0);
  std::vector<int> thread_counts;
  {
    const std::string list = opt.get("threads", "1,2") + ",";
    for (std::size_t begin = 0, end; (end = list.find(',', begin)) != std::string::npos;
         begin = end + 1) {
      if (end > begin) thread_counts.push_back(std::atoi(list.substr(begin, end - begin).c_str()));
    }
  }
  for (int threads : thread_counts) {
    std::vector<double> rates;
    for (int r = 0; r < reps; ++r) {
      rates.push_back(time_updates(agent, threads, seconds, min_updates));
      std::printf("  rep %d, %d thread%s: %.2f updates/s\n", r + 1, threads,
                  threads == 1 ? "" : "s", rates.back());
      std::fflush(stdout);
    }
    const double ups = median(rates);
    const double gflops = ups * flops.total / 1e9;
    const double peak = threads == 1 ? peak1 : peak2;
    std::printf(
        "(%s) %d thread%s: %.2f updates/s (median of %d), %.1f GFLOP/s = %.0f%% of the "
        "%d-thread FP32 limit (%.1f), %.0f%% of the 2-thread limit (%.1f)\n",
        shape.name, threads, threads == 1 ? " " : "s", ups, reps, gflops, 100 * gflops / peak,
        threads == 1 ? 1 : 2, peak, 100 * gflops / peak2, peak2);
    std::printf(
        "RESULT impl=libmofb part=%s threads=%d updates_per_s=%.4f gflop_per_update=%.4f "
        "gflops=%.2f peak_same_threads=%.2f peak_2threads=%.2f\n",
        shape.name, threads, ups, flops.total / 1e9, gflops, peak, peak2);
    std::fflush(stdout);
  }
}

void run_loop(const Options& opt) {
  auto env = make_builtin("dst-convex", {});
  FbArchitecture arch = dst_architecture(*env);
  FbHyperparameters hp;
  apply_overrides(opt, &arch, hp);
  FbAgent agent(arch, hp, env->spec().reward_dim);
  agent.set_threads(static_cast<int>(opt.num("loop_threads", 2)));
  std::printf(
      "\n== whole loop (%d threads): train_online on dst-convex, d %zu, F hidden %zu, B hidden "
      "%zu, batch %zu, "
      "1 update per %llu steps, %llu random steps first, epsilon %.2g, z every %llu steps ==\n",
      agent.threads(), arch.z_dim, arch.f_hidden, arch.b_hidden, hp.batch_size,
      (unsigned long long)hp.update_every, (unsigned long long)hp.random_steps, hp.epsilon,
      (unsigned long long)hp.z_resample_every);
  const auto warm_start = Clock::now();
  agent.train_online(*env, hp.random_steps, nullptr, 0);
  const double warm_seconds = since(warm_start);
  std::printf("warm-up (random actions, no updates): %llu steps in %.2f s = %.0f env steps/s\n",
              (unsigned long long)hp.random_steps, warm_seconds, hp.random_steps / warm_seconds);
  const auto steps = static_cast<std::uint64_t>(opt.num("loop_steps", 4000));
  const int reps = static_cast<int>(opt.num("loop_reps", 3));
  std::vector<double> rates;
  double learn_seconds = 0;
  for (int r = 0; r < reps; ++r) {
    const std::uint64_t updates_before = agent.updates();
    const auto start = Clock::now();
    agent.train_online(*env, steps, nullptr, 0);
    const double s = since(start);
    learn_seconds += s;
    rates.push_back(steps / s);
    std::printf("  rep %d: %llu steps, %llu updates in %.2f s = %.1f env steps/s\n", r + 1,
                (unsigned long long)steps, (unsigned long long)(agent.updates() - updates_before),
                s, rates.back());
    std::fflush(stdout);
  }
  const double sps = median(rates);
  const double total_steps = static_cast<double>(hp.random_steps + steps * reps);
  std::printf(
      "whole loop, learning phase: %.1f env steps/s (median of %d x %llu steps); including the "
      "warm-up: %.1f env steps/s over %.0f steps\n",
      sps, reps, (unsigned long long)steps, total_steps / (warm_seconds + learn_seconds),
      total_steps);
  std::printf(
      "RESULT impl=libmofb part=loop env_steps_per_s=%.2f with_warmup_env_steps_per_s=%.2f "
      "z_dim=%zu f_hidden=%zu b_hidden=%zu batch=%zu\n",
      sps, total_steps / (warm_seconds + learn_seconds), arch.z_dim, arch.f_hidden, arch.b_hidden,
      hp.batch_size);
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "expected name=value, got '%s'\n", arg.c_str());
      return 2;
    }
    opt.values[arg.substr(0, eq)] = arg.substr(eq + 1);
  }
  try {
    const std::string only = "," + opt.get("only", "a,b,loop") + ",";
    const bool want_updates =
        only.find(",a,") != std::string::npos || only.find(",b,") != std::string::npos;
    double peak1 = opt.num("peak1", 0), peak2 = opt.num("peak2", 0);
    std::printf("OpenBLAS core %s, default threads %d\n", openblas_get_corename(),
                openblas_get_num_threads());
    if (want_updates && (peak1 <= 0 || peak2 <= 0)) {
      peak1 = quick_peak(1);
      peak2 = quick_peak(2);
      std::printf(
          "FP32 limit measured here (FMA loops): %.1f GFLOP/s (1 thread), %.1f (2 threads)\n",
          peak1, peak2);
    } else if (want_updates) {
      std::printf("FP32 limit given: %.1f GFLOP/s (1 thread), %.1f (2 threads)\n", peak1, peak2);
    }
    const Shape a{"a", 256, 256, 32, 256};
    const Shape b{"b", 1024, 526, 50, 1024};
    if (only.find(",a,") != std::string::npos) run_updates(a, opt, peak1, peak2);
    if (only.find(",b,") != std::string::npos) run_updates(b, opt, peak1, peak2);
    if (only.find(",loop,") != std::string::npos) run_loop(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
