// Step iv of extraction: evaluation of the selected candidates, the fronts and their metrics.
#include <algorithm>
#include <limits>
#include <string>

#include "core/env/reference_front.h"
#include "core/extract/pipeline.h"
#include "core/pareto/dominance.h"
#include "core/pareto/hypervolume.h"
#include "core/pareto/indicators.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

// The hypervolume reference point: the caller's, else the environment's, else just below
// every (discounted) archive return.
std::vector<double> hv_reference_for(const Environment& env, const Preferences& prefs,
                                     const PointSet& archive_discounted) {
  const std::vector<std::size_t>& objectives = prefs.objectives;
  std::vector<double> ref = prefs.hv_reference;
  if (ref.empty()) {
    const std::vector<double> env_ref = env.hypervolume_reference();
    if (env_ref.size() == env.spec().reward_dim) {
      ref = project(env_ref, objectives);
    } else {
      ref.assign(objectives.size(), std::numeric_limits<double>::infinity());
      for (std::size_t i = 0; i < archive_discounted.size(); ++i) {
        for (std::size_t k = 0; k < objectives.size(); ++k) {
          ref[k] = std::min(ref[k], archive_discounted.point(i)[k] - 1.0);
        }
      }
    }
  }
  require(ref.size() == objectives.size(), ErrorKind::out_of_range,
          "the hypervolume reference point has " + std::to_string(ref.size()) + " values for " +
              std::to_string(objectives.size()) + " objectives");
  return ref;
}

// The metrics of a front against r's hypervolume reference and reference front.
FrontMetrics metrics(const PointSet& front, const PointSet& discounted, const ExtractionResults& r,
                     const Environment& env, const PointSet& weights, double tolerance) {
  FrontMetrics m;
  m.points = front.size();
  m.hypervolume = hypervolume(discounted, r.hv_reference);
  m.eum = front.empty() ? 0.0 : expected_utility(front, weights);
  m.sparsity = sparsity(front);
  m.igd = m.igd_plus = m.mul = std::numeric_limits<double>::quiet_NaN();
  if (env.has_reference_front()) {
    const PointSet& reference = r.reference_front;
    m.has_reference = true;
    m.reference_size = reference.size();
    m.recovered = recovered_count(front, reference, tolerance);
    m.igd = igd(front, reference);
    m.igd_plus = igd_plus(front, reference);
    if (!front.empty()) m.mul = maximum_utility_loss(front, reference, weights);
  }
  return m;
}

}  // namespace

// On a deterministic environment a fresh episode of a greedy policy repeats its estimate
// exactly, so the estimate is reused.
void evaluate_selected(PhaseContext& ctx, CandidateCache& cache,
                       const std::vector<std::size_t>& selected) {
  std::vector<std::size_t> need;
  for (std::size_t i : selected) {
    if (!cache.estimate(i).evaluated && std::find(need.begin(), need.end(), i) == need.end()) {
      need.push_back(i);
    }
  }
  std::sort(need.begin(), need.end());
  if (ctx.env.deterministic()) {
    for (std::size_t i : need) cache.reuse_estimate_as_evaluation(i);
    return;
  }
  if (need.empty()) return;
  ctx.report(JobPhase::evaluate, 0, need.size(), ctx.steps);
  const RolloutReturns out =
      roll_out(ctx, cache, need, ctx.config.eval_episodes, ctx.horizon, kEvaluationSeeds, nullptr);
  const std::size_t k = cache.reward_dim();
  for (std::size_t c = 0; c < need.size(); ++c) {
    cache.store_evaluation(need[c], out.undiscounted.data() + c * k, out.discounted.data() + c * k);
  }
  ctx.report(JobPhase::evaluate, need.size(), need.size(), ctx.steps);
}

ExtractionResults assemble_results(const PhaseContext& ctx, const CandidateCache& cache,
                                   const Preferences& prefs, const CandidateLists& choose_from,
                                   std::vector<std::size_t> selected) {
  const std::vector<std::size_t>& objectives = prefs.objectives;
  const std::size_t d = cache.z_dim(), k = objectives.size();
  ExtractionResults r;
  r.weights = prefs.weights;
  r.objectives = objectives;
  r.selected = std::move(selected);
  PointSet selected_all(k), selected_discounted(k);
  for (std::size_t i : r.selected) {
    const CandidateEstimate& e = cache.estimate(i);
    r.latents.insert(r.latents.end(), cache.latent(i), cache.latent(i) + d);
    r.routes.push_back(cache.route(i));
    r.estimated.insert(r.estimated.end(), e.undiscounted.begin(), e.undiscounted.end());
    r.evaluated.insert(r.evaluated.end(), e.eval.begin(), e.eval.end());
    r.evaluated_discounted.insert(r.evaluated_discounted.end(), e.eval_discounted.begin(),
                                  e.eval_discounted.end());
    selected_all.push_back(project(e.eval, objectives).data());
    selected_discounted.push_back(project(e.eval_discounted, objectives).data());
  }
  PointSet archive_all(k), archive_discounted(k);
  // With a shared list every candidate is estimated, and its distinct returns are the archive's.
  std::vector<std::size_t> every;
  if (!choose_from.shared) {
    every.resize(cache.size());
    for (std::size_t i = 0; i < every.size(); ++i) every[i] = i;
  }
  for (std::size_t i : choose_from.shared ? choose_from.lists[0] : every) {
    const CandidateEstimate& e = cache.estimate(i);
    if (!e.full) continue;
    archive_all.push_back(project(e.undiscounted, objectives).data());
    archive_discounted.push_back(project(e.discounted, objectives).data());
  }
  r.hv_reference = hv_reference_for(ctx.env, prefs, archive_discounted);
  if (ctx.env.has_reference_front())
    r.reference_front = reference_front(ctx.env, 1.0, objectives, true);
  r.selected_front = nondominated(selected_all);
  r.archive_front = nondominated(archive_all);
  const double tol = ctx.config.tolerance;
  r.selected_metrics =
      metrics(r.selected_front, nondominated(selected_discounted), r, ctx.env, r.weights, tol);
  r.archive_metrics =
      metrics(r.archive_front, nondominated(archive_discounted), r, ctx.env, r.weights, tol);
  return r;
}

}  // namespace mofb::core
