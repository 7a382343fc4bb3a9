// `mofb extract`: zero-shot Pareto extraction from a checkpoint on one or more environments,
// printed as a recovery table (and optionally written as JSON / CSV).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "extract_context.h"
#include "job_option_flags.h"
#include "output.h"

namespace mofb_cli {
namespace {

// The library's defaults, but every CPU for the rollouts (as `mofb pretrain`).
mofb_job_options cli_job_defaults() {
  mofb_job_options options = mofb::job_options();
  options.num_threads = 0;
  return options;
}

struct ExtractOptions {
  std::vector<std::string> agents;
  std::vector<std::string> envs;
  uint32_t weights = 0;  // 0: 121 for 2 objectives, else the lattice with 4 divisions
  std::string scheme = "auto";
  std::string strategy = "pool_plus_gaussian";
  std::vector<uint32_t> objectives;
  std::string utility = "linear";
  std::vector<double> chebyshev_reference;
  mofb_job_options job = cli_job_defaults();
  std::string json_path, csv_path, html_path;
  bool show_fronts = false;
  bool quiet = false;
  bool json = false;
  bool allow_untrained = false;
  bool select_discounted = false;
  std::string normalisation = "archive";
  std::string protocol = "whole_pool";
};

const char* phase_name(int32_t phase) {
  switch (phase) {
    case MOFB_PHASE_POOL:
      return "pool rollouts";
    case MOFB_PHASE_PRESCORE:
      return "prescoring";
    case MOFB_PHASE_ESTIMATE:
      return "candidate rollouts";
    case MOFB_PHASE_EVALUATE:
      return "evaluation";
    case MOFB_PHASE_SEARCH:
      return "adaptive search";
    default:
      return "";
  }
}

// The progress line of a job; the end of each phase is a milestone (a line of its own in a log).
bool print_job_progress(const mofb_job_progress& p) {
  char line[160];
  std::snprintf(line, sizeof line, "  %-18s %8llu/%-8llu  %10llu env steps  %6.1fs ",
                phase_name(p.phase), (unsigned long long)p.done, (unsigned long long)p.total,
                (unsigned long long)p.env_steps, p.elapsed_seconds);
  progress_line(line, p.done == p.total);
  return true;
}

// Output files of one run when several are extracted: NAME.json -> NAME.TAG.json.
std::string tagged_path(const std::string& path, const std::string& tag) {
  if (tag.empty() || path.empty()) return path;
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return path + "." + tag;
  return path.substr(0, dot) + "." + tag + path.substr(dot);
}

// The checkpoint's file name without directory and extension: its label in tables and files.
std::string agent_label(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = name.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

void run_extract(const ExtractOptions& o, const ExtractContext& context) {
  mofb_job_options options = o.job;
  options.strategy = strategy_from(o.strategy);
  if (o.allow_untrained) options.flags |= MOFB_JOB_ALLOW_UNTRAINED;
  if (o.select_discounted) options.flags |= MOFB_JOB_SELECT_DISCOUNTED;
  // "all" is 1.1's spelling of all_candidates.
  const std::string normalisation = o.normalisation == "all" ? "all_candidates" : o.normalisation;
  if (enum_option(MOFB_ENUM_NORMALISATION, normalisation, "--normalisation") ==
      MOFB_NORMALISATION_ALL_CANDIDATES)
    options.flags |= MOFB_JOB_NORMALISE_OVER_ALL_CANDIDATES;
  const bool several_envs = o.envs.size() > 1, several_agents = o.agents.size() > 1;
  std::vector<std::vector<std::string>> rows;
  nlohmann::json summary = nlohmann::json::array();
  for (const std::string& agent_path : o.agents) {
    Agent agent = Agent::load(agent_path);
    agent.set_threads(1);
    const std::string label = agent_label(agent_path);
    for (const std::string& id : o.envs) {
      Env env(id);
      Job job(agent, env, options);
      if (!o.objectives.empty()) job.set_objectives(o.objectives);
      mofb_job_info info = job.info();
      const uint32_t dim = info.num_objectives;
      std::string scheme = o.scheme;
      const int32_t weight_scheme =
          o.scheme == "auto"
              ? (dim == 2 ? MOFB_WEIGHTS_EVENLY_SPACED : MOFB_WEIGHTS_SIMPLEX_LATTICE)
              : enum_option(MOFB_ENUM_WEIGHT_SCHEME, o.scheme, "--scheme");
      if (weight_scheme == MOFB_WEIGHTS_SIMPLEX_LATTICE) {
        job.generate_weights(MOFB_WEIGHTS_SIMPLEX_LATTICE, o.weights != 0 ? o.weights : 4);
      } else {
        job.generate_weights(static_cast<mofb_weight_scheme>(weight_scheme),
                             o.weights != 0 ? o.weights : 121, o.job.seed);
      }
      const int32_t utility = enum_option(MOFB_ENUM_UTILITY_KIND, o.utility, "--utility");
      if (utility == MOFB_UTILITY_CHEBYSHEV)
        job.set_utility(MOFB_UTILITY_CHEBYSHEV, o.chebyshev_reference);
      if (!o.quiet)
        std::fprintf(stderr, "%s%s:\n", several_agents ? (label + " on ").c_str() : "", id.c_str());
      context.run_job(job, o.quiet ? mofb::JobProgressFn() : print_job_progress);
      if (!o.quiet) end_progress();
      info = job.info();
      const std::string tag = std::string(several_agents ? label : "") +
                              (several_agents && several_envs ? "." : "") +
                              (several_envs ? id : "");
      const std::string json_path = tagged_path(o.json_path, tag);
      const std::string csv_path = tagged_path(o.csv_path, tag);
      const std::string html_path = tagged_path(o.html_path, tag);
      if (!json_path.empty() && context.writes_outputs) job.export_to(json_path, MOFB_EXPORT_JSON);
      if (!csv_path.empty() && context.writes_outputs) job.export_to(csv_path, MOFB_EXPORT_CSV);
      if (!html_path.empty() && context.writes_outputs) job.export_to(html_path, MOFB_EXPORT_HTML);
      nlohmann::json entry = {{"agent", agent_path},
                              {"env", id},
                              {"weights", info.num_weights},
                              {"candidates", info.num_candidates},
                              {"env_steps", info.last_run_env_steps},
                              {"seconds", info.last_run_seconds}};
      for (const mofb_front_kind which : {MOFB_FRONT_SELECTED, MOFB_FRONT_ARCHIVE}) {
        const mofb_front_metrics m = job.metrics(which);
        const std::string kind = mofb::enum_name(MOFB_ENUM_FRONT_KIND, which);
        entry[kind] = nlohmann::json::parse(mofb::metrics_json(m));  // the library's keys
        std::vector<std::string> row;
        if (several_agents) row.push_back(label);
        const std::vector<std::string> cells = {
            id,
            kind,
            std::to_string(m.points),
            m.has_reference ? std::to_string(m.recovered) + "/" + std::to_string(m.reference_size)
                            : "-",
            format_number(m.hypervolume),
            m.has_reference ? format_number(m.igd) : "-",
            format_number(m.eum),
            std::to_string(info.num_candidates),
            std::to_string(info.last_run_env_steps),
            format_number(info.last_run_seconds)};
        row.insert(row.end(), cells.begin(), cells.end());
        rows.push_back(row);
        if (o.show_fronts && !o.json) {
          const mofb::Points points = job.front(which);
          std::ostringstream line;
          line << id << " " << kind << " front:";
          for (size_t i = 0; i < points.size(); ++i) {
            line << " (";
            for (uint32_t k = 0; k < dim; ++k)
              line << (k ? "," : "") << format_number(points[i][k]);
            line << ")";
          }
          std::cerr << line.str() << '\n';
        }
      }
      summary.push_back(entry);
    }
  }
  if (!context.writes_outputs) return;
  if (o.json) {
    std::cout << summary.dump(2) << '\n';
    return;
  }
  std::vector<std::string> header = {"env", "front", "points",     "recovered", "hypervolume",
                                     "IGD", "EUM",   "candidates", "env steps", "seconds"};
  if (several_agents) header.insert(header.begin(), "agent");
  print_table(header, rows);
}

}  // namespace

void add_extract_command(CLI::App& app, const ExtractContext& context) {
  auto* cmd = app.add_subcommand(
      "extract",
      "Extract Pareto fronts from a pretrained agent, zero-shot, and print the recovery table");
  auto o = std::make_shared<ExtractOptions>();
  cmd->add_option(
         "--agent", o->agents,
         "Checkpoint(s) written by `mofb pretrain`, comma-separated (e.g. a pretrained agent and "
         "its untrained control: one table, an agent column)")
      ->required()
      ->delimiter(',');
  cmd->add_option("--env", o->envs,
                  "Environment id(s), comma-separated; each must have the agent's spaces")
      ->required()
      ->delimiter(',');
  cmd->add_option("--weights", o->weights,
                  "Number of weights (for --scheme lattice: divisions); default 121, lattice 4");
  cmd->add_option("--scheme", o->scheme,
                  "Weights: auto (even for 2 objectives, else lattice), " +
                      joined_names(MOFB_ENUM_WEIGHT_SCHEME))
      ->capture_default_str();
  cmd->add_option("--strategy", o->strategy,
                  "Candidates: " + joined_names(MOFB_ENUM_CANDIDATE_STRATEGY))
      ->capture_default_str();
  cmd->add_option("--protocol", o->protocol,
                  "Selection protocol: " + joined_names(MOFB_ENUM_JOB_PROTOCOL) +
                      " (every weight chooses from every candidate; or the seed paper's per-weight "
                      "random subsets of 96 candidates, 3 estimation and 20 evaluation episodes, "
                      "the library's preset); options given explicitly win")
      ->capture_default_str();
  auto job_flags = std::make_shared<JobOptionFlags>(*cmd, o->job);
  cmd->add_option("--objectives", o->objectives, "Objective indices, comma-separated (default all)")
      ->delimiter(',');
  cmd->add_option("--utility", o->utility, joined_names(MOFB_ENUM_UTILITY_KIND))
      ->capture_default_str();
  cmd->add_option("--chebyshev-ref", o->chebyshev_reference,
                  "Chebyshev reference point, comma-separated")
      ->delimiter(',');
  cmd->add_option(
      "--json", o->json_path,
      "Write the full results as JSON to FILE (FILE.AGENT.ENV.json for several agents or envs)");
  cmd->add_option("--csv", o->csv_path, "Write one row per weight as CSV to FILE");
  cmd->add_option(
      "--html", o->html_path,
      "Write the front explorer to FILE: one self-contained page with the fronts, every "
      "weight's choice, preference controls and the chosen policies' episodes");
  cmd->add_option("--normalisation", o->normalisation,
                  "What the automatic Chebyshev utility is normalised over: " +
                      joined_names(MOFB_ENUM_NORMALISATION) +
                      " (the ideal and nadir of the non-dominated candidates; or every candidate's "
                      "estimate, as in 1.0, 'all' in 1.1)")
      ->capture_default_str();
  cmd->add_flag("--select-discounted", o->select_discounted,
                "Select each weight's candidate on its return discounted by --gamma (what the "
                "hypervolume scores) instead of its undiscounted one");
  cmd->add_flag("--allow-untrained", o->allow_untrained,
                "Accept an agent that took no gradient update (`mofb pretrain --steps 0`): the "
                "untrained-network control");
  cmd->add_flag("--fronts", o->show_fronts, "Also print the fronts' points (to stderr)");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress line");
  cmd->add_flag("--print-json", o->json, "Print the summary as JSON instead of the table");
  cmd->callback([o, job_flags, &context] {
    // The protocol's presets under the options given explicitly.
    mofb_job_options base = cli_job_defaults();
    mofb::check(mofb_job_options_apply_protocol(
        &base, enum_option(MOFB_ENUM_JOB_PROTOCOL, o->protocol, "--protocol")));
    o->job = job_flags->given_over(base, o->job);
    run_extract(*o, context);
  });
}

}  // namespace mofb_cli
