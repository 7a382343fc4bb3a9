#include "core/extract/report.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/extract/names.h"

namespace mofb::core {
namespace {

using nlohmann::json;

json rows(const std::vector<double>& values, std::size_t width) {
  json out = json::array();
  for (std::size_t i = 0; width != 0 && i < values.size() / width; ++i) {
    out.push_back(
        std::vector<double>(values.begin() + i * width, values.begin() + (i + 1) * width));
  }
  return out;
}

// NaN (a metric without a reference front) as JSON null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json metrics_json(const FrontMetrics& m) {
  return {{"points", m.points},
          {"has_reference", m.has_reference},
          {"reference_size", m.reference_size},
          {"recovered", m.recovered},
          {"hypervolume", number(m.hypervolume)},
          {"igd", number(m.igd)},
          {"igd_plus", number(m.igd_plus)},
          {"eum", number(m.eum)},
          {"mul", number(m.mul)},
          {"sparsity", number(m.sparsity)}};
}

// Per weight: its weight, candidate, latent, estimated and evaluated returns and route.
json selections_json(const ExtractionJob& job) {
  const auto& r = job.results();
  const std::size_t rd = job.reward_dim(), d = job.z_dim();
  const std::size_t obs_dim = job.environment_spec().obs_dim;
  auto row = [](const std::vector<double>& v, std::size_t i, std::size_t width) {
    return std::vector<double>(v.begin() + i * width, v.begin() + (i + 1) * width);
  };
  json selections = json::array();
  for (std::size_t w = 0; w < r.selected.size(); ++w) {
    // A composite selection's hops before its latent (empty for a plain one).
    const CandidateRoute& route = r.routes[w];
    const json hops = {{"latents", rows(route.latents, d)},
                       {"waypoints", rows(route.waypoints, obs_dim)},
                       {"budgets", route.budgets}};
    selections.push_back({{"weight", row(r.weights.values, w, r.weights.dim)},
                          {"candidate", r.selected[w]},
                          {"latent", row(r.latents, w, d)},
                          {"estimated", row(r.estimated, w, rd)},
                          {"evaluated", row(r.evaluated, w, rd)},
                          {"evaluated_discounted", row(r.evaluated_discounted, w, rd)},
                          {"route", hops}});
  }
  return selections;
}

// Every option of the job as it ran (the resolved horizon), and the counts it produced.
json options_json(const ExtractionJob& job) {
  const ExtractionConfig& c = job.config();
  return {{"strategy", strategy_name(c.strategy)},
          {"pool_size", c.pool.pool_size},
          {"pool_episodes", c.pool.episodes},
          {"pool_z_every", c.pool.z_every},
          {"pool_epsilon", c.pool.epsilon},
          {"pool_restart_ratio", c.pool.restart_ratio},
          {"waypoint_max_hop", c.waypoints.max_hop},
          {"waypoint_radius", c.waypoints.radius},
          {"waypoint_checks", c.waypoints.checks},
          {"route_candidates", job.num_route_candidates()},
          {"gaussian_count", c.gaussian_count},
          {"episodes_per_candidate", c.episodes_per_candidate},
          {"horizon", c.pool.horizon},
          {"prescore_horizon", c.prescore_horizon},
          {"top_k", c.top_k},
          {"eval_episodes", c.eval_episodes},
          {"seed", c.seed},
          {"gamma", c.gamma},
          {"match_tolerance", c.tolerance},
          {"chebyshev_normalisation", normalisation_name(c.normalisation)},
          {"select_discounted", c.select_discounted},
          {"subset_size", c.subset_size},
          {"search",
           {{"budget", c.search.budget},
            {"parents", c.search.parents},
            {"children", c.search.children},
            {"initial_step", c.search.initial_step},
            {"min_step", c.search.min_step},
            {"generations", job.search_generations()}}}};
}

}  // namespace

std::string front_metrics_to_json(const FrontMetrics& metrics) {
  return metrics_json(metrics).dump();
}

std::string results_to_json(const ExtractionJob& job, const std::string& library_version) {
  const auto& r = job.results();
  json doc = {{"format", "mofb-extraction-results"},
              {"format_version", 1},
              {"library_version", library_version},
              {"environment", job.environment_spec().name},
              {"objective_names", job.environment_spec().objective_names},
              {"options", options_json(job)},
              {"objectives", r.objectives},
              {"weights", rows(r.weights.values, r.weights.dim)},
              {"selections", selections_json(job)},
              {"fronts",
               {{"selected", rows(r.selected_front.values, r.selected_front.dim)},
                {"archive", rows(r.archive_front.values, r.archive_front.dim)},
                {"reference", rows(r.reference_front.values, r.reference_front.dim)}}},
              {"metrics",
               {{"selected", metrics_json(r.selected_metrics)},
                {"archive", metrics_json(r.archive_metrics)}}},
              {"hypervolume_reference", r.hv_reference},
              {"returns_for_recovery", "undiscounted"},
              {"returns_for_hypervolume", "discounted with gamma"},
              {"candidates", job.num_candidates()},
              {"env_steps", r.env_steps},
              {"seconds", r.seconds}};
  return doc.dump(2) + "\n";
}

std::string results_to_csv(const ExtractionJob& job) {
  const auto& r = job.results();
  const std::size_t rd = job.reward_dim();
  std::ostringstream out;
  out.precision(17);
  out << "weight_index";
  for (std::size_t k = 0; k < r.objectives.size(); ++k) out << ",w_" << r.objectives[k];
  out << ",candidate";
  for (std::size_t j = 0; j < rd; ++j) out << ",estimated_" << j;
  for (std::size_t j = 0; j < rd; ++j) out << ",evaluated_" << j;
  out << "\n";
  for (std::size_t w = 0; w < r.selected.size(); ++w) {
    out << w;
    for (std::size_t k = 0; k < r.weights.dim; ++k) out << "," << r.weights.point(w)[k];
    out << "," << r.selected[w];
    for (std::size_t j = 0; j < rd; ++j) out << "," << r.estimated[w * rd + j];
    for (std::size_t j = 0; j < rd; ++j) out << "," << r.evaluated[w * rd + j];
    out << "\n";
  }
  return out.str();
}

}  // namespace mofb::core
