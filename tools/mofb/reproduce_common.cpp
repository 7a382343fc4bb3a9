#include "reproduce_common.h"

#include "explorer_index.h"
#include "job_runner.h"
#include "reproduce_tasks.h"

#include <sys/stat.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace mofb_cli {

bool ReproduceOptions::wants(const std::string& part) const {
  return std::find(only.begin(), only.end(), part) != only.end();
}

void ReproduceOptions::log(const std::string& line) const {
  if (log_line(line) && !quiet) std::cerr << line << std::endl;
}

const char* role_name(AgentRole role) {
  return role == AgentRole::pretrained ? "pretrained" : "control";
}

namespace {

bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// A checkpoint at `path` that a previous run wrote for the same role, budget and --set values.
bool load_matching(Agent& agent, const std::string& path, uint64_t steps,
                   const std::vector<std::string>& params) {
  if (!file_exists(path)) return false;
  Agent loaded;
  try {
    loaded = Agent::load(path);
  } catch (const mofb::Error&) {
    return false;  // unreadable or from another version: trained afresh and overwritten
  }
  if (loaded.info().env_steps != steps || !agent_params_match(loaded, params)) return false;
  agent = std::move(loaded);
  return true;
}

}  // namespace

Agent new_agent(const Env& env, int32_t encoding, uint64_t seed, const ReproduceOptions& o) {
  mofb_agent_options options = mofb::agent_options();
  options.encoding = encoding;
  options.seed = seed;
  options.num_threads = o.threads;
  Agent agent(env, options);
  set_agent_params(agent, o.agent_params);  // both roles: the same architecture and settings
  return agent;
}

double make_agent_through(Agent& agent, const std::string& env_id, int32_t encoding,
                          const std::vector<uint64_t>& steps, uint64_t seed,
                          const std::vector<std::string>& paths, const ReproduceOptions& o) {
  const std::string who = env_id + " seed " + std::to_string(seed) + ": ";
  const bool control = steps.size() == 1 && steps[0] == 0;
  if (o.reuse_agents) {
    bool all_there = true;
    for (std::size_t i = 0; i < steps.size() && all_there; ++i) {
      all_there = load_matching(agent, paths[i], steps[i], o.agent_params);
    }
    if (all_there) {  // `agent` holds the last budget's checkpoint
      agent.set_threads(o.threads);
      o.log(who + (control ? "control" : "pretrained") + " agent loaded from " + paths.back());
      return 0.0;
    }
  }
  Env env(env_id);
  agent = new_agent(env, encoding, seed, o);
  // The random warm-up takes at most a fifth of the first budget, so that even a toy budget
  // trains (the default budgets are far above five warm-ups and keep the default warm-up).
  if (!control && agent.param("random_steps") > static_cast<double>(steps[0] / 5)) {
    agent.set_param("random_steps", static_cast<double>(steps[0] / 5));
  }
  double seconds = 0.0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (steps[i] != 0) {
      // Training in chunks continues the previous chunk exactly (the C API's mofb_agent_train),
      // so the checkpoint at each budget is the one a run of that budget alone would write.
      const auto start = std::chrono::steady_clock::now();
      agent.train(env, steps[i] - (i == 0 ? 0 : steps[i - 1]));
      seconds += seconds_since(start);
      o.log(who + "pretrained " + std::to_string(steps[i]) + " steps in " + fixed(seconds, 1) +
            " s");
    }
    agent.save(paths[i]);
  }
  return seconds;
}

std::vector<AgentRole> roles(const ReproduceOptions& o) {
  if (o.control) return {AgentRole::pretrained, AgentRole::control};
  return {AgentRole::pretrained};
}

void check_pretraining_budgets(const std::vector<uint64_t>& steps, const std::string& option) {
  if (steps.empty()) throw std::runtime_error(option + " needs at least one budget");
  if (steps.size() > 1 && steps[0] == 0) {
    throw std::runtime_error(option + ": a list of budgets starts above 0 (the control is 0)");
  }
  for (std::size_t i = 1; i < steps.size(); ++i) {
    if (steps[i] <= steps[i - 1]) {
      throw std::runtime_error(option + " must list budgets in increasing order, not " +
                               std::to_string(steps[i - 1]) + " then " + std::to_string(steps[i]));
    }
  }
}

namespace {

// Where a budget's checkpoint and extractions go.
std::string budget_dir(const std::string& seed_dir, const std::vector<uint64_t>& steps,
                       uint64_t budget) {
  if (steps.size() == 1 || budget == 0) return seed_dir;
  return seed_dir + "/steps" + std::to_string(budget);
}

}  // namespace

void for_each_seed_agent_at(const ReproduceOptions& o, const std::vector<AgentRole>& roles,
                            const std::string& subdir, const std::string& env_id, int32_t encoding,
                            const std::vector<uint64_t>& steps, const SeedBudgetAgentFn& body) {
  for (uint32_t seed = 0; seed < o.seeds; ++seed) {
    const std::string dir = o.out + "/" + subdir + "/seed" + std::to_string(seed);
    make_dir(dir);
    for (const AgentRole role : roles) {
      // The pretrained agent trains once through every budget, a checkpoint at each; the
      // control is the same untrained agent for all of them.
      const std::vector<uint64_t> budgets =
          role == AgentRole::pretrained ? steps : std::vector<uint64_t>{0};
      std::vector<std::string> paths;
      for (const uint64_t b : budgets) {
        const std::string at = budget_dir(dir, steps, b);
        make_dir(at);
        paths.push_back(at + (role == AgentRole::pretrained ? "/agent.mofb" : "/control.mofb"));
      }
      run_task(
          o, subdir + " seed " + std::to_string(seed) + " " + role_name(role),
          [&](Agent& agent) {
            return make_agent_through(agent, env_id, encoding, budgets, seed, paths, o);
          },
          [&] { return new_agent(Env(env_id), encoding, seed, o); },
          [&](const Agent& last, double seconds) {
            for (std::size_t i = 0; i < budgets.size(); ++i) {
              const uint64_t b = budgets[i];
              if (i + 1 == budgets.size()) {
                body(seed, role, b, last, budget_dir(dir, steps, b), seconds);
                continue;
              }
              // An earlier budget: its checkpoint, which this task has just written (or the
              // untrained stand-in when the task's outcomes are recorded by another process).
              const Agent at = current_task_mode() == TaskMode::run
                                   ? Agent::load(paths[i])
                                   : new_agent(Env(env_id), encoding, seed, o);
              body(seed, role, b, at, budget_dir(dir, steps, b), seconds);
            }
          });
    }
  }
}

void for_each_seed_agent(const ReproduceOptions& o, const std::vector<AgentRole>& roles,
                         const std::string& subdir, const std::string& env_id, int32_t encoding,
                         uint64_t steps, const SeedAgentFn& body) {
  for_each_seed_agent_at(
      o, roles, subdir, env_id, encoding, {steps},
      [&](uint32_t seed, AgentRole role, uint64_t, const Agent& agent, const std::string& dir,
          double seconds) { body(seed, role, agent, dir, seconds); });
}

void for_each_objective_pair(Job& job, uint32_t num_objectives, uint32_t num_weights,
                             const std::function<void(uint32_t i, uint32_t j)>& body) {
  for (uint32_t i = 0; i < num_objectives; ++i) {
    for (uint32_t j = i + 1; j < num_objectives; ++j) {
      job.set_objectives({i, j});
      job.generate_weights(MOFB_WEIGHTS_EVENLY_SPACED, num_weights);
      body(i, j);
    }
  }
}

void finish_results(const ReproduceOptions& o, const std::string& stem, nlohmann::json& doc,
                    const std::string& markdown, const std::string& plot_script,
                    const std::string& plot_args, const std::string& plot_note,
                    std::chrono::steady_clock::time_point start) {
  if (!writes_outputs()) return;  // the first pass of an MPI run: rank 0 writes them later
  doc["wall_seconds"] = seconds_since(start);
  write_text_file_atomically(o.out + "/" + stem + ".json", doc.dump(2) + "\n");
  write_text_file_atomically(o.out + "/" + stem + ".md", markdown);
  std::cout << markdown;
  if (o.plots) run_plot_script(plot_script, plot_args, o.quiet);
  const std::size_t pages = write_explorer_index(o.out, "libmofb reproduction: " + stem);
  std::cout << "\nwall time " << fixed(seconds_since(start), 1) << " s; results in " << o.out << "/"
            << stem << ".{md,json" << (o.plots ? plot_note : std::string("}")) << '\n';
  if (pages != 0) {
    std::cout << "front explorer: " << o.out << "/index.html links " << pages << " pages\n";
  }
}

Outcome& Outcome::operator+=(const Outcome& other) {
  recovered += other.recovered;
  archive_recovered += other.archive_recovered;
  reference_size += other.reference_size;
  candidates = std::max(candidates, other.candidates);
  hypervolume += other.hypervolume;
  archive_hypervolume += other.archive_hypervolume;
  seconds += other.seconds;
  env_steps += other.env_steps;
  return *this;
}

Recipe whole_pool_recipe(uint32_t pool_episodes, uint32_t pool_size, uint32_t gaussians) {
  Recipe r;
  r.name = gaussians == 0 ? "pool only" : "pool + " + std::to_string(gaussians);
  r.options.strategy =
      gaussians == 0 ? MOFB_CANDIDATES_POOL_ONLY : MOFB_CANDIDATES_POOL_PLUS_GAUSSIAN;
  r.options.pool_episodes = pool_episodes;
  r.options.pool_size = pool_size;
  r.options.gaussian_count = gaussians;
  return r;
}

std::vector<Recipe> protocol_recipes(const ReproduceOptions& o, uint64_t search_budget) {
  if (o.protocol == "whole-pool")
    return {whole_pool_recipe(o.pool_episodes, o.pool_size, o.gaussians)};
  if (o.protocol == "paper") {
    std::vector<Recipe> recipes = {whole_pool_recipe(o.pool_episodes, o.pool_size, 0),
                                   whole_pool_recipe(o.pool_episodes, o.pool_size, o.gaussians)};
    for (Recipe& r : recipes) {
      r.options.subset_size = 96;
      r.options.episodes_per_candidate = 3;
      r.options.eval_episodes = 20;
      r.chebyshev = false;
    }
    return recipes;
  }
  if (o.protocol == "adaptive") {
    // The best of the settings measured for the pretrained agent (docs/RESULTS.md, "Adaptive
    // search"): a uniform-random pool (epsilon 1, wider coverage than the agent's own
    // policies) and a first step of 0.6.
    Recipe r = whole_pool_recipe(o.curve_pool_episodes, o.curve_pool_size, 256);
    r.name = "adaptive";
    r.options.strategy = MOFB_CANDIDATES_ADAPTIVE;
    r.options.search_budget = search_budget;
    r.options.pool_epsilon = 1.0;
    r.options.search_initial_step = 0.6;
    return {r};
  }
  throw std::runtime_error("--protocol must be whole-pool, paper or adaptive, not '" + o.protocol +
                           "'");
}

Job create_job(const Agent& agent, AgentRole role, const std::string& env_id, uint64_t seed,
               const Recipe& recipe, uint32_t threads) {
  Env env(env_id);
  mofb_job_options jo = recipe.options;
  jo.seed = seed;
  jo.num_threads = threads;
  // The control is untrained; so is the stand-in agent of a task that runs elsewhere.
  if (role == AgentRole::control || current_task_mode() != TaskMode::run) {
    jo.flags |= MOFB_JOB_ALLOW_UNTRAINED;
  }
  Job job(agent, env, jo);
  if (recipe.chebyshev) job.set_utility(MOFB_UTILITY_CHEBYSHEV);
  return job;
}

Outcome run_job(Job& job, const std::string& export_path) {
  // A task that runs in another process: its outcome is recorded there (or not needed here).
  if (current_task_mode() != TaskMode::run) return next_replayed_outcome();
  job.run();
  const mofb_front_metrics selected = job.metrics(MOFB_FRONT_SELECTED);
  const mofb_front_metrics archive = job.metrics(MOFB_FRONT_ARCHIVE);
  const mofb_job_info info = job.info();
  if (!export_path.empty()) {
    job.export_to(export_path, MOFB_EXPORT_JSON);
    job.export_to(explorer_path_for(export_path), MOFB_EXPORT_HTML);
  }
  Outcome out;
  out.recovered = selected.recovered;
  out.archive_recovered = archive.recovered;
  out.reference_size = selected.reference_size;
  out.candidates = info.num_candidates;
  out.hypervolume = selected.hypervolume;
  out.archive_hypervolume = archive.hypervolume;
  out.seconds = info.last_run_seconds;
  out.env_steps = info.last_run_env_steps;
  out.hv_reference = job.hv_reference();
  record_outcome(out);
  return out;
}

nlohmann::json outcome_json(const Outcome& o) {
  return {{"recovered", o.recovered},           {"archive_recovered", o.archive_recovered},
          {"reference_size", o.reference_size}, {"candidates", o.candidates},
          {"hypervolume", o.hypervolume},       {"archive_hypervolume", o.archive_hypervolume},
          {"env_steps", o.env_steps},           {"seconds", o.seconds}};
}

std::pair<double, double> mean_std(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 0.0};
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  return {mean, v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0};
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void make_dir(const std::string& path) {
  std::string partial;
  std::stringstream parts(path);
  std::string piece;
  if (!path.empty() && path[0] == '/') partial = "/";
  while (std::getline(parts, piece, '/')) {
    if (piece.empty()) continue;
    partial += piece + "/";
    ::mkdir(partial.c_str(), 0755);
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw std::runtime_error("cannot create the directory '" + path + "'");
  }
}

void run_plot_script(const std::string& script_name, const std::string& args, bool quiet) {
  std::string script;
  for (const std::string dir : {MOFB_SOURCE_SCRIPT_DIR, MOFB_INSTALLED_SCRIPT_DIR}) {
    if (file_exists(dir + "/" + script_name)) {
      script = dir + "/" + script_name;
      break;
    }
  }
  const std::string probe = "/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1";
  if (script.empty() || std::system(probe.c_str()) != 0) {
    std::cerr << "plots skipped: needs /usr/bin/python3 with python3-matplotlib and " << script_name
              << "\n";
    return;
  }
  const std::string command =
      "/usr/bin/python3 '" + script + "' " + args + " > /dev/null" + (quiet ? " 2>&1" : "");
  if (std::system(command.c_str()) != 0) std::cerr << "plots: " << script << " failed\n";
}

}  // namespace mofb_cli
