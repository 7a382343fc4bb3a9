// The waypoint candidates of an extraction job (docs/extraction.md, "Waypoints"): routes over
// the pool's observations, checked by reward-free rollouts, added as composite candidates.
#include <cstddef>
#include <utility>
#include <vector>

#include "core/extract/job.h"
#include "core/extract/job_constants.h"

namespace mofb::core {

using job_detail::kWaypointCheckSeeds;

// After the pool's candidates (0 .. num_pool_candidates_ - 1, B of the chosen observations):
// composites toward every chosen observation that only a route of two hops or more reaches,
// from the pool's first reset observation, their last hop that observation's latent. Each
// checking round (WaypointSpec::checks) rolls out the routes not yet checked, drops the first
// hop each one missed and plans those goals again; every route planned is kept. The rounds'
// rollouts honour cancellation and count in run.steps.
void ExtractionJob::add_waypoint_candidates(RunContext& run) {
  const std::size_t d = policies_->z_dim();
  const FbAgent* agent = policies_->discrete_agent();
  require(agent != nullptr, ErrorKind::not_supported, "waypoint candidates need a discrete agent");
  const std::vector<std::size_t> chosen = pool_choice(pool_, config_.pool);
  if (chosen.empty() || pool_.start_obs.size() != pool_.obs_dim) return;
  std::vector<double> latents(candidates_.begin(),
                              candidates_.begin() + static_cast<std::ptrdiff_t>(chosen.size() * d));
  std::vector<char> terminal(chosen.size());
  for (std::size_t k = 0; k < chosen.size(); ++k) terminal[k] = pool_.terminal[chosen[k]];
  WaypointGraph graph(*agent, pool_observations(pool_, chosen), latents, chosen.size(),
                      std::move(terminal), pool_.start_obs.data(), policies_->training_gamma(),
                      config_.waypoints);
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
  RolloutSpec spec;
  spec.horizon = horizon_;
  spec.gamma = config_.gamma;
  spec.seed = config_.seed;
  spec.seed_purpose_index = kWaypointCheckSeeds;
  spec.waypoint_radius = config_.waypoints.radius;
  const RolloutEngine engine(*policies_, *env_, config_.threads, &cancel_);
  for (std::size_t round = 0; round < config_.waypoints.checks; ++round) {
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
        engine.evaluate(goal_latents.data(), goals.size(), spec, nullptr, &pointers);
    run.steps += out.env_steps;
    total_env_steps_ += out.env_steps;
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
  num_route_candidates_ = routes.size();
  if (!routes.empty()) add_candidates(z, std::move(routes));
}

}  // namespace mofb::core
