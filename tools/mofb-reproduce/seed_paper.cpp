// `mofb-reproduce discrete`: the seed paper's experiments end to end, against its reported numbers
// (docs/extraction.md, "The seed paper"), with one FB checkpoint per seed and every front
// extracted zero-shot from it.
//
//   DST: pretrain on dst-convex (scaled encoding, so that the same agent acts on the mirrored
//        11 x 20 layout); extract convex, concave and mirrored at 121 and at 41 weights.
//   Fruit Tree depth 6: pretrain on ftn-6; extract every pair of objectives at 61 weights
//        (the paper's pairs (0,1), (4,5), (2,3) among them) and all six objectives at once.
//
// Within a seed and an environment, one extraction job serves every weight set and objective
// subset: candidates are rolled out once and the later preferences are late-bound (no env
// steps). Every row is measured twice: for the pretrained agent and for the untrained-network
// control (the same architecture and seed, no training, the same candidates and weights), so
// that what pretraining contributes can be read off (--no-control skips it). Writes results.md
// and results.json (mean +- std recovery, perfect-seed counts, hypervolumes, budgets, wall
// times), one JSON per extraction for the plots (scripts/plot_fronts.py), and each seed's
// checkpoints (agent.mofb, control.mofb). Several --dst-steps / --ftn-steps budgets train each
// seed once through all of them (a checkpoint and the extractions at each, in seedN/stepsB/) and
// add the recovery against pretraining steps; the main table shows the last budget.
// --budget-curve runs budget_curve.cpp instead, --harder harder.cpp (discrete_command.cpp).
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "agents.h"
#include "experiments.h"
#include "extraction_jobs.h"
#include "results.h"

namespace mofb_reproduce {
namespace {

using mofb::Agent;
using mofb::Job;

// Results of one experiment row over seeds, for both agents and every recipe of the protocol.
using RecipeRole = std::pair<std::size_t, AgentRole>;
struct PaperRow {
  std::string experiment;
  std::string paper;
  std::map<RecipeRole, std::vector<Outcome>> per_seed;
};

struct Summary {
  double recovery_mean = 0, recovery_std = 0, archive_mean = 0, archive_std = 0;
  double hypervolume_mean = 0, hypervolume_std = 0, env_steps_mean = 0, seconds_mean = 0;
  unsigned perfect = 0;
  uint64_t points = 0;
};

Summary summarise(const std::vector<Outcome>& outcomes) {
  std::vector<double> rec, arch, hv, steps, seconds;
  Summary s;
  for (const Outcome& o : outcomes) {
    steps.push_back(double(o.env_steps));
    seconds.push_back(o.seconds);
    const double size = o.reference_size ? double(o.reference_size) : 1.0;
    rec.push_back(double(o.recovered) / size);
    arch.push_back(double(o.archive_recovered) / size);
    hv.push_back(o.hypervolume);
    s.perfect += o.recovered == o.reference_size;
    s.points = o.reference_size;
  }
  std::tie(s.recovery_mean, s.recovery_std) = mean_std(rec);
  std::tie(s.archive_mean, s.archive_std) = mean_std(arch);
  std::tie(s.hypervolume_mean, s.hypervolume_std) = mean_std(hv);
  s.env_steps_mean = mean_std(steps).first;
  s.seconds_mean = mean_std(seconds).first;
  return s;
}

nlohmann::json row_json(const PaperRow& r, const std::vector<Recipe>& recipes) {
  nlohmann::json j = {{"experiment", r.experiment}, {"paper", r.paper}};
  for (const auto& [key, outcomes] : r.per_seed) {
    nlohmann::json seeds = nlohmann::json::array();
    for (const Outcome& o : outcomes) seeds.push_back(outcome_json(o));
    const Summary s = summarise(outcomes);
    const nlohmann::json summary = {{"recovery_mean", s.recovery_mean},
                                    {"recovery_std", s.recovery_std},
                                    {"archive_recovery_mean", s.archive_mean},
                                    {"archive_recovery_std", s.archive_std},
                                    {"perfect_seeds", s.perfect},
                                    {"hypervolume_mean", s.hypervolume_mean},
                                    {"hypervolume_std", s.hypervolume_std},
                                    {"env_steps_mean", s.env_steps_mean},
                                    {"seconds_mean", s.seconds_mean},
                                    {"seeds", seeds}};
    // One recipe: the role's summary directly (the format of whole-pool runs); several: by recipe.
    if (recipes.size() == 1) {
      j[role_name(key.second)] = summary;
    } else {
      j[role_name(key.second)][recipes[key.first].name] = summary;
    }
  }
  return j;
}

std::string recovery_cell(const Summary& s) {
  return fixed(s.recovery_mean, 2) + " ± " + fixed(s.recovery_std, 2);
}

void log_outcome(const ReproduceOptions& o, ReproduceContext& context, const std::string& what,
                 AgentRole role, const Outcome& out) {
  context.log(o, "  " + std::string(role_name(role)) + " " + what + ": " +
                     std::to_string(out.recovered) + "/" + std::to_string(out.reference_size) +
                     " (archive " + std::to_string(out.archive_recovered) + "), " +
                     std::to_string(out.candidates) + " candidates, " + fixed(out.seconds, 1) +
                     " s, " + std::to_string(out.env_steps) + " env steps");
}

// The file name suffix of one extraction's JSON: the recipe (when the protocol has several, or
// is not whole-pool) and the control.
std::string file_suffix(const ReproduceOptions& o, const std::vector<Recipe>& recipes,
                        std::size_t k, AgentRole role) {
  std::string suffix;
  if (o.protocol != "whole-pool") {
    suffix = "_" + o.protocol;
    if (recipes.size() > 1)
      suffix += recipes[k].options.strategy == MOFB_CANDIDATES_POOL_ONLY ? "_pool" : "_gaussian";
  }
  return suffix + (role == AgentRole::control ? "_control" : "");
}

std::string recipe_note(const std::vector<Recipe>& recipes, std::size_t k) {
  return recipes.size() > 1 ? " (" + recipes[k].name + ")" : "";
}

// The rows of one part (DST or Fruit Tree) at each of its pretraining budgets, in table order.
struct PartRows {
  std::string name;             // "DST", "FTN-6"
  std::vector<uint64_t> steps;  // its budgets, increasing; the last is the results table's
  std::map<uint64_t, std::vector<PaperRow>> by_steps;
};

// The budgets an outcome belongs to: the pretrained agent's own, or (the control, trained for
// none of them) every one.
std::vector<uint64_t> budgets_of(AgentRole role, uint64_t steps, const std::vector<uint64_t>& all) {
  return role == AgentRole::control ? all : std::vector<uint64_t>{steps};
}

void note_pretraining(nlohmann::json& budgets, const std::string& part,
                      const std::vector<uint64_t>& steps, const std::vector<double>& seconds,
                      mofb_obs_encoding encoding) {
  const auto [pm, ps] = mean_std(seconds);
  budgets[part] = {{"pretrain_env_steps", steps.back()},
                   {"pretrain_seconds_mean", pm},
                   {"pretrain_seconds_std", ps},
                   {"encoding", mofb::enum_name(MOFB_ENUM_OBS_ENCODING, encoding)}};
  if (steps.size() > 1) budgets[part]["pretrain_env_steps_curve"] = steps;
}

PartRows run_dst(const ReproduceOptions& o, ReproduceContext& context, nlohmann::json& budgets) {
  const std::vector<Recipe> recipes = protocol_recipes(o, o.search_budget);
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"dst-convex", "1.00 ± 0.00 (5/5)"},
      {"dst-concave", "0.94 ± 0.05 (2/5)"},
      {"dst-mirrored", "0.98 ± 0.04 (4/5)"}};
  const std::map<std::string, std::string> paper41 = {{"dst-convex", "1.00 ± 0.00"},
                                                      {"dst-concave", "0.84 ± 0.12"},
                                                      {"dst-mirrored", "0.82 ± 0.10"}};
  std::map<uint64_t, std::map<std::string, PaperRow>> by_key;
  std::vector<double> pretrain_seconds;
  for_each_seed_agent_at(
      o, context, roles(o), "dst", "dst-convex", MOFB_ENCODING_SCALED, o.dst_steps,
      [&](uint32_t seed, AgentRole role, uint64_t steps, const Agent& agent, const std::string& dir,
          double seconds) {
        if (role == AgentRole::pretrained && steps == o.dst_steps.back()) {
          pretrain_seconds.push_back(seconds);
        }
        for (const auto& [variant, paper] : variants) {
          for (std::size_t k = 0; k < recipes.size(); ++k) {
            Job job = create_job(context, agent, role, variant, seed, recipes[k], o.threads);
            for (const uint32_t count : {121u, 41u}) {
              job.generate_weights(MOFB_WEIGHTS_EVENLY_SPACED, count);
              const std::string suffix = file_suffix(o, recipes, k, role);
              const Outcome out =
                  run_job(context, job,
                          dir + "/" + variant + "_w" + std::to_string(count) + suffix + ".json",
                          o.explorer);
              const std::string key = variant + " " + std::to_string(count);
              for (const uint64_t b : budgets_of(role, steps, o.dst_steps)) {
                PaperRow& row = by_key[b][key];
                row.experiment =
                    "DST " + variant.substr(4) + ", " + std::to_string(count) + " weights";
                row.paper = count == 121 ? paper : paper41.at(variant);
                row.per_seed[{k, role}].push_back(out);
              }
              log_outcome(o, context, key + " weights" + recipe_note(recipes, k), role, out);
            }
          }
        }
      });
  PartRows part{"DST", o.dst_steps, {}};
  for (const uint64_t b : o.dst_steps) {
    for (const uint32_t count : {121u, 41u}) {
      for (const auto& v : variants) {
        part.by_steps[b].push_back(by_key[b][v.first + " " + std::to_string(count)]);
      }
    }
  }
  note_pretraining(budgets, "dst", o.dst_steps, pretrain_seconds, MOFB_ENCODING_SCALED);
  return part;
}

PartRows run_ftn(const ReproduceOptions& o, ReproduceContext& context, nlohmann::json& budgets) {
  const std::vector<Recipe> recipes = protocol_recipes(o, o.ftn_search_budget);
  const std::map<std::string, std::string> paper_pairs = {
      {"0,1", "7/7"}, {"4,5", "5/5"}, {"2,3", "8/10"}};
  struct BudgetRows {
    std::map<std::string, PaperRow> by_pair;
    PaperRow all_pairs{
        "FTN-6, all 15 pairs, 61 weights (points recovered of the pairs' total)", "—", {}};
    PaperRow all_six{
        "FTN-6, all 6 objectives at once (simplex lattice, 8 divisions = 1287 weights)",
        "not attempted",
        {}};
  };
  std::map<uint64_t, BudgetRows> at;
  std::vector<double> pretrain_seconds;
  for_each_seed_agent_at(
      o, context, roles(o), "ftn6", "ftn-6", MOFB_ENCODING_ONE_HOT, o.ftn_steps,
      [&](uint32_t seed, AgentRole role, uint64_t steps, const Agent& agent, const std::string& dir,
          double seconds) {
        if (role == AgentRole::pretrained && steps == o.ftn_steps.back()) {
          pretrain_seconds.push_back(seconds);
        }
        const std::vector<uint64_t> targets = budgets_of(role, steps, o.ftn_steps);
        for (std::size_t k = 0; k < recipes.size(); ++k) {
          const std::string suffix = file_suffix(o, recipes, k, role);
          // The all-six job runs first on a fresh job, so that an adaptive search is spent on its
          // weights; the pairs then select from its cache (late binding, no env steps), except
          // under the paper's protocol, where each pair has its own subsets.
          Job job = create_job(context, agent, role, "ftn-6", seed, recipes[k], o.threads);
          job.generate_weights(MOFB_WEIGHTS_SIMPLEX_LATTICE, 8);
          const Outcome six =
              run_job(context, job, dir + "/all_six" + suffix + ".json", o.explorer);
          for (const uint64_t b : targets) at[b].all_six.per_seed[{k, role}].push_back(six);
          log_outcome(o, context, "all six" + recipe_note(recipes, k), role, six);
          Outcome pairs_total;
          for_each_objective_pair(job, 6, 61, [&](uint32_t i, uint32_t j) {
            const std::string name = std::to_string(i) + "," + std::to_string(j);
            const Outcome out =
                run_job(context, job,
                        dir + "/pair_" + std::to_string(i) + std::to_string(j) + suffix + ".json",
                        o.explorer);
            pairs_total += out;
            if (paper_pairs.count(name)) {
              for (const uint64_t b : targets) {
                PaperRow& row = at[b].by_pair[name];
                row.experiment = "FTN-6 pair (" + name + "), 61 weights";
                row.paper = paper_pairs.at(name) + " (one seed)";
                row.per_seed[{k, role}].push_back(out);
              }
            }
            log_outcome(o, context, "pair (" + name + ")" + recipe_note(recipes, k), role, out);
          });
          for (const uint64_t b : targets)
            at[b].all_pairs.per_seed[{k, role}].push_back(pairs_total);
        }
      });
  PartRows part{"FTN-6", o.ftn_steps, {}};
  for (const uint64_t b : o.ftn_steps) {
    std::vector<PaperRow>& rows = part.by_steps[b];
    for (const char* p : {"0,1", "4,5", "2,3"}) rows.push_back(at[b].by_pair[p]);
    rows.push_back(at[b].all_pairs);
    rows.push_back(at[b].all_six);
  }
  note_pretraining(budgets, "ftn6", o.ftn_steps, pretrain_seconds, MOFB_ENCODING_ONE_HOT);
  return part;
}

// The recovery against pretraining steps of one part: per row the control's and, at each
// budget, the pretrained agent's recovery (mean ± std, perfect seeds; with several recipes the
// better recipe's, as the paper reports).
std::string steps_table(const ReproduceOptions& o, const PartRows& part,
                        const std::vector<Recipe>& recipes) {
  const auto cell = [&](const PaperRow& r, AgentRole role) {
    Summary best;
    best.recovery_mean = -1;
    for (std::size_t k = 0; k < recipes.size(); ++k) {
      const Summary s = summarise(r.per_seed.at({k, role}));
      if (s.recovery_mean > best.recovery_mean) best = s;
    }
    return recovery_cell(best) + " (" + std::to_string(best.perfect) + "/" +
           std::to_string(o.seeds) + ")";
  };
  std::ostringstream md;
  md << "\n"
     << part.name << ": recovery against pretraining env steps (" << o.seeds << " seeds"
     << (recipes.size() > 1 ? ", the better recipe per cell" : "") << ")\n\n| experiment | paper |";
  if (o.control) md << " control |";
  for (const uint64_t b : part.steps) md << " " << b << " steps |";
  md << "\n|---|---|";
  if (o.control) md << "---|";
  for (std::size_t i = 0; i < part.steps.size(); ++i) md << "---|";
  md << "\n";
  const std::vector<PaperRow>& first = part.by_steps.at(part.steps.front());
  for (std::size_t r = 0; r < first.size(); ++r) {
    md << "| " << first[r].experiment << " | " << first[r].paper << " |";
    if (o.control) md << " " << cell(first[r], AgentRole::control) << " |";
    for (const uint64_t b : part.steps) {
      md << " " << cell(part.by_steps.at(b)[r], AgentRole::pretrained) << " |";
    }
    md << "\n";
  }
  return md.str();
}

// The results table: per role and recipe the recovery (mean ± std and perfect seeds) and the
// hypervolume; with one recipe also the archive's recovery; with several, the better recipe
// of each row (the paper reports the better strategy per layout); env steps and wall time.
std::string results_table(const ReproduceOptions& o, const std::vector<PaperRow>& rows,
                          const std::vector<Recipe>& recipes) {
  std::ostringstream md;
  std::vector<AgentRole> shown = roles(o);
  md << "| experiment | paper |";
  std::size_t columns = 2;
  for (const AgentRole role : shown) {
    for (const Recipe& r : recipes) {
      const std::string who =
          std::string(role_name(role)) + (recipes.size() > 1 ? ", " + r.name : "");
      md << " " << who << " recovery (" << o.seeds << " seeds) |";
      if (recipes.size() == 1) md << " " << who << " archive |";
      md << " " << who << " hypervolume |";
      columns += recipes.size() == 1 ? 3 : 2;
    }
    if (recipes.size() > 1) {
      md << " " << role_name(role) << ", better |";
      ++columns;
    }
  }
  md << " env steps (mean) | seconds (mean) |\n|";
  for (std::size_t c = 0; c < columns + 2; ++c) md << "---|";
  md << "\n";
  for (const PaperRow& r : rows) {
    md << "| " << r.experiment << " | " << r.paper << " |";
    std::vector<double> steps, seconds;
    for (const AgentRole role : shown) {
      double best = -1;
      for (std::size_t k = 0; k < recipes.size(); ++k) {
        const Summary s = summarise(r.per_seed.at({k, role}));
        best = std::max(best, s.recovery_mean);
        md << " " << recovery_cell(s) << " (of " << s.points << "; " << s.perfect << "/" << o.seeds
           << " perfect) |";
        if (recipes.size() == 1)
          md << " " << fixed(s.archive_mean, 2) << " ± " << fixed(s.archive_std, 2) << " |";
        md << " " << fixed(s.hypervolume_mean, 2) << " |";
        steps.push_back(s.env_steps_mean);
        seconds.push_back(s.seconds_mean);
      }
      if (recipes.size() > 1) md << " " << fixed(best, 2) << " |";
    }
    md << " " << fixed(mean_std(steps).first, 0) << " | " << fixed(mean_std(seconds).first, 2)
       << " |\n";
  }
  return md.str();
}

}  // namespace

void run_seed_paper(const ReproduceOptions& o, ReproduceContext& context) {
  check_pretraining_budgets(o.dst_steps, "--dst-steps");
  check_pretraining_budgets(o.ftn_steps, "--ftn-steps");
  make_dir(o.out);
  const auto total_start = std::chrono::steady_clock::now();
  std::vector<PaperRow> rows;
  nlohmann::json budgets = nlohmann::json::object();
  const std::vector<Recipe> recipes = protocol_recipes(o, o.search_budget);  // checks --protocol
  std::vector<PartRows> parts;
  if (o.wants("dst")) parts.push_back(run_dst(o, context, budgets));
  if (o.wants("ftn")) parts.push_back(run_ftn(o, context, budgets));
  std::string curves_md;
  nlohmann::json curves = nlohmann::json::array();
  for (const PartRows& part : parts) {
    const std::vector<PaperRow>& final_rows = part.by_steps.at(part.steps.back());
    rows.insert(rows.end(), final_rows.begin(), final_rows.end());
    if (part.steps.size() == 1) continue;
    curves_md += steps_table(o, part, recipes);
    for (const uint64_t b : part.steps) {
      nlohmann::json at = {{"part", part.name}, {"pretrain_env_steps", b}, {"rows", {}}};
      for (const PaperRow& r : part.by_steps.at(b)) at["rows"].push_back(row_json(r, recipes));
      curves.push_back(at);
    }
  }

  nlohmann::json extraction = {{"protocol", o.protocol}, {"recipes", nlohmann::json::array()}};
  for (const Recipe& r : recipes) {
    extraction["recipes"].push_back(
        {{"name", r.name},
         {"utility", r.chebyshev ? "chebyshev (automatic utopia reference)" : "linear"},
         {"pool_episodes", r.options.pool_episodes},
         {"pool_size", r.options.pool_size},
         {"gaussian_candidates", r.options.gaussian_count},
         {"subset_size", r.options.subset_size},
         {"episodes_per_candidate", r.options.episodes_per_candidate},
         {"eval_episodes", r.options.eval_episodes}});
  }
  if (o.protocol == "adaptive") {
    extraction["search_budget"] = {{"dst", o.search_budget}, {"ftn6", o.ftn_search_budget}};
  }
  nlohmann::json doc = {{"library_version", mofb_version_string()},
                        {"seeds", o.seeds},
                        {"extraction", extraction},
                        {"control", o.control},
                        {"budgets", budgets},
                        {"rows", nlohmann::json::array()},
                        {"wall_seconds", 0.0}};
  for (const PaperRow& r : rows) doc["rows"].push_back(row_json(r, recipes));
  if (!curves.empty()) doc["steps_curve"] = curves;
  const std::string stem = o.protocol == "whole-pool" ? "results" : "results_" + o.protocol;
  finish_results(o, context, stem, doc, results_table(o, rows, recipes) + curves_md,
                 "plot_fronts.py", "'" + o.out + "'", "}, plots beside each extraction's JSON",
                 total_start);
}

}  // namespace mofb_reproduce
