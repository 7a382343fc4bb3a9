// The waypoint candidates of an extraction job (docs/extraction.md, "Waypoints"): routes over
// the pool's observations, checked by reward-free rollouts, added as composite candidates.
#include <cstddef>
#include <utility>
#include <vector>

#include "core/extract/pipeline.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

// The routes toward the chosen pool observations (goals g, latents rows of d): planned,
// checked by rollouts, re-planned; every route planned is kept as a candidate, the first plans
// and every re-plan after a dropped hop (a route that misses its goal may still end somewhere
// worth its return).
class RoutePlans {
 public:
  RoutePlans(WaypointGraph& graph, std::vector<double> latents, std::size_t d)
      : graph_(graph), latents_(std::move(latents)), d_(d) {
    const std::size_t goals = latents_.size() / d;
    plans_.resize(goals);
    checked_.assign(goals, 0);
    for (std::size_t g = 0; g < goals; ++g) {
      plans_[g] = graph_.plan(g);
      keep(g);
    }
  }

  // One checking round: rolls out the routes not yet checked; a route that entered every
  // waypoint and its goal is checked, the others lose the first hop they missed. Returns
  // whether any hop was dropped (and the goals re-planned).
  bool check(PhaseContext& ctx, CandidateCache& cache, const RolloutEngine& engine,
             const RolloutSpec& spec) {
    std::vector<std::size_t> goals;
    std::vector<CandidateRoute> checking;
    for (std::size_t g = 0; g < plans_.size(); ++g) {
      if (plans_[g].empty() || checked_[g]) continue;
      goals.push_back(g);
      checking.push_back(graph_.checking_route(plans_[g]));
    }
    if (goals.empty()) return false;
    std::vector<double> goal_latents;
    std::vector<const CandidateRoute*> pointers;
    for (std::size_t k = 0; k < goals.size(); ++k) {
      goal_latents.insert(goal_latents.end(), latent(goals[k]), latent(goals[k]) + d_);
      pointers.push_back(&checking[k]);
    }
    const RolloutReturns out =
        engine.evaluate(goal_latents.data(), goals.size(), spec, nullptr, &pointers);
    ctx.steps += out.env_steps;
    cache.count_env_steps(out.env_steps);
    bool dropped = false;
    for (std::size_t k = 0; k < goals.size(); ++k) {
      const std::size_t g = goals[k], missed = out.missed_hop[k];
      if (missed >= checking[k].hops()) {
        checked_[g] = 1;  // every waypoint and the goal entered
        continue;
      }
      graph_.remove_hop(plans_[g], missed);
      dropped = true;
    }
    if (dropped) replan();
    return dropped;
  }

  // The candidates: one latent row and one route per kept plan.
  std::vector<double> z;
  std::vector<CandidateRoute> routes;

 private:
  WaypointGraph& graph_;
  std::vector<double> latents_;
  std::size_t d_;
  std::vector<WaypointGraph::Plan> plans_;
  std::vector<char> checked_;

  const double* latent(std::size_t g) const { return latents_.data() + g * d_; }

  void keep(std::size_t g) {
    if (plans_[g].empty()) return;
    z.insert(z.end(), latent(g), latent(g) + d_);
    routes.push_back(plans_[g].route);
  }

  void replan() {
    for (std::size_t g = 0; g < plans_.size(); ++g) {
      if (checked_[g] || plans_[g].empty()) continue;
      WaypointGraph::Plan next = graph_.plan(g);
      if (next.nodes == plans_[g].nodes) continue;
      plans_[g] = std::move(next);
      keep(g);
    }
  }
};

}  // namespace

// After the pool's candidates (0 .. num_pool_candidates() - 1, B of the chosen observations):
// composites toward every chosen observation that only a route of two hops or more reaches,
// from the pool's first reset observation, their last hop that observation's latent. Each
// checking round (WaypointSpec::checks) rolls out the routes not yet checked, drops the first
// hop each one missed and plans those goals again; every route planned is kept. The rounds'
// rollouts honour cancellation and count in ctx.steps.
void add_waypoint_candidates(PhaseContext& ctx, CandidateCache& cache) {
  const std::size_t d = cache.z_dim();
  const PoolData& pool = cache.pool();
  const FbAgent* agent = ctx.policies.discrete_agent();
  require(agent != nullptr, ErrorKind::not_supported, "waypoint candidates need a discrete agent");
  const std::vector<std::size_t> chosen = pool_choice(pool, ctx.config.pool);
  if (chosen.empty() || pool.start_obs.size() != pool.obs_dim) return;
  std::vector<double> latents(cache.latent(0), cache.latent(0) + chosen.size() * d);
  std::vector<char> terminal(chosen.size());
  for (std::size_t k = 0; k < chosen.size(); ++k) terminal[k] = pool.terminal[chosen[k]];
  WaypointGraph graph(*agent, pool_observations(pool, chosen), latents, chosen.size(),
                      std::move(terminal), pool.start_obs.data(), ctx.policies.training_gamma(),
                      ctx.config.waypoints);
  RoutePlans plans(graph, std::move(latents), d);
  const RolloutSpec check = rollout_spec(ctx, 1, ctx.horizon, kWaypointCheckSeeds);
  const RolloutEngine engine(ctx.policies, ctx.env, ctx.config.threads, ctx.cancel);
  for (std::size_t round = 0; round < ctx.config.waypoints.checks; ++round) {
    if (!plans.check(ctx, cache, engine, check)) break;
  }
  cache.add_route_candidates(plans.z, std::move(plans.routes));
}

}  // namespace mofb::core
