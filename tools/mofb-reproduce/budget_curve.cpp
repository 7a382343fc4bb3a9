// `mofb-reproduce discrete --budget-curve`: recovery and hypervolume against the number of
// candidate latents, for the pretrained agent and the untrained-network control of the same
// architecture and seed, with the same candidates and weights.
//
// The candidates are B of up to curve_pool_size distinct observations visited by
// curve_pool_episodes reward-free rollouts (the pool), then the pool plus each of `budgets`
// isotropic Gaussian latents. A large Gaussian budget is brute-force search over the policy
// family, which a random network's family can serve as well; the small budgets are where
// pretraining has to show (docs/RESULTS.md). Rows: DST convex, concave and mirrored at 121 and
// at 41 weights (one convex-trained, scaled-encoding agent per seed); Fruit Tree depth 6, the
// 15 objective pairs at 61 weights (116 reference points in all) and all six objectives.
// Writes budget_curve.json, budget_curve.md and budget_curve.png
// (scripts/plot_budget_curve.py).
#include <iostream>
#include <map>
#include <sstream>

#include "agents.h"
#include "experiments.h"
#include "extraction_jobs.h"
#include "results.h"

namespace mofb_reproduce {
namespace {

using mofb::Agent;
using mofb::Env;
using mofb::Job;

using Curve =
    std::map<AgentRole, std::map<uint32_t, std::vector<Outcome>>>;  // role -> budget -> seeds

struct Curves {
  std::vector<std::string> order;
  std::map<std::string, Curve> by_env;
  void add(const std::string& key, AgentRole role, uint32_t budget, const Outcome& out) {
    if (!by_env.count(key)) order.push_back(key);
    by_env[key][role][budget].push_back(out);
  }
};

std::string budget_label(uint32_t gaussians) {
  return gaussians == 0 ? "pool only" : "pool + " + std::to_string(gaussians);
}

void dst_curves(const ReproduceOptions& o, ReproduceContext& context, Curves& curves) {
  for_each_seed_agent(
      o, context, kBothRoles, "dst", "dst-convex", MOFB_ENCODING_SCALED, o.dst_steps[0],
      [&](uint32_t seed, AgentRole role, const Agent& agent, const std::string&, double) {
        for (const char* variant : {"dst-convex", "dst-concave", "dst-mirrored"}) {
          for (const uint32_t budget : o.budgets) {
            Job job = create_job(
                context, agent, role, variant, seed,
                whole_pool_recipe(o.curve_pool_episodes, o.curve_pool_size, budget), o.threads);
            for (const uint32_t count : {121u, 41u}) {
              job.generate_weights(MOFB_WEIGHTS_EVENLY_SPACED, count);
              const Outcome out = run_job(context, job, "", false);
              curves.add(std::string(variant) + ", " + std::to_string(count) + " weights", role,
                         budget, out);
            }
          }
          context.log(o, "  seed " + std::to_string(seed) + " " + role_name(role) + " " + variant +
                             " done");
        }
      });
}

void ftn_curves(const ReproduceOptions& o, ReproduceContext& context, Curves& curves) {
  for_each_seed_agent(
      o, context, kBothRoles, "ftn6", "ftn-6", MOFB_ENCODING_ONE_HOT, o.ftn_steps[0],
      [&](uint32_t seed, AgentRole role, const Agent& agent, const std::string&, double) {
        for (const uint32_t budget : o.budgets) {
          Job job = create_job(context, agent, role, "ftn-6", seed,
                               whole_pool_recipe(o.curve_pool_episodes, o.curve_pool_size, budget),
                               o.threads);
          Outcome pairs;
          for_each_objective_pair(
              job, 6, 61, [&](uint32_t, uint32_t) { pairs += run_job(context, job, "", false); });
          curves.add("ftn-6, 15 pairs, 61 weights", role, budget, pairs);
          job.set_objectives({});
          job.generate_weights(MOFB_WEIGHTS_SIMPLEX_LATTICE, 8);
          curves.add("ftn-6, all six objectives", role, budget, run_job(context, job, "", false));
        }
        context.log(o, "  seed " + std::to_string(seed) + " " + role_name(role) + " ftn-6 done");
      });
}

// "mean ± std" of recovered points (not fractions: the counts are what the targets name).
std::string points_cell(const std::vector<Outcome>& outcomes, bool archive) {
  std::vector<double> v;
  for (const Outcome& out : outcomes)
    v.push_back(double(archive ? out.archive_recovered : out.recovered));
  const auto [m, s] = mean_std(v);
  return fixed(m, 1) + " ± " + fixed(s, 1);
}

std::string hypervolume_cell(const std::vector<Outcome>& outcomes) {
  std::vector<double> v;
  for (const Outcome& out : outcomes) v.push_back(out.hypervolume);
  return fixed(mean_std(v).first, 2);
}

}  // namespace

void run_budget_curve(const ReproduceOptions& o, ReproduceContext& context) {
  if (o.dst_steps.size() != 1 || o.ftn_steps.size() != 1) {
    throw std::runtime_error(
        "--budget-curve takes one --dst-steps and one --ftn-steps budget (a list of budgets is "
        "the recovery against pretraining steps, of --protocol whole-pool, paper or adaptive)");
  }
  make_dir(o.out);
  const auto start = std::chrono::steady_clock::now();
  Curves curves;
  if (o.wants("dst")) dst_curves(o, context, curves);
  if (o.wants("ftn")) ftn_curves(o, context, curves);

  nlohmann::json doc = {{"format", "mofb-budget-curve"},
                        {"library_version", mofb_version_string()},
                        {"seeds", o.seeds},
                        {"dst_steps", o.dst_steps[0]},
                        {"ftn_steps", o.ftn_steps[0]},
                        {"pool_episodes", o.curve_pool_episodes},
                        {"pool_size", o.curve_pool_size},
                        {"budgets", o.budgets},
                        {"utility", "chebyshev (automatic utopia reference)"},
                        {"curves", nlohmann::json::array()}};
  std::ostringstream md;
  md << "| environment | candidates | pretrained: selected | archive | hypervolume | control: "
        "selected | archive | "
        "hypervolume |\n|---|---|---|---|---|---|---|---|\n";
  for (const std::string& key : curves.order) {
    const Curve& curve = curves.by_env.at(key);
    nlohmann::json entry = {{"environment", key}, {"points", nlohmann::json::array()}};
    for (const uint32_t budget : o.budgets) {
      const std::vector<Outcome>& p = curve.at(AgentRole::pretrained).at(budget);
      const std::vector<Outcome>& c = curve.at(AgentRole::control).at(budget);
      nlohmann::json point = {{"gaussians", budget}, {"reference_size", p.front().reference_size}};
      for (const auto& [role, outcomes] :
           {std::pair{AgentRole::pretrained, &p}, std::pair{AgentRole::control, &c}}) {
        nlohmann::json seeds = nlohmann::json::array();
        for (const Outcome& out : *outcomes) seeds.push_back(outcome_json(out));
        point[role_name(role)] = seeds;
      }
      entry["points"].push_back(point);
      std::vector<double> candidates;
      for (const Outcome& out : p) candidates.push_back(double(out.candidates));
      md << "| " << key << " | " << budget_label(budget) << " ("
         << fixed(mean_std(candidates).first, 0) << ") | " << points_cell(p, false) << " / "
         << p.front().reference_size << " | " << points_cell(p, true) << " | "
         << hypervolume_cell(p) << " | " << points_cell(c, false) << " | " << points_cell(c, true)
         << " | " << hypervolume_cell(c) << " |\n";
    }
    doc["curves"].push_back(entry);
  }
  finish_results(o, context, "budget_curve", doc, md.str(), "plot_budget_curve.py",
                 "'" + o.out + "/budget_curve.json'", ",png}", start);
}

}  // namespace mofb_reproduce
