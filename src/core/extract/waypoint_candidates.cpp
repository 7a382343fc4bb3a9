// The waypoint candidates of an extraction job (docs/extraction.md, "Waypoints"): routes over
// the pool's observations, checked by reward-free rollouts, added as composite candidates.
#include <cstddef>
#include <utility>
#include <vector>

#include "core/extract/pipeline.h"
#include "core/util/error.h"

namespace mofb::core {

// After the pool's candidates (0 .. num_pool_candidates() - 1, B of the chosen observations):
// composites toward every chosen observation that only a route of two hops or more reaches,
// from the pool's first reset observation, their last hop that observation's latent. Each
// checking round (WaypointSpec::checks) rolls out the routes not yet checked, drops the first
// hop each one missed and plans those goals again; every route planned is kept. The rounds'
// rollouts honour cancellation and count in ctx.steps.
void add_waypoint_candidates(PhaseContext& ctx, CandidateCache& cache) {
  const std::size_t d = cache.z_dim();
  const WaypointSpec& spec = ctx.config.waypoints;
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
                      spec);
  std::vector<WaypointGraph::Plan> plans(chosen.size());
  // Every route planned becomes a candidate, the first plans and every re-plan after a
  // dropped hop: a route that misses its goal may still end somewhere worth its return.
  std::vector<double> z;
  std::vector<CandidateRoute> routes;
  const auto keep = [&](std::size_t g) {
    if (plans[g].empty()) return;
    z.insert(z.end(), latents.begin() + static_cast<std::ptrdiff_t>(g * d),
             latents.begin() + static_cast<std::ptrdiff_t>((g + 1) * d));
    routes.push_back(plans[g].route);
  };
  for (std::size_t g = 0; g < chosen.size(); ++g) {
    plans[g] = graph.plan(g);
    keep(g);
  }
  std::vector<char> checked(chosen.size(), 0);
  const RolloutSpec check = rollout_spec(ctx, 1, ctx.horizon, kWaypointCheckSeeds);
  const RolloutEngine engine(ctx.policies, ctx.env, ctx.config.threads, ctx.cancel);
  for (std::size_t round = 0; round < spec.checks; ++round) {
    std::vector<std::size_t> goals;
    std::vector<CandidateRoute> checking;
    for (std::size_t g = 0; g < plans.size(); ++g) {
      if (plans[g].empty() || checked[g]) continue;
      goals.push_back(g);
      checking.push_back(graph.checking_route(plans[g]));
    }
    if (goals.empty()) break;
    std::vector<double> goal_latents;
    std::vector<const CandidateRoute*> pointers;
    for (std::size_t k = 0; k < goals.size(); ++k) {
      goal_latents.insert(goal_latents.end(),
                          latents.begin() + static_cast<std::ptrdiff_t>(goals[k] * d),
                          latents.begin() + static_cast<std::ptrdiff_t>((goals[k] + 1) * d));
      pointers.push_back(&checking[k]);
    }
    const RolloutReturns out =
        engine.evaluate(goal_latents.data(), goals.size(), check, nullptr, &pointers);
    ctx.steps += out.env_steps;
    cache.count_env_steps(out.env_steps);
    bool dropped = false;
    for (std::size_t k = 0; k < goals.size(); ++k) {
      const std::size_t g = goals[k], missed = out.missed_hop[k];
      if (missed >= checking[k].hops()) {
        checked[g] = 1;  // every waypoint and the goal entered
        continue;
      }
      graph.remove_hop(plans[g], missed);
      dropped = true;
    }
    if (!dropped) break;
    for (std::size_t g = 0; g < plans.size(); ++g) {
      if (checked[g] || plans[g].empty()) continue;
      WaypointGraph::Plan next = graph.plan(g);
      if (next.nodes == plans[g].nodes) continue;
      plans[g] = std::move(next);
      keep(g);
    }
  }
  cache.add_route_candidates(z, std::move(routes));
}

}  // namespace mofb::core
