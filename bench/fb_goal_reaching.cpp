// Pretrains an FB agent and prints the goal-reaching table, plus the wall time and throughput
// of the whole pretraining loop. On Deep Sea Treasure: for each treasure, whether
// z = B(treasure) reaches it and in how many steps against the shortest path. On Fruit Tree:
// how many of the leaves z = B(leaf) reaches (every leaf is depth steps away).
//
// Usage: mofb_bench_fb_goal_reaching [env-id] [steps] [seed] [name=value ...]
//   hyperparameter names as in `mofb pretrain --help`; architecture keys: z_dim, f_hidden,
//   b_hidden, encoding (raw|scaled|one_hot), threads (the agent's threads, default 2),
//   dataset=uniform (DST only: every transition 50 times, then `steps` offline updates).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/env/deep_sea_treasure.h"
#include "core/env/fruit_tree.h"
#include "core/env/registry.h"
#include "core/fb/fb_agent.h"
#include "core/fb/goal_reaching.h"
#include "core/fb/hyperparameters.h"

using namespace mofb::core;

int main(int argc, char** argv) {
  const std::string env_id = argc > 1 ? argv[1] : "dst-convex";
  const std::uint64_t steps = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 100000;
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 0;
  auto env = make_builtin(env_id, {});
  FbArchitecture arch;
  arch.obs_dim = env->spec().obs_dim;
  arch.num_actions = env->spec().num_actions;
  arch.obs_low = env->spec().obs_low;
  arch.obs_high = env->spec().obs_high;
  arch.seed = seed;
  FbHyperparameters hp;
  bool uniform_dataset = false;
  int threads = 2;
  for (int i = 4; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto eq = arg.find('=');
    const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
    if (key == "z_dim") arch.z_dim = std::stoul(value);
    else if (key == "f_hidden") arch.f_hidden = std::stoul(value);
    else if (key == "b_hidden") arch.b_hidden = std::stoul(value);
    else if (key == "dataset") uniform_dataset = value == "uniform";
    else if (key == "threads") threads = std::stoi(value);
    else if (key == "encoding") arch.encoding = value == "raw" ? ObsEncoding::raw : value == "scaled" ? ObsEncoding::scaled : ObsEncoding::one_hot;
    else set_hyperparameter(hp, key, std::stod(value));
  }
  FbAgent agent(arch, hp, env->spec().reward_dim);
  agent.set_threads(threads);
  const auto start = std::chrono::steady_clock::now();
  const auto* dst_env = dynamic_cast<const DeepSeaTreasure*>(env.get());
  if (uniform_dataset && dst_env != nullptr) {
    // Perfect coverage: every (sea cell, action) transition, repeated; then `steps` updates.
    // Separates what exploration fails to collect from what the learner fails to learn.
    const DstMap& map = dst_env->map();
    for (int repeat = 0; repeat < 50; ++repeat) {
      for (int r = 0; r < map.rows; ++r) {
        for (int c = 0; c < map.cols; ++c) {
          if (map.is_rock(r, c) || map.treasure_at(r, c) != nullptr) continue;
          for (int a = 0; a < 4; ++a) {
            const int dr[4] = {-1, 1, 0, 0}, dc[4] = {0, 0, -1, 1};
            int nr = r + dr[a], nc = c + dc[a];
            if (nr < 0 || nr >= map.rows || nc < 0 || nc >= map.cols || map.is_rock(nr, nc)) {
              nr = r;
              nc = c;
            }
            const DstTreasure* t = map.treasure_at(nr, nc);
            const double obs[2] = {double(r), double(c)}, next[2] = {double(nr), double(nc)};
            const double reward[2] = {t ? t->value : 0.0, -1.0};
            agent.buffer().add(obs, a, next, t != nullptr, reward);
          }
        }
      }
    }
    agent.train_offline(steps, nullptr, 0);
  } else agent.train_online(*env, steps, [](const TrainProgress& p) {
    std::fprintf(stderr, "\r%9llu steps %8llu updates  offdiag %.4g diag %.4g ortho_err %.3f  %.1fs",
                 (unsigned long long)p.env_steps, (unsigned long long)p.updates, p.loss.fb_offdiag,
                 p.loss.fb_diag, p.loss.ortho_error, p.elapsed_seconds);
    return true;
  }, 10000);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "\n");
  std::printf("%s: %llu env steps, %llu updates in %.1f s (%.0f env steps/s, %.0f updates/s)\n",
              env_id.c_str(), (unsigned long long)steps, (unsigned long long)agent.updates(), seconds,
              steps / seconds, agent.updates() / seconds);
  // Coverage: how often each treasure was entered during collection.
  if (const auto* tree = dynamic_cast<const FruitTree*>(env.get())) {
    std::size_t reached = 0;
    for (std::size_t leaf = 0; leaf < tree->num_leaves(); ++leaf) {
      const std::vector<double> goal = {double(tree->depth()), double(leaf)};
      const GoalOutcome g = reach_goal(agent, *env, goal, 100);
      reached += g.reached && g.steps == static_cast<std::uint64_t>(tree->depth());
    }
    std::printf("leaves reached by their goal latent: %zu/%zu\n", reached, tree->num_leaves());
    return 0;
  }
  const auto* dst = dynamic_cast<const DeepSeaTreasure*>(env.get());
  if (dst == nullptr) return 0;
  int perfect = 0;
  std::printf("%-10s %8s %8s %8s %10s\n", "treasure", "reached", "steps", "shortest", "visits");
  for (const DstTreasure& t : dst->map().treasures) {
    std::size_t visits = 0;
    for (std::size_t i = 0; i < agent.buffer().size(); ++i) {
      const double* o = agent.buffer().next_obs(i);
      if (o[0] == t.row && o[1] == t.col) ++visits;
    }
    const GoalOutcome g = reach_goal(agent, *env, {double(t.row), double(t.col)}, 100);
    const bool shortest = g.reached && g.steps == static_cast<std::uint64_t>(t.shortest_steps);
    perfect += shortest;
    std::printf("%-10g %8s %8llu %8d %10zu%s\n", t.value, g.reached ? "yes" : "no",
                (unsigned long long)g.steps, t.shortest_steps, visits, shortest ? "" : "  <--");
  }
  std::printf("goals reached in their shortest step count: %d/10\n", perfect);
  return 0;
}
