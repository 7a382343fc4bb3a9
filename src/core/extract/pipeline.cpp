// The pipeline's driver and the rollouts its phases share.
#include "core/extract/pipeline.h"

#include <utility>

#include "core/util/error.h"

namespace mofb::core {

RolloutSpec rollout_spec(const PhaseContext& ctx, std::size_t episodes, std::uint64_t horizon,
                         std::uint64_t seeds) {
  RolloutSpec spec;
  spec.episodes = episodes;
  spec.horizon = horizon;
  spec.gamma = ctx.config.gamma;
  spec.seed = ctx.config.seed;
  spec.seed_purpose_index = seeds;
  spec.waypoint_radius = ctx.config.waypoints.radius;
  return spec;
}

RolloutReturns roll_out(PhaseContext& ctx, CandidateCache& cache,
                        const std::vector<std::size_t>& which, std::size_t episodes,
                        std::uint64_t horizon, std::uint64_t seeds,
                        const RolloutProgressFn& progress, std::size_t chunk_size) {
  std::vector<double> z;
  std::vector<const CandidateRoute*> routes;
  const bool composite = cache.gather(which, z, routes);
  const RolloutEngine engine(ctx.policies, ctx.env, ctx.config.threads, ctx.cancel, chunk_size);
  RolloutReturns out =
      engine.evaluate(z.data(), which.size(), rollout_spec(ctx, episodes, horizon, seeds), progress,
                      composite ? &routes : nullptr);
  ctx.steps += out.env_steps;
  cache.count_env_steps(out.env_steps);
  return out;
}

void estimate(PhaseContext& ctx, CandidateCache& cache, const std::vector<std::size_t>& which,
              std::uint64_t horizon, bool prescore, JobPhase phase, std::size_t chunk_size) {
  if (which.empty()) return;
  ctx.report(phase, 0, which.size(), ctx.steps);
  const std::uint64_t before = ctx.steps;
  const RolloutReturns out = roll_out(
      ctx, cache, which, ctx.config.episodes_per_candidate, horizon,
      prescore ? kPrescoreSeeds : kEstimationSeeds,
      [&](std::size_t done, std::uint64_t so_far) {
        ctx.report(phase, done, which.size(), before + so_far);
        return true;
      },
      chunk_size);
  const std::size_t k = cache.reward_dim();
  for (std::size_t c = 0; c < which.size(); ++c) {
    cache.store_estimate(which[c], prescore, out.undiscounted.data() + c * k,
                         out.discounted.data() + c * k, out.candidate_steps[c]);
  }
}

PipelineOutcome run_pipeline(PhaseContext& ctx, CandidateCache& cache, const Preferences& prefs,
                             std::uint64_t search_budget, SearchState& search) {
  prefs.utility.check(prefs.objectives.size());
  require(!prefs.weights.empty(), ErrorKind::bad_state, "no weights");
  const std::vector<std::size_t> embedding_of = build_candidates(ctx, cache, prefs);
  CandidateLists choose_from =
      estimate_candidates(ctx, cache, prefs, embedding_of, search_budget, search);
  // Candidates with equal returns are interchangeable for every weight: a shared list is
  // reduced to one candidate per distinct return (the lowest index, as the tie rule picks).
  if (choose_from.shared)
    choose_from.lists[0] = cache.distinct_candidates(prefs.objectives, choose_from.lists[0].size());
  const Scorer score =
      resolve_scorer(cache, prefs, ctx.config.normalisation, choose_from.lists, false);
  std::vector<std::size_t> selected = select(cache, prefs, score, choose_from);
  evaluate_selected(ctx, cache, selected);
  PipelineOutcome out{assemble_results(ctx, cache, prefs, choose_from, std::move(selected)),
                      score.utility()};
  if (choose_from.shared) out.results.shared_choices = choose_from.lists[0];
  return out;
}

}  // namespace mofb::core
