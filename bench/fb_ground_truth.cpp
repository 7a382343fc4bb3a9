// Pretrains an FB agent on a small deterministic environment and compares what it learned with
// the exact answer (src/core/analysis/): for every goal (the terminal states by default: DST's
// treasures, Fruit Tree's leaves), whether z = B(goal) reaches it by its shortest path, whether
// exact planning on the agent's implied reward would, how blurred B is around it, and, per
// shortest distance, the learned goal-slice measure F(s,a,z_g)^T B(g) rho(g) against the exact
// measure of the agent's own policy and the optimal one.
//
// It replaces the earlier goal-reaching table: "steps"/"short" per goal is that table, and
// "visits" the number of collected transitions that entered the goal (coverage).
//
// Usage: mofb_bench_fb_ground_truth [env-id] [steps] [seed] [name=value ...]
//   hyperparameter names as in `mofb pretrain --help`; architecture keys z_dim, f_hidden,
//   b_hidden, encoding (raw|scaled|one_hot); threads (the agent's, default 1);
//   dataset=uniform (every (state, action) of the exact model `repeats` times, default 50,
//   then `steps` offline updates), dataset=walks (as many transitions as uniform's, in uniform
//   random walks of up to walk_length steps, default 100, each from a non-terminal state drawn
//   uniformly: episodes for hindsight goals, then `steps` offline updates) or online (default:
//   `steps` env steps);
//   every=N (a summary line every N steps or updates; default steps / 10);
//   variant=ca|at (the [AT] network variant: no LayerNorm, unnormalised B, one F head);
//   goals=terminal|all; agent=PATH diagnoses a checkpoint instead of training (steps and
//   the training keys are then ignored; rho comes from the transitions it keeps);
//   save=PATH writes the trained agent's checkpoint (for agent=PATH later);
//   waypoints=H also reaches each goal through waypoints (analysis/waypoints.h): hops of at
//   most H steps as the learned measure estimates them, over the replayed non-terminal states,
//   optionally (hazard=R > 0; default 0, measured to hurt: docs/fb-training.md) refusing hops
//   whose policy's measure of another goal exceeds R times its measure of the waypoint.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "core/analysis/fb_ground_truth.h"
#include "core/analysis/waypoints.h"
#include "core/env/registry.h"
#include "core/fb/checkpoint.h"
#include "core/fb/fb_agent.h"
#include "core/fb/hyperparameters.h"

using namespace mofb::core;

namespace {

void print_summary(const char* unit, std::uint64_t done, const FbAgent& agent,
                   const GroundTruthReport& r, double seconds) {
  double accuracy = 0, bleed = 0;
  for (const GoalDiagnosis& g : r.goals) {
    accuracy += g.policy_accuracy;
    bleed = std::max(bleed, g.bleed);
  }
  accuracy /= static_cast<double>(r.goals.size());
  std::printf(
      "%9llu %s  %7llu updates  shortest %2zu/%zu  planning %2zu/%zu  policy-acc %.3f  "
      "max-bleed %.3f  %.0fs\n",
      (unsigned long long)done, unit, (unsigned long long)agent.updates(), r.shortest,
      r.goals.size(), r.planning_shortest, r.goals.size(), accuracy, bleed, seconds);
  std::fflush(stdout);
}

void print_report(const GroundTruthReport& r, const TabularModel& model, const FbAgent& agent) {
  // Coverage: how many buffer transitions enter each state (rho is flattened by replay_balance).
  std::vector<std::size_t> visits(model.num_states(), 0);
  for (std::size_t i = 0; i < agent.buffer().size(); ++i) {
    if (const auto s = model.find(agent.buffer().next_obs(i))) ++visits[*s];
  }
  std::printf("\nper goal (gamma %.3g; measures at the start state, optimal first action):\n",
              r.gamma);
  std::printf("%-14s %5s %7s %8s %6s %5s %8s %7s %8s %9s %8s %8s\n", "goal", "dist", "visits",
              "rho", "steps", "short", "planning", "bleed", "pol-acc", "learned", "exact",
              "optimal");
  for (const GoalDiagnosis& g : r.goals) {
    std::string name;
    for (double v : model.observations[g.goal])
      name += (name.empty() ? "(" : ",") + std::to_string(static_cast<long long>(v));
    name += ")";
    std::printf("%-14s %5d %7zu %8.5f %6d %5s %8s %7.3f %8.3f %9.4f %8.4f %8.4f\n", name.c_str(),
                g.distance, visits[g.goal], g.rho, g.steps, g.shortest ? "yes" : "no",
                g.planning_shortest ? "yes" : "no", g.bleed, g.policy_accuracy, g.start_learned,
                g.start_exact, g.start_optimal);
  }
  std::printf(
      "\nper shortest distance (means over (state, goal) pairs; measures at the optimal "
      "action):\n");
  std::printf("%5s %6s %8s %9s %9s %9s %9s %9s %10s %10s\n", "dist", "pairs", "pol-acc", "optimal",
              "learned", "other-z", "exact", "opt-gap", "rms-exact", "rms-opt");
  for (const DistanceDiagnosis& d : r.by_distance) {
    std::printf("%5d %6zu %8.3f %9.4f %9.4f %9.4f %9.4f %9.4f %10.4f %10.4f\n", d.distance, d.pairs,
                d.policy_accuracy, d.optimal, d.learned, d.learned_other_latents, d.exact,
                d.optimal_gap, d.rms_vs_exact, d.rms_vs_optimal);
  }
}

// For each goal not reached by its shortest path: the first state on the greedy path from the
// start whose action is not optimal, with every action's learned measure of the goal
// F(s, a, z_g)^T B(g) rho(g) against the optimal one.
void print_first_mistakes(const FbAgent& agent, const TabularModel& environment,
                          const GroundTruthReport& r, const std::vector<double>& rho) {
  TabularModel model = environment;
  model.absorbing = agent.hyperparameters().absorbing_terminals;
  const std::size_t S = model.num_states(), A = model.num_actions, d = agent.z_dim();
  const Eigen::MatrixXd star = optimal_goal_measure(model, r.gamma);
  std::vector<double> z(d), f(d * A);
  bool header = false;
  for (const GoalDiagnosis& g : r.goals) {
    if (g.shortest) continue;
    agent.embed(model.observations[g.goal].data(), 1, z.data());
    std::vector<double> goal_b = z;
    std::size_t s = model.start;
    for (std::size_t step = 0; step < S && !model.terminal[s]; ++step) {
      int action = 0;
      agent.greedy_actions(model.observations[s].data(), z.data(), 1, &action);
      double best = 0;
      for (std::size_t a = 0; a < A; ++a)
        best = std::max(
            best, star(static_cast<Eigen::Index>(s * A + a), static_cast<Eigen::Index>(g.goal)));
      if (star(static_cast<Eigen::Index>(s * A + action), static_cast<Eigen::Index>(g.goal)) <
          best - 1e-9) {
        if (!header)
          std::printf(
              "\nfirst mistake on the greedy path of each goal missed (learned / optimal measure "
              "per action):\n");
        header = true;
        agent.forward_measure(model.observations[s].data(), z.data(), 1, f.data());
        std::printf("goal (%g,%g) at (%g,%g), step %zu, took %d:", model.observations[g.goal][0],
                    model.observations[g.goal][1], model.observations[s][0],
                    model.observations[s][1], step, action);
        for (std::size_t a = 0; a < A; ++a) {
          double m = 0;
          for (std::size_t c = 0; c < d; ++c) m += f[c * A + a] * goal_b[c];
          std::printf(
              "  a%zu %.3f/%.3f", a, m * rho[g.goal],
              star(static_cast<Eigen::Index>(s * A + a), static_cast<Eigen::Index>(g.goal)));
        }
        std::printf("\n");
        break;
      }
      s = model.successor(s, static_cast<std::size_t>(action));
    }
  }
}

// Uniform random walks on the exact model, each from a non-terminal state drawn uniformly, up
// to walk_length steps (cut there: truncated) or a terminal state; as many transitions as the
// uniform dataset's `repeats` copies of every (state, action). Unlike that dataset they form
// episodes, which hindsight goals and multi-step targets need. [AT] collected its maze data
// this way (docs/fb-training.md, "The deciding experiment").
void add_random_walks(FbAgent& agent, const TabularModel& model, int repeats, int walk_length) {
  std::vector<std::size_t> starts;
  for (std::size_t s = 0; s < model.num_states(); ++s)
    if (!model.terminal[s]) starts.push_back(s);
  const std::size_t total = static_cast<std::size_t>(repeats) * starts.size() * model.num_actions;
  RandomStream stream(agent.architecture().seed, kPurposeCollection, 1);
  std::size_t added = 0;
  while (added < total) {
    std::size_t s = starts[static_cast<std::size_t>(stream.below(starts.size()))];
    std::uint64_t previous = ReplayBuffer::kNoPrevious;
    for (int step = 0; step < walk_length && added < total; ++step) {
      const auto a = static_cast<std::size_t>(stream.below(model.num_actions));
      const std::size_t i = s * model.num_actions + a;
      const std::size_t next = model.next[i];
      const bool last = step + 1 == walk_length || added + 1 == total;
      const EpisodeEnd end = model.ends[i] != 0 ? EpisodeEnd::terminal
                             : last             ? EpisodeEnd::truncated
                                                : EpisodeEnd::none;
      previous = agent.buffer().add(model.observations[s].data(), static_cast<int>(a),
                                    model.observations[next].data(), end,
                                    model.reward.data() + i * model.reward_dim, previous);
      ++added;
      if (end == EpisodeEnd::terminal) break;
      s = next;
    }
  }
}

// Each goal through waypoints: the route over the replayed non-terminal states (and the start)
// whose hops the learned measure estimates at <= max_hop steps, each hop followed greedily for
// at most twice its estimate plus 2 steps.
struct WaypointSummary {
  std::size_t reached = 0, shortest = 0;              // open loop: the route planned at the start
  std::size_t replanned = 0, replanned_shortest = 0;  // closed loop: replanned at every step
};

// Each goal through waypoints, over the start, the replayed non-terminal states and the goals
// (a goal is never a waypoint: it ends the episode), with hops of at most max_hop steps as the
// learned measure estimates them: open loop (the route planned at the start, each hop followed
// greedily for at most twice its estimate plus 2 steps) and closed loop (replanned after every
// hop, at most 3 x the number of states steps). Prints the table when `verbose`.
WaypointSummary reach_through_waypoints(const FbAgent& agent, const TabularModel& model,
                                        const GroundTruthReport& r, const std::vector<double>& rho,
                                        double max_hop, double hazard_ratio, bool verbose) {
  std::vector<std::size_t> nodes = {model.start};
  for (std::size_t s = 0; s < model.num_states(); ++s)
    if (s != model.start && !model.terminal[s] && rho[s] > 0) nodes.push_back(s);
  std::vector<char> passable(nodes.size(), 1);
  for (const GoalDiagnosis& g : r.goals) {
    if (std::find(nodes.begin(), nodes.end(), g.goal) != nodes.end()) continue;
    nodes.push_back(g.goal);
    passable.push_back(0);
  }
  std::vector<double> obs;
  for (std::size_t s : nodes)
    obs.insert(obs.end(), model.observations[s].begin(), model.observations[s].end());
  std::vector<char> hazards(passable.size());
  for (std::size_t k = 0; k < hazards.size(); ++k) hazards[k] = !passable[k];
  const std::vector<double> steps = learned_steps(
      agent, obs, nodes.size(), r.gamma, hazard_ratio > 0 ? &hazards : nullptr, hazard_ratio);
  WaypointSummary summary;
  if (verbose) {
    std::printf("\nwaypoints (hops <= %g estimated steps, over %zu states):\n", max_hop,
                nodes.size());
    std::printf("%-14s %5s %6s %5s %7s %7s %7s %9s %7s\n", "goal", "dist", "direct", "hops",
                "reached", "steps", "missed", "replanned", "steps");
  }
  for (const GoalDiagnosis& g : r.goals) {
    const auto goal_node =
        static_cast<std::size_t>(std::find(nodes.begin(), nodes.end(), g.goal) - nodes.begin());
    const std::vector<std::size_t> route =
        waypoint_route(steps, nodes.size(), 0, goal_node, max_hop, &passable);
    std::vector<std::size_t> route_states;
    std::vector<int> budget;
    std::size_t from = 0;
    for (std::size_t node : route) {
      route_states.push_back(nodes[node]);
      budget.push_back(2 * static_cast<int>(std::ceil(steps[from * nodes.size() + node])) + 2);
      from = node;
    }
    const ChainResult chain = follow_route(agent, model, model.start, route_states, budget);
    if (verbose && std::getenv("MOFB_BENCH_ROUTES")) {
      std::printf("route to (%g,%g):", model.observations[g.goal][0],
                  model.observations[g.goal][1]);
      for (std::size_t k = 0; k < route_states.size(); ++k)
        std::printf(" (%g,%g)[%d]", model.observations[route_states[k]][0],
                    model.observations[route_states[k]][1], budget[k]);
      std::printf("\n");
    }
    const ChainResult loop = follow_replanning(agent, model, nodes, steps, 0, goal_node, max_hop,
                                               3 * static_cast<int>(model.num_states()), &passable);
    summary.reached += chain.reached;
    summary.shortest += chain.reached && chain.steps == g.distance;
    summary.replanned += loop.reached;
    summary.replanned_shortest += loop.reached && loop.steps == g.distance;
    if (verbose)
      std::printf("(%g,%g)%*s %5d %6s %5zu %7s %7d %7zu %9s %7d\n", model.observations[g.goal][0],
                  model.observations[g.goal][1], 6, "", g.distance, g.shortest ? "short" : "no",
                  chain.hops, chain.reached ? "yes" : "no", chain.steps, chain.missed,
                  loop.reached ? "yes" : "no", loop.steps);
  }
  return summary;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string env_id = argc > 1 ? argv[1] : "dst-convex";
  const std::uint64_t steps = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 20000;
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 0;
  try {
    auto env = make_builtin(env_id, {});
    const TabularModel model = tabulate(*env);
    FbArchitecture arch;
    arch.obs_dim = env->spec().obs_dim;
    arch.num_actions = env->spec().num_actions;
    arch.obs_low = env->spec().obs_low;
    arch.obs_high = env->spec().obs_high;
    arch.seed = seed;
    FbHyperparameters hp;
    std::string dataset = "online";
    bool all_goals = false;
    int threads = 1, repeats = 50, walk_length = 100;
    double waypoint_hop = 0, hazard_ratio = 0;
    std::string checkpoint, save_path;
    std::uint64_t every = steps / 10;
    for (int i = 4; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto eq = arg.find('=');
      const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
      if (key == "z_dim")
        arch.z_dim = std::stoul(value);
      else if (key == "f_hidden")
        arch.f_hidden = std::stoul(value);
      else if (key == "b_hidden")
        arch.b_hidden = std::stoul(value);
      else if (key == "dataset") {
        dataset = value;
        if (dataset != "online" && dataset != "uniform" && dataset != "walks")
          throw std::invalid_argument("dataset must be online, uniform or walks, not " + value);
      } else if (key == "repeats")
        repeats = std::stoi(value);
      else if (key == "walk_length")
        walk_length = std::stoi(value);
      else if (key == "waypoints")
        waypoint_hop = std::stod(value);
      else if (key == "hazard")
        hazard_ratio = std::stod(value);
      else if (key == "threads")
        threads = std::stoi(value);
      else if (key == "every")
        every = std::stoull(value);
      else if (key == "goals")
        all_goals = value == "all";
      else if (key == "agent")
        checkpoint = value;
      else if (key == "save")
        save_path = value;
      else if (key == "variant") {
        // at: the [AT] network variant (no LayerNorm, unnormalised B, one F head).
        const bool ca = value != "at";
        arch.layer_norm = arch.normalize_b = arch.twin_heads = ca;
      } else if (key == "encoding") {
        arch.encoding = value == "raw"      ? ObsEncoding::raw
                        : value == "scaled" ? ObsEncoding::scaled
                                            : ObsEncoding::one_hot;
      } else
        set_hyperparameter(hp, key, std::stod(value));
    }
    std::vector<std::size_t> goals;
    for (std::size_t s = 0; s < model.num_states(); ++s) {
      if ((all_goals && s != model.start) || model.terminal[s]) goals.push_back(s);
    }
    std::printf(
        "%s: %zu states (%zu terminal), %zu goals\n", env_id.c_str(), model.num_states(),
        [&] {
          std::size_t t = 0;
          for (auto x : model.terminal) t += x;
          return t;
        }(),
        goals.size());
    std::unique_ptr<FbAgent> owned =
        checkpoint.empty() ? std::make_unique<FbAgent>(arch, hp, env->spec().reward_dim)
                           : load_agent(checkpoint);
    FbAgent& agent = *owned;
    agent.set_threads(threads);
    const bool offline = dataset != "online";
    const auto start = std::chrono::steady_clock::now();
    auto seconds = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    auto summarise = [&](const char* unit, std::uint64_t done) {
      const GroundTruthReport r =
          diagnose_goal_latents(agent, model, goals, replay_state_distribution(agent, model));
      print_summary(unit, done, agent, r, seconds());
    };
    const ProgressFn progress = [&](const TrainProgress& p) {
      summarise(offline ? "updates" : "steps", p.chunk_done);
      std::printf(
          "          loss: offdiag %.4g diag %.4g q %.4g ortho_err %.3f later steps/row %.3f\n",
          p.loss.fb_offdiag, p.loss.fb_diag, p.loss.q_loss, p.loss.ortho_error, p.loss.later_steps);
      return true;
    };
    if (!checkpoint.empty()) {
      std::printf("%s: %llu env steps, %llu updates\n", checkpoint.c_str(),
                  (unsigned long long)agent.env_steps(), (unsigned long long)agent.updates());
    } else if (dataset == "uniform") {
      // Perfect coverage: every (non-terminal state, action) of the exact model, repeated.
      // Separates what exploration fails to collect from what the learner fails to learn.
      for (int repeat = 0; repeat < repeats; ++repeat) {
        for (std::size_t s = 0; s < model.num_states(); ++s) {
          if (model.terminal[s]) continue;
          for (std::size_t a = 0; a < model.num_actions; ++a) {
            const std::size_t i = s * model.num_actions + a;
            agent.buffer().add(model.observations[s].data(), static_cast<int>(a),
                               model.observations[model.next[i]].data(), model.ends[i] != 0,
                               model.reward.data() + i * model.reward_dim);
          }
        }
      }
      agent.train_offline(steps, progress, every);
    } else if (dataset == "walks") {
      add_random_walks(agent, model, repeats, walk_length);
      agent.train_offline(steps, progress, every);
    } else {
      agent.train_online(*env, steps, progress, every);
    }
    if (!save_path.empty()) save_agent(save_path, agent, "bench");
    const GroundTruthReport r =
        diagnose_goal_latents(agent, model, goals, replay_state_distribution(agent, model));
    std::printf("\n%s: %llu %s, %llu updates in %.1f s\n", env_id.c_str(),
                (unsigned long long)steps, offline ? "offline updates" : "env steps",
                (unsigned long long)agent.updates(), seconds());
    print_report(r, model, agent);
    print_first_mistakes(agent, model, r, replay_state_distribution(agent, model));
    WaypointSummary waypoints;
    if (waypoint_hop > 0) {
      waypoints = reach_through_waypoints(agent, model, r, replay_state_distribution(agent, model),
                                          waypoint_hop, hazard_ratio, true);
      std::printf(
          "goals reached through waypoints: %zu/%zu (%zu by a shortest path), replanning at "
          "every waypoint %zu/%zu (%zu); z = B(goal) directly: %zu/%zu by a shortest path\n",
          waypoints.reached, r.goals.size(), waypoints.shortest, waypoints.replanned,
          r.goals.size(), waypoints.replanned_shortest, r.shortest, r.goals.size());
    }
    std::printf(
        "\ngoals reached by their shortest path: %zu/%zu (exact planning on the implied "
        "reward: %zu/%zu)\n",
        r.shortest, r.goals.size(), r.planning_shortest, r.goals.size());
    // The untrained-network control: the same architecture and seed, no training.
    const FbAgent control(agent.architecture(), agent.hyperparameters(), env->spec().reward_dim);
    const GroundTruthReport c =
        diagnose_goal_latents(control, model, goals, replay_state_distribution(control, model));
    double accuracy = 0;
    for (const GoalDiagnosis& g : c.goals)
      accuracy += g.policy_accuracy / static_cast<double>(c.goals.size());
    std::printf(
        "untrained control (same architecture and seed): %zu/%zu goals, policy optimal %.3f\n",
        c.shortest, c.goals.size(), accuracy);
    if (waypoint_hop > 0) {
      // The control plans over the same states (the trained agent's replay distribution).
      const WaypointSummary w =
          reach_through_waypoints(control, model, c, replay_state_distribution(agent, model),
                                  waypoint_hop, hazard_ratio, false);
      std::printf(
          "untrained control through waypoints: %zu/%zu (%zu by a shortest path), replanning "
          "%zu/%zu (%zu)\n",
          w.reached, c.goals.size(), w.shortest, w.replanned, c.goals.size(), w.replanned_shortest);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
