// `mofb-reproduce discrete --harder`: the benchmarks random search cannot solve (docs/RESULTS.md,
// "Harder benchmarks"). For every environment of --harder-envs (Four-Room and a ladder of
// procedural mazes by default) and every seed: one reward-free pretraining of
// --harder-steps env steps and the untrained-network control of the same architecture and
// seed; then zero-shot extraction at each candidate budget of --budgets (the pool of the
// agent's own rollouts, then the pool plus that many Gaussian latents), with the same
// candidates and weights for both agents. Reported per budget: the hypervolume of the
// selected front as a fraction of the exact reference front's (both discounted by the job's
// gamma, the same reference point), the recovered reference points (undiscounted), the
// candidate count and the wall times. Writes results_harder.{json,md} and
// results_harder.png (scripts/plot_harder.py).
#include <cmath>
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

// True if 200 steps of a fixed action cycle from reset seed 0 show only integer observations:
// integer bounds alone do not make a grid (Minecart's box is [0, 1]^3 x [-1, 1]^2 x [0, 1]^2).
bool observations_look_integer(Env& env) {
  const uint32_t num_actions = env.spec().num_actions;
  if (num_actions == 0) return false;  // continuous actions: not a grid (and no index to cycle)
  std::vector<double> obs = env.reset(0);
  const auto integer = [&] {
    for (double v : obs) {
      if (v != std::floor(v)) return false;
    }
    return true;
  };
  for (int t = 0; t < 200; ++t) {
    if (!integer()) return false;
    mofb::Step step = env.step(static_cast<int32_t>((t / 3) % num_actions));
    obs = step.terminated || step.truncated ? env.reset(t + 1) : std::move(step.obs);
  }
  return integer();
}

// The one-hot encoding when the observations are integer cells of a box of at most 4096 (the
// mazes, Resource Gathering), else the scaled one (continuous states: Mountain Car, Minecart;
// Four-Room's 2^12 item flags make 692,224 cells).
int32_t encoding_for(Env& env) {
  const mofb::Bounds bounds = env.obs_bounds();
  const std::vector<double>& low = bounds.low;
  const std::vector<double>& high = bounds.high;
  double cells = 1.0;
  for (std::size_t i = 0; i < low.size(); ++i) {
    const bool grid = std::isfinite(low[i]) && std::isfinite(high[i]) &&
                      low[i] == std::floor(low[i]) && high[i] == std::floor(high[i]);
    if (!grid) return MOFB_ENCODING_SCALED;  // unbounded or fractional bounds
    cells *= high[i] - low[i] + 1.0;
  }
  return cells <= 4096.0 && observations_look_integer(env) ? MOFB_ENCODING_ONE_HOT
                                                           : MOFB_ENCODING_SCALED;
}

// Weights: 121 evenly spaced for two objectives, else the simplex lattice with the most
// divisions that keeps it at or under 200 weights.
void set_weights(Job& job, uint32_t objectives) {
  if (objectives == 2) {
    job.generate_weights(MOFB_WEIGHTS_EVENLY_SPACED, 121);
    return;
  }
  uint32_t divisions = 1;
  for (uint32_t d = 2; d <= 64; ++d) {
    size_t count = 0;
    mofb::check(mofb_weights_simplex_lattice_count(&count, objectives, d));  // no Points needed
    if (count > 200) break;
    divisions = d;
  }
  job.generate_weights(MOFB_WEIGHTS_SIMPLEX_LATTICE, divisions);
}

// The hypervolume of the environment's exact front discounted by the job's gamma, with the
// job's reference point (an Outcome's): the denominator of every ratio.
// NaN for an environment without a reference front (mo-mountaincar).
double reference_hypervolume(const std::vector<double>& hv_reference, const std::string& env_id,
                             double gamma) {
  if (hv_reference.empty()) return std::nan("");  // a task that ran elsewhere (MPI)
  const Env env(env_id);
  mofb::Points front;
  try {
    front = env.reference_front(gamma);
  } catch (const mofb::Error& e) {
    if (e.status() == MOFB_ENOTSUP) return std::nan("");
    throw;
  }
  return mofb::pareto::hypervolume(front, hv_reference);
}

struct HarderRow {
  std::string env;
  uint32_t objectives = 0;
  int32_t encoding = 0;
  double reference_hv = 0.0;  // NaN: no reference front
  bool has_reference_hv = false;
  std::map<uint32_t, std::map<AgentRole, std::vector<Outcome>>> by_budget;
  std::vector<double> pretrain_seconds;
};

// The hypervolume ratio, or the hypervolume itself where there is no reference front.
std::string ratio_cell(const std::vector<Outcome>& outcomes, double reference_hv, bool archive) {
  const bool ratio = !std::isnan(reference_hv);
  std::vector<double> v;
  for (const Outcome& out : outcomes) {
    const double hv = archive ? out.archive_hypervolume : out.hypervolume;
    v.push_back(ratio ? hv / reference_hv : hv);
  }
  const auto [m, s] = mean_std(v);
  return (ratio ? "" : "HV ") + fixed(m, 3) + " ± " + fixed(s, 3);
}

std::string recovered_cell(const std::vector<Outcome>& outcomes) {
  if (outcomes.front().reference_size == 0) return "—";
  std::vector<double> v;
  for (const Outcome& out : outcomes) v.push_back(double(out.recovered));
  return fixed(mean_std(v).first, 1) + " / " + std::to_string(outcomes.front().reference_size);
}

std::string subdir_of(const std::string& env_id) { return "harder/" + env_id; }

}  // namespace

void run_harder(const ReproduceOptions& o, ReproduceContext& context) {
  make_dir(o.out);
  make_dir(o.out + "/harder");
  const auto start = std::chrono::steady_clock::now();
  std::vector<HarderRow> rows;
  for (const std::string& env_id : o.harder_envs) {
    HarderRow row;
    row.env = env_id;
    {
      Env env(env_id);
      row.objectives = env.spec().reward_dim;
      row.encoding = encoding_for(env);
    }
    for_each_seed_agent(
        o, context, kBothRoles, subdir_of(env_id), env_id, row.encoding, o.harder_steps,
        [&](uint32_t seed, AgentRole role, const Agent& agent, const std::string&, double seconds) {
          if (role == AgentRole::pretrained) row.pretrain_seconds.push_back(seconds);
          for (const uint32_t budget : o.budgets) {
            Recipe recipe = whole_pool_recipe(o.curve_pool_episodes, o.curve_pool_size, budget);
            // Stochastic environments (Resource Gathering, Mountain Car's start) average episodes;
            // the job uses one for deterministic ones whatever is asked.
            recipe.options.episodes_per_candidate = o.harder_episodes;
            recipe.options.eval_episodes = kHarderEvalEpisodes;
            recipe.options.pool_restart_ratio = o.pool_restarts;
            recipe.options.waypoint_max_hop = o.waypoint_hop;
            recipe.options.waypoint_checks = o.waypoint_checks;
            Job job = create_job(context, agent, role, env_id, seed, recipe, o.threads);
            set_weights(job, row.objectives);
            const Outcome out = run_job(context, job, "", false);
            row.by_budget[budget][role].push_back(out);
            if (!row.has_reference_hv) {  // the job's reference point is known once it has run
              row.has_reference_hv = true;
              row.reference_hv =
                  reference_hypervolume(out.hv_reference, env_id, mofb::job_options().gamma);
            }
          }
          context.log(
              o, "  seed " + std::to_string(seed) + " " + role_name(role) + " " + env_id + " done");
        });
    rows.push_back(std::move(row));
  }

  const mofb_job_options defaults = mofb::job_options();
  nlohmann::json doc = {{"format", "mofb-harder-benchmarks"},
                        {"library_version", mofb_version_string()},
                        {"seeds", o.seeds},
                        {"pretraining_steps", o.harder_steps},
                        {"agent_params", o.agent_params},
                        {"pool_episodes", o.curve_pool_episodes},
                        {"pool_size", o.curve_pool_size},
                        {"pool_restarts", o.pool_restarts},
                        {"waypoint_hop", o.waypoint_hop},
                        {"waypoint_checks", o.waypoint_checks},
                        {"estimation_episodes", o.harder_episodes},
                        {"budgets", o.budgets},
                        {"gamma", defaults.gamma},
                        {"utility", "chebyshev (automatic utopia reference)"},
                        {"rows", nlohmann::json::array()}};
  std::ostringstream md;
  std::string settings;
  for (const std::string& assignment : o.agent_params)
    settings += (settings.empty() ? " (" : ", ") + assignment;
  if (!settings.empty()) settings += ")";
  std::string pool_settings;
  if (o.pool_restarts > 0) pool_settings += "; pool restarts " + fixed(o.pool_restarts, 2);
  if (o.waypoint_hop > 0)
    pool_settings += "; waypoint candidates, hops <= " + fixed(o.waypoint_hop, 1) + " steps, " +
                     std::to_string(o.waypoint_checks) + " checking rounds";
  md << "Pretraining " << o.harder_steps << " env steps per seed" << settings << ", " << o.seeds
     << " seeds; pool of " << o.curve_pool_episodes << " rollouts, " << o.curve_pool_size
     << " observations" << pool_settings << "; " << o.harder_episodes
     << " estimation episodes per candidate on stochastic environments"
     << ", " << kHarderEvalEpisodes
     << " evaluation episodes per selection; hypervolume ratio = HV(selected front) / HV(reference "
        "front), both discounted by gamma = "
     << fixed(defaults.gamma, 2)
     << " with the environment's reference point (the reference front is exact "
     << "except minecart's, MO-Gymnasium's approximation, which extraction can exceed).\n\n"
     << "| environment | candidates | pretrained: HV ratio | archive | recovered | control: HV "
        "ratio | archive | "
        "recovered | pretraining s | extraction s |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const HarderRow& row : rows) {
    nlohmann::json entry = {
        {"environment", row.env},
        {"objectives", row.objectives},
        {"encoding", mofb::enum_name(MOFB_ENUM_OBS_ENCODING, row.encoding)},
        {"reference_hypervolume",
         std::isnan(row.reference_hv) ? nlohmann::json(nullptr) : nlohmann::json(row.reference_hv)},
        {"pretrain_seconds", row.pretrain_seconds},
        {"points", nlohmann::json::array()}};
    const double pretrain_mean = mean_std(row.pretrain_seconds).first;
    for (const uint32_t budget : o.budgets) {
      const auto& p = row.by_budget.at(budget).at(AgentRole::pretrained);
      const auto& c = row.by_budget.at(budget).at(AgentRole::control);
      nlohmann::json point = {{"gaussians", budget}};
      for (const auto& [role, outcomes] :
           {std::pair{AgentRole::pretrained, &p}, std::pair{AgentRole::control, &c}}) {
        nlohmann::json seeds = nlohmann::json::array();
        for (const Outcome& out : *outcomes) {
          nlohmann::json j = outcome_json(out);
          if (!std::isnan(row.reference_hv)) {
            j["hypervolume_ratio"] = out.hypervolume / row.reference_hv;
            j["archive_hypervolume_ratio"] = out.archive_hypervolume / row.reference_hv;
          }
          seeds.push_back(j);
        }
        point[role_name(role)] = seeds;
      }
      entry["points"].push_back(point);
      std::vector<double> candidates, seconds;
      for (const Outcome& out : p) {
        candidates.push_back(double(out.candidates));
        seconds.push_back(out.seconds);
      }
      md << "| " << row.env << " | " << (budget == 0 ? "pool" : "pool + " + std::to_string(budget))
         << (o.waypoint_hop > 0 ? " + routes"
             : budget == 0      ? " only"
                                : "")
         << " (" << fixed(mean_std(candidates).first, 0) << ") | "
         << ratio_cell(p, row.reference_hv, false) << " | " << ratio_cell(p, row.reference_hv, true)
         << " | " << recovered_cell(p) << " | " << ratio_cell(c, row.reference_hv, false) << " | "
         << ratio_cell(c, row.reference_hv, true) << " | " << recovered_cell(c) << " | "
         << fixed(pretrain_mean, 0) << " | " << fixed(mean_std(seconds).first, 2) << " |\n";
    }
    doc["rows"].push_back(entry);
  }
  finish_results(o, context, "results_harder", doc, md.str(), "plot_harder.py",
                 "'" + o.out + "/results_harder.json'", ",png}", start);
}

}  // namespace mofb_reproduce
