// Waypoint candidates at extraction (core/extract/waypoints.h): rollouts that follow a route hop
// by hop (switching on entering a waypoint or on a spent budget), pool rollouts with restarts,
// and the job's composite candidates (late binding, determinism, validation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cached_agent.h"
#include "core/env/registry.h"
#include "core/extract/candidates.h"
#include "core/extract/job.h"
#include "core/extract/rollouts.h"
#include "core/extract/waypoints.h"
#include "core/pareto/weights.h"
#include "core/util/random.h"
#include "corridor_env.h"
#include "env_architecture.h"

namespace mofb::core {
namespace {

std::unique_ptr<Environment> maze(const std::string& id = "maze-8x8-k2-s1") {
  BuiltinOptions options;
  options.max_steps = 60;
  return make_builtin(id, options);
}

std::vector<double> sphere_latent(std::size_t d, std::uint64_t index) {
  RandomStream stream(99, kPurposeGaussianCandidate, index);
  std::vector<double> z(d);
  double norm = 0;
  for (double& v : z) {
    v = stream.normal();
    norm += v * v;
  }
  for (double& v : z) v *= std::sqrt(static_cast<double>(d)) / std::sqrt(norm);
  return z;
}

struct HandRollout {
  std::vector<double> returns;
  std::uint64_t steps = 0;
  std::size_t switches_on_entry = 0;
};

// The route's semantics written out for one episode on one environment: the hop's latent until
// the observation enters its waypoint or its budget is spent, then the next; the final latent
// to the end of the episode.
HandRollout follow_by_hand(const FbAgent& agent, Environment& env, const CandidateRoute& route,
                           const std::vector<double>& z, std::uint64_t horizon,
                           std::uint64_t reset_seed) {
  const std::size_t obs_dim = env.spec().obs_dim, d = agent.z_dim();
  HandRollout out;
  out.returns.assign(env.spec().reward_dim, 0.0);
  std::vector<double> obs(obs_dim), reward(env.spec().reward_dim);
  env.reset(reset_seed, obs.data());
  std::size_t hop = 0;
  std::uint64_t on_hop = 0;
  for (std::uint64_t t = 0; t < horizon; ++t) {
    const double* latent = hop < route.hops() ? route.latents.data() + hop * d : z.data();
    int action = 0;
    agent.greedy_actions(obs.data(), latent, 1, &action);
    const StepOutcome outcome = env.step(action, obs.data(), reward.data());
    for (std::size_t j = 0; j < reward.size(); ++j) out.returns[j] += reward[j];
    ++out.steps;
    if (hop < route.hops()) {
      ++on_hop;
      const bool entered =
          std::equal(obs.begin(), obs.end(), route.waypoints.begin() + hop * obs_dim);
      if (entered || on_hop >= route.budgets[hop]) {
        out.switches_on_entry += entered;
        ++hop;
        on_hop = 0;
      }
    }
    if (outcome.terminated || outcome.truncated) break;
  }
  return out;
}

TEST(WaypointRollouts, FollowARouteHopByHopAsWrittenOut) {
  auto env = maze();
  const FbAgent agent(architecture_for(*env, 16, 32, 7), FbHyperparameters{}, 1);
  const std::size_t d = agent.z_dim(), obs_dim = env->spec().obs_dim;
  const std::size_t rd = env->spec().reward_dim;
  RolloutSpec spec;
  spec.horizon = 60;
  spec.seed = 5;
  const std::uint64_t reset_seed = RandomStream(spec.seed, kPurposeEpisodeSeed, 0).next_u64();
  // The observation pi_{z1} enters after its first step, which must not end the episode: a
  // waypoint entered on the first hop.
  std::vector<double> z1, first(obs_dim), reward(rd);
  for (std::uint64_t k = 10; z1.empty(); ++k) {
    const std::vector<double> candidate = sphere_latent(d, k);
    env->reset(reset_seed, first.data());
    int action = 0;
    agent.greedy_actions(first.data(), candidate.data(), 1, &action);
    const StepOutcome outcome = env->step(action, first.data(), reward.data());
    if (!outcome.terminated && !outcome.truncated) z1 = candidate;
  }
  const std::vector<double> z2 = sphere_latent(d, 2), z3 = sphere_latent(d, 3);
  CandidateRoute entered{z1, first, {50}};
  // A waypoint never entered (off the grid): its hop ends on its budget of 3 steps; the second
  // hop ends on entering `first` again or after 4 steps.
  CandidateRoute budgeted{z1, std::vector<double>(obs_dim, -7.0), {3}};
  budgeted.latents.insert(budgeted.latents.end(), z3.begin(), z3.end());
  budgeted.waypoints.insert(budgeted.waypoints.end(), first.begin(), first.end());
  budgeted.budgets.push_back(4);
  const CandidateRoute plain;
  const std::vector<const CandidateRoute*> routes = {&plain, &entered, &budgeted, nullptr};
  std::vector<double> z = z2;
  for (int k = 0; k < 3; ++k) z.insert(z.end(), z2.begin(), z2.end());
  const auto policies = policies_of(agent);
  const RolloutEngine engine(*policies, *env, 1, nullptr);
  const RolloutReturns out = engine.evaluate(z.data(), 4, spec, nullptr, &routes);
  const RolloutReturns without = engine.evaluate(z.data(), 4, spec, nullptr);
  for (std::size_t i = 0; i < 4; ++i) {
    const CandidateRoute& route = routes[i] != nullptr ? *routes[i] : plain;
    auto copy = env->clone();
    const HandRollout hand = follow_by_hand(agent, *copy, route, z2, spec.horizon, reset_seed);
    SCOPED_TRACE("candidate " + std::to_string(i));
    EXPECT_EQ(out.candidate_steps[i], hand.steps);
    EXPECT_EQ(std::vector<double>(out.undiscounted.begin() + i * rd,
                                  out.undiscounted.begin() + (i + 1) * rd),
              hand.returns);
    if (i == 1) {
      EXPECT_EQ(hand.switches_on_entry, 1u);
    }
    if (i == 2) {
      EXPECT_EQ(hand.switches_on_entry, 0u);
    }
  }
  // Where each left its route: the plain ones have no hop, the entered one none missed, the
  // budgeted one its first (the waypoint off the grid).
  EXPECT_EQ(out.missed_hop, (std::vector<std::size_t>{0, 1, 0, 0}));
  // Plain candidates (an empty route, no route) roll out as without routes.
  for (std::size_t i : {0u, 3u}) {
    EXPECT_EQ(out.candidate_steps[i], without.candidate_steps[i]);
    EXPECT_EQ(out.undiscounted[i * rd], without.undiscounted[i * rd]);
  }
  // The composites follow other policies than pi_{z2} alone for a while: different paths.
  EXPECT_TRUE(out.candidate_steps[1] != without.candidate_steps[1] ||
              out.candidate_steps[2] != without.candidate_steps[2]);
}

TEST(WaypointRollouts, RadiusEntersNearbyObservations) {
  const double obs[2] = {1.0, 2.0}, near[2] = {1.0, 2.5}, far[2] = {3.0, 2.0};
  EXPECT_TRUE(enters_waypoint(obs, obs, 2, 0.0));
  EXPECT_FALSE(enters_waypoint(obs, near, 2, 0.0));
  EXPECT_TRUE(enters_waypoint(obs, near, 2, 0.5));
  EXPECT_FALSE(enters_waypoint(obs, far, 2, 1.9));
  EXPECT_TRUE(enters_waypoint(obs, far, 2, 2.0));
}

TEST(PoolRestarts, ReachMoreCellsAndNeedADeterministicEnvironment) {
  auto env = maze("maze-16x16-k2-s1");
  const FbAgent agent(architecture_for(*env, 16, 32, 7), FbHyperparameters{}, 1);
  PoolSpec spec;
  spec.episodes = 48;
  spec.horizon = 40;
  spec.epsilon = 1.0;  // random walks: what the restarts add is where they start
  const PoolData plain = collect_pool(*policies_of(agent), *env, spec);
  spec.restart_ratio = 0.8;
  const PoolData restarts = collect_pool(*policies_of(agent), *env, spec);
  const std::size_t plain_cells = plain.distinct_obs.size() / plain.obs_dim;
  const std::size_t restart_cells = restarts.distinct_obs.size() / restarts.obs_dim;
  std::cout << "[ pool ] distinct observations of 48 random walks: " << plain_cells << " without, "
            << restart_cells << " with restarts\n";
  EXPECT_GT(restart_cells, plain_cells * 3 / 2);
  EXPECT_EQ(restarts.terminal.size(), restart_cells);
  EXPECT_EQ(restarts.start_obs, plain.start_obs);
  // The replayed steps are real ones: counted and stored.
  EXPECT_EQ(restarts.next_obs.size(), restarts.env_steps * restarts.obs_dim);

  Corridor slippery(5, /*deterministic=*/false);
  const FbAgent corridor_agent(architecture_for(slippery, 8, 16), FbHyperparameters{}, 1);
  try {
    collect_pool(*policies_of(corridor_agent), slippery, spec);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::not_supported);
  }
}

TEST(PoolRestarts, MarkTerminalObservations) {
  Corridor corridor(4);
  const FbAgent agent(architecture_for(corridor, 8, 16), FbHyperparameters{}, 1);
  PoolSpec spec;
  spec.episodes = 8;
  spec.horizon = 30;
  spec.epsilon = 1.0;
  const PoolData pool = collect_pool(*policies_of(agent), corridor, spec);
  for (std::size_t k = 0; k < pool.terminal.size(); ++k)
    EXPECT_EQ(pool.terminal[k] != 0, pool.distinct_obs[k] == 3.0)
        << "cell " << pool.distinct_obs[k];
}

// A briefly trained agent of the 8x8 maze, built once per build (training dominates the tests'
// cost; cached_agent.h).
const FbAgent& maze_agent() {
  static const std::unique_ptr<FbAgent> agent = cached_agent("maze-4000", [] {
    auto env = maze();
    FbHyperparameters hp;
    hp.batch_size = 64;
    hp.random_steps = 500;
    hp.restart_ratio = 0.5;
    auto a =
        std::make_unique<FbAgent>(architecture_for(*env, 32, 64, 3), hp, env->spec().reward_dim);
    a->train_online(*env, 4000, nullptr, 0);
    return a;
  });
  return *agent;
}

ExtractionConfig waypoint_config(int threads = 1) {
  ExtractionConfig c;
  c.strategy = CandidateStrategy::pool_only;
  c.pool.episodes = 24;
  c.pool.restart_ratio = 0.5;
  c.waypoints.max_hop = 2.0;
  c.threads = threads;
  c.seed = 4;
  return c;
}

TEST(WaypointCandidates, RouteThroughPoolObservationsAndBindLate) {
  auto env = maze();
  ExtractionJob job(maze_agent(), *env, waypoint_config());
  job.set_weights(simplex_lattice(env->spec().reward_dim, 3));
  job.run(nullptr);
  ASSERT_GT(job.num_route_candidates(), 0u);
  EXPECT_EQ(job.num_candidates(), job.num_pool_candidates() + job.num_route_candidates());
  const auto& r = job.results();
  ASSERT_EQ(r.routes.size(), r.selected.size());
  const std::size_t d = job.z_dim();
  for (std::size_t w = 0; w < r.routes.size(); ++w) {
    const CandidateRoute& route = r.routes[w];
    EXPECT_EQ(route.latents.size(), route.hops() * d);
    EXPECT_EQ(route.waypoints.size(), route.hops() * env->spec().obs_dim);
    for (std::uint64_t b : route.budgets) EXPECT_GE(b, 2u);
  }
  // A selection's route, followed by hand on the environment, gives the return the job reports:
  // what a user needs to run the same policy.
  const std::uint64_t reset_seed =
      RandomStream(waypoint_config().seed, kPurposeEpisodeSeed, 0).next_u64();
  std::size_t composites = 0;
  for (std::size_t w = 0; w < r.routes.size(); ++w) {
    if (r.routes[w].empty()) continue;
    ++composites;
    auto copy = env->clone();
    const std::vector<double> z(r.latents.begin() + w * d, r.latents.begin() + (w + 1) * d);
    const HandRollout hand = follow_by_hand(maze_agent(), *copy, r.routes[w], z, 60, reset_seed);
    const std::size_t rd = env->spec().reward_dim;
    EXPECT_EQ(std::vector<double>(r.evaluated.begin() + w * rd, r.evaluated.begin() + (w + 1) * rd),
              hand.returns)
        << "weight " << w;
  }
  std::cout << "[ waypoints ] " << job.num_route_candidates() << " composite candidates, "
            << composites << " of " << r.routes.size() << " selections composite\n";
  // New preferences re-weight the cached returns, composites included: no environment step.
  const std::uint64_t steps = job.total_env_steps();
  job.set_weights(simplex_lattice(env->spec().reward_dim, 6));
  job.run(nullptr);
  EXPECT_EQ(job.results().env_steps, 0u);
  EXPECT_EQ(job.total_env_steps(), steps);
}

TEST(WaypointCandidates, CheckingRoundsAddTheRoutesPlannedAgain) {
  auto env = maze();
  ExtractionConfig unchecked = waypoint_config();
  unchecked.waypoints.checks = 0;
  ExtractionJob plain(maze_agent(), *env, unchecked);
  ExtractionJob checked(maze_agent(), *env, waypoint_config());
  plain.run(nullptr);
  checked.run(nullptr);
  std::cout << "[ waypoints ] " << plain.num_route_candidates() << " routes as planned, "
            << checked.num_route_candidates() << " after checking, pool steps "
            << plain.total_env_steps() << " and " << checked.total_env_steps() << "\n";
  // The first plans are kept; the checks add the re-planned routes and cost rollouts.
  EXPECT_GE(checked.num_route_candidates(), plain.num_route_candidates());
  EXPECT_GT(checked.total_env_steps(), plain.total_env_steps());
  // So the archive holds every return the unchecked job's does, and more.
  const auto& a = plain.results().archive_metrics;
  const auto& b = checked.results().archive_metrics;
  EXPECT_GE(b.hypervolume, a.hypervolume);
}

TEST(WaypointCandidates, SameResultsWithOneAndTwoThreads) {
  auto env = maze();
  ExtractionJob one(maze_agent(), *env, waypoint_config(1));
  ExtractionJob two(maze_agent(), *env, waypoint_config(2));
  one.run(nullptr);
  two.run(nullptr);
  EXPECT_EQ(one.num_route_candidates(), two.num_route_candidates());
  EXPECT_EQ(one.results().selected, two.results().selected);
  EXPECT_EQ(one.results().estimated, two.results().estimated);
  EXPECT_EQ(one.results().env_steps, two.results().env_steps);
}

TEST(WaypointCandidates, BadSettingsAreRefusedByName) {
  auto env = maze();
  const auto refuses = [&](ExtractionConfig c, ErrorKind kind, const std::string& name,
                           Environment& e) {
    try {
      ExtractionJob job(maze_agent(), e, c);
      ADD_FAILURE() << name << " accepted";
    } catch (const Error& error) {
      EXPECT_EQ(error.kind(), kind) << name;
      EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
    }
  };
  ExtractionConfig c = waypoint_config();
  c.waypoints.max_hop = std::nan("");
  refuses(c, ErrorKind::invalid_argument, "waypoint_max_hop", *env);
  c = waypoint_config();
  c.waypoints.radius = -1;
  refuses(c, ErrorKind::invalid_argument, "waypoint_radius", *env);
  c = waypoint_config();
  c.pool.restart_ratio = 1.5;
  refuses(c, ErrorKind::invalid_argument, "pool_restart_ratio", *env);
}

}  // namespace
}  // namespace mofb::core
