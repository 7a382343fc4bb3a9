// `mofb-reproduce continuous`: zero-shot Pareto fronts on continuous-control tasks under the
// morl-baselines protocol (docs/RESULTS.md, "Continuous control"), the pretrained agent next to
// the untrained control of the same architecture and seed, with the peers' published figures.
//
// Per environment and seed: reward-free pretraining (a checkpoint, reused with
// --reuse-agents); the control is the same architecture and seed with no update. Each is
// extracted by the same job (candidates, weights and seeds): 100 equally spaced weights, each
// weight's selection evaluated on 5 fresh episodes; the front is the non-dominated set of the
// selections' discounted returns (gamma 0.99), its hypervolume taken w.r.t. (-100, -100), and
// EUM over 50 equally spaced weights, as morl-baselines computes them. Env steps of pretraining
// and extraction and wall times are reported with every figure.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "explorer_index.h"
#include "output.h"
#include "reproduce_commands.h"
#include "results.h"

namespace mofb_reproduce {
namespace {

using Clock = std::chrono::steady_clock;
using mofb::Agent;
using mofb::Env;
using mofb::Job;
using mofb_cli::end_progress;
using mofb_cli::joined_names;
using mofb_cli::progress_line;
using mofb_cli::set_agent_params;
using mofb_cli::strategy_from;
using mofb_cli::write_text_file_atomically;
using nlohmann::json;

struct ContinuousOptions {
  std::vector<std::string> envs = {"mo-hopper-2d-v4", "mo-halfcheetah-v4"};
  std::string out = "continuous-results";
  unsigned seeds = 3;
  uint64_t steps = 200000;
  uint32_t threads = 0;
  uint32_t z_dim = 50, f_hidden = 256, b_hidden = 256;
  uint64_t actor_hidden = 256;
  std::vector<std::string> params;  // --set name=value for the continuous agent
  // Measured on mo-hopper-2d-v4 (docs/RESULTS.md, "Continuous control"): 256 Gaussian
  // candidates beside the pool beat the pool's 256 plus one reward embedding per weight.
  std::string strategy = "pool_plus_gaussian";
  uint32_t pool_size = 256, pool_episodes = 16, gaussians = 256;
  uint32_t weights = 100, eval_episodes = 5, eum_weights = 50;
  double gamma = 0.99;
  std::vector<double> reference = {-100.0, -100.0};
  bool reuse_agents = false, control = true, quiet = false, plots = true, explorer = true;
  bool select_discounted = true;
};

// The peers' figures (docs/RESULTS.md gives the sources): morl-baselines' runs as plotted by
// openrlbenchmark (static/morl_continuous.png), read off the plot, at 100k-400k env steps with
// rewards, one run per preference set.
struct Peer {
  const char* method;
  double hypervolume, eum;
  const char* budget;
};
const std::map<std::string, std::vector<Peer>>& peers() {
  static const std::map<std::string, std::vector<Peer>> table = {
      {"mo-hopper-2d-v4",
       {{"GPI-PD", 107000, 215, "200k steps"},
        {"GPI-LS", 105000, 212, "200k steps"},
        {"CAPQL", 79000, 175, "200k steps"},
        {"PGMORL", 25000, 53, "400k steps"}}},
      {"mo-halfcheetah-v4",
       {{"GPI-LS", 53000, 290, "200k steps"},
        {"GPI-PD", 47000, 250, "100k steps"},
        {"CAPQL", 39000, 165, "200k steps"},
        {"PGMORL", 10000, 0, "400k steps"}}},
  };
  return table;
}

// Two-objective fronts: the non-dominated points (maximisation), their hypervolume w.r.t. ref,
// and the expected utility over `count` equally spaced weights. Written here for two objectives
// only (the tasks this command runs); the library's own metrics work on the undiscounted front.
std::vector<std::array<double, 2>> nondominated(std::vector<std::array<double, 2>> points) {
  std::sort(points.begin(), points.end(),
            [](const auto& a, const auto& b) { return a[0] != b[0] ? a[0] > b[0] : a[1] > b[1]; });
  std::vector<std::array<double, 2>> front;
  for (const auto& p : points) {
    if (front.empty() || p[1] > front.back()[1]) front.push_back(p);
  }
  return front;
}

double hypervolume(const std::vector<std::array<double, 2>>& front,
                   const std::vector<double>& ref) {
  double area = 0, previous_y = ref[1];
  // front is sorted by x descending with y ascending.
  for (const auto& p : front) {
    if (p[0] <= ref[0] || p[1] <= previous_y) continue;
    area += (p[0] - ref[0]) * (p[1] - previous_y);
    previous_y = p[1];
  }
  return area;
}

double expected_utility(const std::vector<std::array<double, 2>>& points, unsigned count) {
  double total = 0;
  for (unsigned k = 0; k < count; ++k) {
    const double w = count == 1 ? 0.5 : static_cast<double>(k) / (count - 1);
    double best = -1e300;
    for (const auto& p : points) best = std::max(best, w * p[0] + (1 - w) * p[1]);
    total += best;
  }
  return total / count;
}

struct Figures {
  double hypervolume = 0, eum = 0, pretrain_seconds = 0, extract_seconds = 0;
  uint64_t pretrain_steps = 0, extract_steps = 0;
  std::size_t front_points = 0;
  std::vector<std::array<double, 2>> front;
};

// Extracts `agent` on `env_id` and measures the front of its selections' discounted returns.
Figures extract(const Agent& agent, const std::string& env_id, bool untrained,
                const ContinuousOptions& o, uint64_t seed, const std::string& export_path) {
  Env env(env_id);
  mofb_job_options options = mofb::job_options();
  options.strategy = strategy_from(o.strategy);
  options.pool_size = o.pool_size;
  options.pool_episodes = o.pool_episodes;
  options.gaussian_count = o.gaussians;
  options.eval_episodes = o.eval_episodes;
  options.gamma = o.gamma;
  options.num_threads = o.threads;
  options.seed = seed;
  if (untrained) options.flags |= MOFB_JOB_ALLOW_UNTRAINED;
  // The protocol scores discounted returns: each weight takes the candidate best under them.
  if (o.select_discounted) options.flags |= MOFB_JOB_SELECT_DISCOUNTED;
  Job job(agent, env, options);
  job.generate_weights(MOFB_WEIGHTS_EVENLY_SPACED, o.weights);
  job.set_hv_reference(o.reference);
  const auto start = Clock::now();
  job.run();
  Figures f;
  f.extract_seconds = seconds_since(start);
  f.extract_steps = job.info().total_env_steps;
  job.export_to(export_path, MOFB_EXPORT_JSON);
  if (o.explorer) job.export_to(explorer_path_for(export_path), MOFB_EXPORT_HTML);
  std::ifstream in(export_path);
  const json doc = json::parse(in);
  std::vector<std::array<double, 2>> points;
  for (const json& s : doc.at("selections")) {
    const auto r = s.at("evaluated_discounted").get<std::vector<double>>();
    points.push_back({r.at(0), r.at(1)});
  }
  f.front = nondominated(points);
  f.front_points = f.front.size();
  f.hypervolume = hypervolume(f.front, o.reference);
  f.eum = expected_utility(points, o.eum_weights);
  return f;
}

json figures_json(const Figures& f) {
  json front = json::array();
  for (const auto& p : f.front) front.push_back({p[0], p[1]});
  return {{"hypervolume", f.hypervolume},           {"eum", f.eum},
          {"front_points", f.front_points},         {"front", front},
          {"pretrain_env_steps", f.pretrain_steps}, {"pretrain_seconds", f.pretrain_seconds},
          {"extract_env_steps", f.extract_steps},   {"extract_seconds", f.extract_seconds}};
}

// The agent options of one seed (the pretrained agent's and its control's).
mofb_agent_options agent_options_of(const ContinuousOptions& o, unsigned seed) {
  mofb_agent_options options = mofb::agent_options();
  options.z_dim = o.z_dim;
  options.f_hidden = o.f_hidden;
  options.b_hidden = o.b_hidden;
  options.actor_hidden = o.actor_hidden;
  options.seed = seed;
  options.num_threads = o.threads;
  return options;
}

// The agent of one seed: loaded when --reuse-agents finds it, else pretrained and saved.
Agent pretrained_agent(const std::string& env_id, unsigned seed, const ContinuousOptions& o,
                       const std::string& path, Figures& f) {
  if (o.reuse_agents && std::filesystem::exists(path)) {
    Agent agent = Agent::load(path);
    f.pretrain_steps = agent.info().env_steps;
    return agent;
  }
  Env env(env_id);
  Agent agent(env, agent_options_of(o, seed));
  if (!agent.continuous()) {
    throw std::runtime_error("'" + env_id +
                             "' has discrete actions: see `mofb-reproduce discrete`");
  }
  set_agent_params(agent, o.params);
  const auto start = Clock::now();
  agent.train(env, o.steps, std::max<uint64_t>(o.steps / 20, 1), [&](const mofb_train_progress& p) {
    if (!o.quiet) {
      char line[200];
      std::snprintf(line, sizeof line, "  %s seed %u: %llu/%llu steps, %llu updates",
                    env_id.c_str(), seed, (unsigned long long)p.done, (unsigned long long)p.total,
                    (unsigned long long)p.updates);
      progress_line(line, true);
    }
    return true;
  });
  f.pretrain_seconds = seconds_since(start);
  f.pretrain_steps = agent.info().env_steps;
  agent.save(path);
  return agent;
}

void run_continuous(const ContinuousOptions& o) {
  std::filesystem::create_directories(o.out);
  json results = {{"protocol",
                   {{"weights", o.weights},
                    {"eval_episodes", o.eval_episodes},
                    {"gamma", o.gamma},
                    {"reference", o.reference},
                    {"eum_weights", o.eum_weights},
                    {"strategy", o.strategy},
                    {"select_discounted", o.select_discounted},
                    {"pool_size", o.pool_size},
                    {"pool_episodes", o.pool_episodes},
                    {"gaussians", o.gaussians}}},
                  {"pretraining",
                   {{"steps", o.steps},
                    {"z_dim", o.z_dim},
                    {"f_hidden", o.f_hidden},
                    {"b_hidden", o.b_hidden},
                    {"actor_hidden", o.actor_hidden},
                    {"set", o.params}}},
                  {"library_version", mofb_version_string()},
                  {"environments", json::object()}};
  std::ostringstream md;
  md << "# Zero-shot fronts on continuous control (morl-baselines protocol)\n\n"
     << "`mofb-reproduce continuous` (libmofb " << mofb_version_string() << "): " << o.weights
     << " equally spaced weights x " << o.eval_episodes << " evaluation episodes, returns "
     << "discounted by " << o.gamma << ", hypervolume w.r.t. (" << o.reference[0] << ", "
     << o.reference[1] << "), EUM over " << o.eum_weights << " weights. One reward-free "
     << "pretraining of " << o.steps << " env steps per seed; the control has the same "
     << "architecture and seed and no update; both are extracted by the same job (" << o.strategy
     << ", pool " << o.pool_size << " from " << o.pool_episodes << " rollouts, " << o.gaussians
     << " Gaussian latents" << (o.select_discounted ? ", selection on discounted estimates" : "")
     << ").\n\n";
  for (const std::string& env_id : o.envs) {
    json per_env = {{"seeds", json::array()}};
    std::vector<double> hv, eum, control_hv, control_eum;
    double pretrain_seconds = 0, extract_seconds = 0;
    uint64_t extract_steps = 0;
    for (unsigned seed = 0; seed < o.seeds; ++seed) {
      const std::string stem = o.out + "/" + env_id + "-seed" + std::to_string(seed);
      Figures trained;
      const Agent agent = pretrained_agent(env_id, seed, o, stem + ".mofb", trained);
      if (!o.quiet) end_progress();
      const Figures extracted = extract(agent, env_id, false, o, seed, stem + "-extraction.json");
      trained.hypervolume = extracted.hypervolume;
      trained.eum = extracted.eum;
      trained.front = extracted.front;
      trained.front_points = extracted.front_points;
      trained.extract_steps = extracted.extract_steps;
      trained.extract_seconds = extracted.extract_seconds;
      json row = {{"seed", seed}, {"pretrained", figures_json(trained)}};
      hv.push_back(trained.hypervolume);
      eum.push_back(trained.eum);
      pretrain_seconds += trained.pretrain_seconds;
      extract_seconds += trained.extract_seconds;
      extract_steps += trained.extract_steps;
      if (o.control) {
        Env env(env_id);
        const Agent untrained(env, agent_options_of(o, seed));
        const Figures c = extract(untrained, env_id, true, o, seed, stem + "-control.json");
        row["control"] = figures_json(c);
        control_hv.push_back(c.hypervolume);
        control_eum.push_back(c.eum);
      }
      if (!o.quiet) {
        std::cerr << env_id << " seed " << seed << ": HV " << fixed(trained.hypervolume, 0)
                  << ", EUM " << fixed(trained.eum, 1)
                  << (o.control ? ", control HV " + fixed(control_hv.back(), 0) : "") << "\n";
      }
      per_env["seeds"].push_back(row);
    }
    const auto [hv_mean, hv_std] = mean_std(hv);
    const auto [eum_mean, eum_std] = mean_std(eum);
    const auto [control_hv_mean, control_hv_std] = mean_std(control_hv);
    const auto [control_eum_mean, control_eum_std] = mean_std(control_eum);
    per_env["mean"] = {{"hypervolume", hv_mean},
                       {"hypervolume_std", hv_std},
                       {"eum", eum_mean},
                       {"eum_std", eum_std},
                       {"control_hypervolume", control_hv_mean},
                       {"control_eum", control_eum_mean},
                       {"pretrain_seconds", pretrain_seconds / o.seeds},
                       {"extract_seconds", extract_seconds / o.seeds},
                       {"extract_env_steps", extract_steps / o.seeds}};
    results["environments"][env_id] = per_env;
    md << "## " << env_id << "\n\n| agent | hypervolume | EUM | env steps | wall time |\n"
       << "|---|---|---|---|---|\n"
       << "| FB, pretrained (" << o.seeds << " seeds) | " << fixed(hv_mean, 0) << " ± "
       << fixed(hv_std, 0) << " | " << fixed(eum_mean, 1) << " ± " << fixed(eum_std, 1) << " | "
       << o.steps << " reward-free + " << extract_steps / std::max(1u, o.seeds) << " extraction | "
       << fixed(pretrain_seconds / o.seeds / 60, 1) << " + "
       << fixed(extract_seconds / o.seeds / 60, 1) << " min |\n";
    if (o.control) {
      md << "| untrained control | " << fixed(control_hv_mean, 0) << " ± "
         << fixed(control_hv_std, 0) << " | " << fixed(control_eum_mean, 1) << " ± "
         << fixed(control_eum_std, 1) << " | same extraction | |\n";
    }
    const auto peer = peers().find(env_id);
    if (peer != peers().end()) {
      for (const Peer& p : peer->second) {
        md << "| " << p.method << " (morl-baselines, with rewards) | ≈" << fixed(p.hypervolume, 0)
           << " | ≈" << fixed(p.eum, 0) << " | " << p.budget << " | |\n";
      }
    }
    md << "\n";
  }
  write_text_file_atomically(o.out + "/continuous.json", results.dump(2) + "\n");
  write_text_file_atomically(o.out + "/continuous.md", md.str());
  std::cout << md.str();
  if (o.plots) run_plot_script("plot_continuous.py", "'" + o.out + "'", o.quiet);
  if (o.explorer) {
    const std::size_t pages = write_explorer_index(o.out, "libmofb continuous reproduction");
    std::cout << "front explorer: " << o.out << "/index.html links " << pages << " pages\n";
  }
  std::cout << "wrote " << o.out << "/continuous.{md,json" << (o.plots ? ",-<env>.png" : "")
            << "} and each seed's checkpoint and extraction JSON\n";
}

}  // namespace

void add_continuous_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "continuous",
      "Zero-shot fronts on continuous-control tasks (MO-MuJoCo) under the morl-baselines "
      "protocol, pretrained against the untrained control, with the peers' figures");
  auto o = std::make_shared<ContinuousOptions>();
  cmd->add_option("--env", o->envs, "Environment ids (the MuJoCo ones need the MuJoCo plugin)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "Pretraining seeds (0 .. N-1)")->capture_default_str();
  cmd->add_option("--steps", o->steps, "Reward-free pretraining env steps per seed")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "Threads, 0 = one per CPU (results do not depend on it)")
      ->capture_default_str();
  cmd->add_option("--z-dim", o->z_dim, "Latent dimension d")->capture_default_str();
  cmd->add_option("--f-hidden", o->f_hidden, "Width of F's layers")->capture_default_str();
  cmd->add_option("--b-hidden", o->b_hidden, "Width of B's layers")->capture_default_str();
  cmd->add_option("--actor-hidden", o->actor_hidden, "Width of the actor's layers")
      ->capture_default_str();
  cmd->add_option("--set", o->params,
                  "A continuous agent's hyperparameter, name=value "
                  "(repeatable; `mofb pretrain --help` lists them)");
  cmd->add_option("--strategy", o->strategy,
                  "Candidates: " + joined_names(MOFB_ENUM_CANDIDATE_STRATEGY))
      ->capture_default_str();
  cmd->add_option("--pool-size", o->pool_size, "Pool transitions embedded as candidates")
      ->capture_default_str();
  cmd->add_option("--pool-episodes", o->pool_episodes, "Pool rollouts")->capture_default_str();
  cmd->add_option("--gaussians", o->gaussians, "Gaussian candidates")->capture_default_str();
  cmd->add_option("--weights", o->weights, "Equally spaced weights")->capture_default_str();
  cmd->add_option("--eval-episodes", o->eval_episodes, "Evaluation episodes per weight")
      ->capture_default_str();
  cmd->add_option("--eum-weights", o->eum_weights, "Weights of the EUM")->capture_default_str();
  cmd->add_option("--gamma", o->gamma, "Discount of the reported returns")->capture_default_str();
  cmd->add_option("--reference", o->reference, "Hypervolume reference point")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  cmd->add_flag("--reuse-agents", o->reuse_agents, "Load each seed's checkpoint if it exists");
  cmd->add_flag("!--select-undiscounted", o->select_discounted,
                "Select on undiscounted estimates (by default on the discounted returns the "
                "protocol scores, MOFB_JOB_SELECT_DISCOUNTED)");
  cmd->add_flag("!--no-control", o->control, "Skip the untrained control");
  cmd->add_flag("-q,--quiet", o->quiet, "No per-seed log");
  cmd->add_flag("!--no-plots", o->plots, "Do not draw the PNG plots");
  cmd->add_flag("!--no-explorer", o->explorer,
                "Do not write the front explorer pages (NAME.html beside each extraction's JSON, "
                "and index.html)");
  cmd->callback([o] { run_continuous(*o); });
}

}  // namespace mofb_reproduce
