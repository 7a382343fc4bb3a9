// The continuous FB agent (core/actor) on a continuous environment: updates per second of
// pretraining, and the front of its reward-latent policies next to the untrained control.
//
// Usage: mofb_bench_actor_fb [key=value ...]
//   env=mo-mountaincarcontinuous   a built-in with continuous actions
//   steps=20000        reward-free pretraining env steps (the control collects as many, with
//                      no update: the same architecture, seed and weights, untrained networks)
//   seed=0 threads=2
//   z_dim, f_hidden, b_hidden, actor_hidden: architecture overrides
//   batch_size, random_steps, update_every, gamma, learning_rate_{f,b,actor}, tau,
//   exploration_noise, policy_noise, mix_ratio, z_resample_every: hyperparameter overrides
//   weights=11         equally spaced weights over two objectives (w, 1 - w)
//   episodes=5         evaluation episodes per weight (mean discounted return)
//   eval_gamma=0.99    the discount of the reported returns (morl-baselines' protocol)
//   ref=-100,-100      the hypervolume reference point (default: the environment's, else this)
//   coverage=PATH      only describe what a checkpoint's stored transitions cover (the per-step
//                      reward and feature ranges of its sample of up to 10,000), e.g. one of
//                      `mofb-reproduce continuous`'s: where a front stays short, whether the
//                      data ever held fast or high motion decides between exploration and
//                      learning (docs/RESULTS.md)
//
// Each weight's policy is pi(s, z_w) with z_w = the reward latent of w over the agent's buffer
// (ActorFbAgent::reward_latent_for_weights), acting with the actor's mean. Env steps of the
// evaluation are reported with the figures. Machine-readable lines start with "RESULT ".
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/actor/actor_agent.h"
#include "core/actor/actor_checkpoint.h"
#include "core/env/registry.h"
#include "core/io/safetensors.h"
#include "core/pareto/dominance.h"
#include "core/pareto/hypervolume.h"
#ifdef MOFB_BENCH_MUJOCO
#include "task_environment.h"
#endif

using namespace mofb::core;
using Clock = std::chrono::steady_clock;

namespace {

std::map<std::string, std::string> parse(int argc, char** argv) {
  std::map<std::string, std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "expected key=value, got '%s'\n", argv[i]);
      std::exit(2);
    }
    args[arg.substr(0, eq)] = arg.substr(eq + 1);
  }
  return args;
}

std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stod(item));
  return out;
}

struct Evaluation {
  PointSet points{2};
  std::uint64_t env_steps = 0;
};

// Mean discounted return of pi(., z_w) over `episodes` episodes, for each weight.
Evaluation evaluate(const ActorFbAgent& agent, Environment& env, std::size_t weights,
                    std::size_t episodes, double gamma) {
  const EnvSpec& spec = env.spec();
  Evaluation result;
  std::vector<double> obs(spec.obs_dim), action(spec.action_dim), reward(spec.reward_dim),
      z(agent.z_dim());
  ActorFbAgent::QueryWorkspace work;
  for (std::size_t k = 0; k < weights; ++k) {
    const double w0 =
        weights == 1 ? 0.5 : static_cast<double>(k) / static_cast<double>(weights - 1);
    const std::vector<double> w = {w0, 1.0 - w0};
    agent.reward_latent_for_weights(w.data(), z.data());
    std::vector<double> mean(spec.reward_dim, 0.0);
    for (std::size_t e = 0; e < episodes; ++e) {
      env.reset(1000003 * (k + 1) + e, obs.data());
      double discount = 1.0;
      for (;;) {
        agent.act(obs.data(), z.data(), 1, action.data(), work);
        const StepOutcome outcome = env.step_continuous(action.data(), obs.data(), reward.data());
        ++result.env_steps;
        for (std::size_t i = 0; i < spec.reward_dim; ++i) {
          mean[i] += discount * reward[i] / static_cast<double>(episodes);
        }
        discount *= gamma;
        if (outcome.terminated || outcome.truncated) break;
      }
    }
    result.points.push_back(mean.data());
  }
  return result;
}

double expected_utility(const PointSet& points, std::size_t weights) {
  double total = 0;
  for (std::size_t k = 0; k < weights; ++k) {
    const double w0 = static_cast<double>(k) / static_cast<double>(weights - 1);
    double best = -1e300;
    for (std::size_t i = 0; i < points.size(); ++i) {
      best = std::max(best, w0 * points.point(i)[0] + (1 - w0) * points.point(i)[1]);
    }
    total += best;
  }
  return total / static_cast<double>(weights);
}

// A built-in, or with the MuJoCo plugin's tasks compiled in, one of those.
std::unique_ptr<Environment> make_env(const std::string& id) {
#ifdef MOFB_BENCH_MUJOCO
  for (const std::string& task : mofb::mujoco::task_ids()) {
    if (task == id) {
      return std::make_unique<mofb::mujoco::TaskEnvironment>(mofb::mujoco::make_task(id));
    }
  }
#endif
  return make_builtin(id, {});
}

// Per column of `count` rows of `width` values: min, mean and max.
void describe_columns(const char* what, const std::vector<std::string>& names,
                      const std::function<const double*(std::size_t)>& row, std::size_t count,
                      std::size_t width) {
  for (std::size_t j = 0; j < width; ++j) {
    double low = 1e300, high = -1e300, sum = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const double v = row(i)[j];
      low = std::min(low, v);
      high = std::max(high, v);
      sum += v;
    }
    std::printf("RESULT coverage %s=%s min=%.4f mean=%.4f max=%.4f transitions=%zu\n", what,
                j < names.size() ? names[j].c_str() : std::to_string(j).c_str(), low,
                sum / static_cast<double>(count), high, count);
  }
}

int describe_coverage(const std::string& path) {
  const auto agent = actor_agent_from_tensors(io::load_safetensors(path), path);
  const TransitionStore& b = agent->buffer();
  std::printf("%s: %s, %llu env steps, %zu stored transitions kept\n", path.c_str(),
              agent->environment_name().c_str(),
              static_cast<unsigned long long>(agent->env_steps()), b.size());
  describe_columns(
      "reward", agent->objective_names(), [&](std::size_t i) { return b.reward(i); }, b.size(),
      b.reward_dim());
  describe_columns(
      "feature", {}, [&](std::size_t i) { return b.features(i); }, b.size(), b.feature_dim());
  describe_columns(
      "next_obs", {}, [&](std::size_t i) { return b.next_obs(i); }, b.size(),
      std::min<std::size_t>(b.obs_dim(), 2));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  auto args = parse(argc, argv);
  if (args.count("coverage")) return describe_coverage(args["coverage"]);
  const auto get = [&](const std::string& key, const std::string& fallback) {
    const auto it = args.find(key);
    return it == args.end() ? fallback : it->second;
  };
  const std::string id = get("env", "mo-mountaincarcontinuous");
  const auto steps = std::stoull(get("steps", "20000"));
  const auto seed = std::stoull(get("seed", "0"));
  const int threads = std::stoi(get("threads", "2"));
  const auto weights = std::stoul(get("weights", "11"));
  const auto episodes = std::stoul(get("episodes", "5"));
  const double eval_gamma = std::stod(get("eval_gamma", "0.99"));
  auto env = make_env(id);
  if (env->spec().reward_dim != 2) {
    std::fprintf(stderr, "this bench evaluates two objectives; '%s' has %zu\n", id.c_str(),
                 env->spec().reward_dim);
    return 2;
  }
  std::vector<double> ref = env->hypervolume_reference();
  if (ref.empty() || args.count("ref")) ref = numbers(get("ref", "-100,-100"));

  ActorArchitecture arch = actor_architecture_for(env->spec(), seed);
  const auto size_arg = [&](const char* key, std::size_t& field) {
    if (args.count(key)) field = std::stoul(args[key]);
  };
  size_arg("z_dim", arch.z_dim);
  size_arg("f_hidden", arch.f_hidden);
  size_arg("b_hidden", arch.b_hidden);
  size_arg("actor_hidden", arch.actor_hidden);
  ActorHyperparameters hp;
  size_arg("batch_size", hp.batch_size);
  const auto count_arg = [&](const char* key, std::uint64_t& field) {
    if (args.count(key)) field = std::stoull(args[key]);
  };
  count_arg("random_steps", hp.random_steps);
  count_arg("update_every", hp.update_every);
  count_arg("z_resample_every", hp.z_resample_every);
  const auto real_arg = [&](const char* key, double& field) {
    if (args.count(key)) field = std::stod(args[key]);
  };
  real_arg("gamma", hp.gamma);
  real_arg("learning_rate_f", hp.learning_rate_f);
  real_arg("learning_rate_b", hp.learning_rate_b);
  real_arg("learning_rate_actor", hp.learning_rate_actor);
  real_arg("tau", hp.tau);
  real_arg("exploration_noise", hp.exploration_noise);
  real_arg("policy_noise", hp.policy_noise);
  real_arg("mix_ratio", hp.mix_ratio);
  hp.replay_capacity = std::max<std::size_t>(steps, 16);

  std::printf(
      "env %s, %llu reward-free steps, seed %llu, %d threads; d %zu, F %zu, B %zu, actor %zu, "
      "batch %zu, gamma %.3f\n",
      id.c_str(), static_cast<unsigned long long>(steps), static_cast<unsigned long long>(seed),
      threads, arch.z_dim, arch.f_hidden, arch.b_hidden, arch.actor_hidden, hp.batch_size,
      hp.gamma);
  ActorFbAgent agent(arch, hp, env->spec().reward_dim);
  agent.set_threads(threads);
  const auto start = Clock::now();
  agent.train_online(
      *env, steps,
      [&](const TrainProgress& p) {
        std::printf("  %8llu steps, %7llu updates, %6.1f s, FB loss %.4f, actor loss %.4f\n",
                    static_cast<unsigned long long>(p.env_steps),
                    static_cast<unsigned long long>(p.updates), p.elapsed_seconds, p.loss.total(),
                    p.actor_loss);
        std::fflush(stdout);
        return true;
      },
      std::max<std::uint64_t>(steps / 10, 1));
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("RESULT pretrain seconds=%.1f updates=%llu updates_per_s=%.1f\n", seconds,
              static_cast<unsigned long long>(agent.updates()),
              static_cast<double>(agent.updates()) / seconds);

  ActorHyperparameters control_hp = hp;
  control_hp.update_every = steps + 1;  // collects the same number of steps, never updates
  ActorFbAgent control(arch, control_hp, env->spec().reward_dim);
  control.set_threads(threads);
  auto control_env = make_env(id);
  control.train_online(*control_env, steps, nullptr, 0);

  for (const auto& [name, who] :
       {std::pair<const char*, const ActorFbAgent*>{"pretrained", &agent}, {"control", &control}}) {
    Evaluation eval = evaluate(*who, *env, weights, episodes, eval_gamma);
    const PointSet front = nondominated(eval.points);
    std::printf("%s: %zu weights x %zu episodes (%llu env steps)\n", name, weights, episodes,
                static_cast<unsigned long long>(eval.env_steps));
    for (std::size_t i = 0; i < eval.points.size(); ++i) {
      std::printf("  w0 %.2f: (%.2f, %.2f)\n",
                  weights == 1 ? 0.5 : static_cast<double>(i) / static_cast<double>(weights - 1),
                  eval.points.point(i)[0], eval.points.point(i)[1]);
    }
    std::printf(
        "RESULT %s hypervolume=%.1f eum=%.3f front_points=%zu eval_env_steps=%llu "
        "ref=%.1f,%.1f\n",
        name, hypervolume(front, ref), expected_utility(eval.points, 50 > weights ? weights : 50),
        front.size(), static_cast<unsigned long long>(eval.env_steps), ref[0], ref[1]);
  }
  return 0;
}
