// `mofb reproduce`: the paper's protocol end to end (DESIGN.md §6), with one FB checkpoint per
// seed and every front extracted zero-shot from it.
//
//   DST: pretrain on dst-convex (scaled encoding, so that the same agent acts on the mirrored
//        11 x 20 layout); extract convex, concave and mirrored at 121 and at 41 weights.
//   Fruit Tree depth 6: pretrain on ftn-6; extract every pair of objectives at 61 weights
//        (the paper's pairs (0,1), (4,5), (2,3) among them) and all six objectives at once.
//
// Within a seed and an environment, one extraction job serves every weight set and objective
// subset: candidates are rolled out once and the later preferences are late-bound (no env
// steps). Writes results.md and results.json (mean +- std recovery, perfect-seed counts,
// hypervolumes, budgets, wall times) and one JSON per extraction for the plots
// (scripts/plot_fronts.py), and each seed's checkpoint (agent.mofb).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <cstdlib>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "output.h"

namespace mofb_cli {
namespace {

struct ReproduceOptions {
  std::string out = "reproduce";
  uint32_t seeds = 5;
  uint64_t dst_steps = 20000;
  uint64_t ftn_steps = 50000;
  uint32_t threads = 0;
  uint32_t gaussians = 16384;
  uint32_t pool_episodes = 512;
  std::vector<std::string> only = {"dst", "ftn"};
  bool quiet = false;
  bool plots = true;
};

struct JobHandle {
  mofb_job* handle = nullptr;
  ~JobHandle() { mofb_job_destroy(handle); }
};

// The plotting script: next to the sources in a build tree, else where `make install` put it.
std::string plot_script() {
  for (const char* path : {MOFB_SOURCE_PLOT_SCRIPT, MOFB_INSTALLED_PLOT_SCRIPT}) {
    struct stat st {};
    if (::stat(path, &st) == 0) return path;
  }
  return "";
}

// Front-versus-reference PNGs through Debian's /usr/bin/python3 and python3-matplotlib; a
// missing interpreter or library only skips them (the results do not depend on them).
void draw_plots(const std::string& out, bool quiet) {
  const std::string script = plot_script();
  const std::string probe = "/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1";
  if (script.empty() || std::system(probe.c_str()) != 0) {
    std::cerr << "plots skipped: needs /usr/bin/python3 with python3-matplotlib and plot_fronts.py\n";
    return;
  }
  const std::string command = "/usr/bin/python3 '" + script + "' '" + out + "' > /dev/null" +
                              (quiet ? " 2>&1" : "");
  if (std::system(command.c_str()) != 0) std::cerr << "plots: " << script << " failed\n";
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

// Pretrains one agent; returns it and fills the wall time.
void pretrain(Agent& agent, const std::string& env_id, int32_t encoding, uint64_t steps, uint64_t seed,
              uint32_t threads, double* seconds) {
  Env env(env_id);
  mofb_agent_options o = MOFB_AGENT_OPTIONS_INIT;
  o.encoding = encoding;
  o.seed = seed;
  o.num_threads = threads;
  check(mofb_agent_create(&agent.handle, env.get(), &o));
  // The random warm-up takes at most a fifth of a budget, so that even a toy budget trains
  // (the default budgets are far above five warm-ups and keep the default warm-up).
  double warmup = 0.0;
  check(mofb_agent_get_param(&warmup, agent.handle, "random_steps"));
  if (warmup > static_cast<double>(steps / 5)) {
    check(mofb_agent_set_param(agent.handle, "random_steps", static_cast<double>(steps / 5)));
  }
  const auto start = std::chrono::steady_clock::now();
  check(mofb_agent_train(agent.handle, env.get(), steps, 0, nullptr, nullptr));
  *seconds = seconds_since(start);
}

void create_job(JobHandle& job, const Agent& agent, const std::string& env_id, uint64_t seed,
                const ReproduceOptions& o) {
  Env env(env_id);
  mofb_job_options jo = MOFB_JOB_OPTIONS_INIT;
  jo.pool_episodes = o.pool_episodes;
  jo.pool_size = 1000;
  jo.gaussian_count = o.gaussians;
  jo.seed = seed;
  jo.num_threads = o.threads;
  check(mofb_job_create(&job.handle, agent.handle, env.get(), &jo));
  check(mofb_job_set_utility(job.handle, MOFB_UTILITY_CHEBYSHEV, nullptr, 0));
}

// One extraction's outcome.
struct Outcome {
  uint64_t recovered = 0, archive_recovered = 0, reference_size = 0;
  double hypervolume = 0, seconds = 0;
  uint64_t env_steps = 0;
};

Outcome run_job(JobHandle& job, const std::string& export_path) {
  check(mofb_job_run(job.handle, nullptr, nullptr));
  mofb_front_metrics selected = MOFB_FRONT_METRICS_INIT, archive = MOFB_FRONT_METRICS_INIT;
  check(mofb_job_get_metrics(&selected, job.handle, MOFB_FRONT_SELECTED));
  check(mofb_job_get_metrics(&archive, job.handle, MOFB_FRONT_ARCHIVE));
  mofb_job_info info = MOFB_JOB_INFO_INIT;
  check(mofb_job_get_info(&info, job.handle));
  check(mofb_job_export(job.handle, export_path.c_str(), MOFB_EXPORT_JSON));
  Outcome out;
  out.recovered = selected.recovered;
  out.archive_recovered = archive.recovered;
  out.reference_size = selected.reference_size;
  out.hypervolume = selected.hypervolume;
  out.seconds = info.last_run_seconds;
  out.env_steps = info.last_run_env_steps;
  return out;
}

// Mean and sample standard deviation.
std::pair<double, double> mean_std(const std::vector<double>& v) {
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

// Results of one experiment row over seeds.
struct Row {
  std::string experiment;
  std::string paper;
  std::vector<Outcome> per_seed;
};

nlohmann::json row_json(const Row& r) {
  nlohmann::json seeds = nlohmann::json::array();
  std::vector<double> rec, hv;
  unsigned perfect = 0;
  for (const Outcome& o : r.per_seed) {
    seeds.push_back({{"recovered", o.recovered},
                     {"archive_recovered", o.archive_recovered},
                     {"reference_size", o.reference_size},
                     {"hypervolume", o.hypervolume},
                     {"env_steps", o.env_steps},
                     {"seconds", o.seconds}});
    rec.push_back(o.reference_size ? double(o.recovered) / double(o.reference_size) : 0.0);
    hv.push_back(o.hypervolume);
    perfect += o.recovered == o.reference_size;
  }
  const auto [m, s] = mean_std(rec);
  const auto [hm, hs] = mean_std(hv);
  return {{"experiment", r.experiment}, {"paper", r.paper},       {"recovery_mean", m},
          {"recovery_std", s},          {"perfect_seeds", perfect}, {"seeds", seeds},
          {"hypervolume_mean", hm},     {"hypervolume_std", hs}};
}

void run_reproduce(const ReproduceOptions& o) {
  make_dir(o.out);
  const auto total_start = std::chrono::steady_clock::now();
  std::vector<Row> rows;
  nlohmann::json budgets = nlohmann::json::object();
  auto want = [&](const std::string& part) {
    return std::find(o.only.begin(), o.only.end(), part) != o.only.end();
  };
  auto log = [&](const std::string& line) {
    if (!o.quiet) std::cerr << line << std::endl;
  };

  if (want("dst")) {
    const std::vector<std::pair<std::string, std::string>> variants = {
        {"dst-convex", "1.00 ± 0.00 (5/5)"}, {"dst-concave", "0.94 ± 0.05 (2/5)"}, {"dst-mirrored", "0.98 ± 0.04 (4/5)"}};
    const std::map<std::string, std::string> paper41 = {
        {"dst-convex", "1.00 ± 0.00"}, {"dst-concave", "0.84 ± 0.12"}, {"dst-mirrored", "0.82 ± 0.10"}};
    std::map<std::string, Row> by_key;
    std::vector<double> pretrain_seconds;
    for (uint32_t seed = 0; seed < o.seeds; ++seed) {
      Agent agent;
      double seconds = 0;
      pretrain(agent, "dst-convex", MOFB_ENCODING_SCALED, o.dst_steps, seed, o.threads, &seconds);
      pretrain_seconds.push_back(seconds);
      log("dst seed " + std::to_string(seed) + ": pretrained " + std::to_string(o.dst_steps) + " steps in " +
          fixed(seconds, 1) + " s");
      const std::string dir = o.out + "/dst/seed" + std::to_string(seed);
      make_dir(dir);
      check(mofb_agent_save(agent.handle, (dir + "/agent.mofb").c_str()));
      for (const auto& [variant, paper] : variants) {
        JobHandle job;
        create_job(job, agent, variant, seed, o);
        for (const uint32_t count : {121u, 41u}) {
          check(mofb_job_generate_weights(job.handle, MOFB_WEIGHTS_EVENLY_SPACED, count, 0));
          const Outcome out = run_job(job, dir + "/" + variant + "_w" + std::to_string(count) + ".json");
          const std::string key = variant + " " + std::to_string(count);
          Row& row = by_key[key];
          row.experiment = "DST " + variant.substr(4) + ", " + std::to_string(count) + " weights";
          row.paper = count == 121 ? paper : paper41.at(variant);
          row.per_seed.push_back(out);
          log("  " + key + " weights: " + std::to_string(out.recovered) + "/" + std::to_string(out.reference_size) +
              " (archive " + std::to_string(out.archive_recovered) + "), " + fixed(out.seconds, 1) + " s, " +
              std::to_string(out.env_steps) + " env steps");
        }
      }
    }
    for (const uint32_t count : {121u, 41u}) {
      for (const auto& v : variants) rows.push_back(by_key[v.first + " " + std::to_string(count)]);
    }
    const auto [pm, ps] = mean_std(pretrain_seconds);
    budgets["dst"] = {{"pretrain_env_steps", o.dst_steps}, {"pretrain_seconds_mean", pm}, {"pretrain_seconds_std", ps},
                      {"encoding", "scaled"}};
  }

  if (want("ftn")) {
    const std::map<std::string, std::string> paper_pairs = {{"0,1", "7/7"}, {"4,5", "5/5"}, {"2,3", "8/10"}};
    std::map<std::string, Row> by_pair;
    Row all_pairs{"FTN-6, all 15 pairs, 61 weights (points recovered of the pairs' total)", "—", {}};
    Row all_six{"FTN-6, all 6 objectives at once (simplex lattice, 8 divisions = 1287 weights)", "not attempted", {}};
    std::vector<double> pretrain_seconds;
    for (uint32_t seed = 0; seed < o.seeds; ++seed) {
      Agent agent;
      double seconds = 0;
      pretrain(agent, "ftn-6", MOFB_ENCODING_ONE_HOT, o.ftn_steps, seed, o.threads, &seconds);
      pretrain_seconds.push_back(seconds);
      log("ftn seed " + std::to_string(seed) + ": pretrained " + std::to_string(o.ftn_steps) + " steps in " +
          fixed(seconds, 1) + " s");
      const std::string dir = o.out + "/ftn6/seed" + std::to_string(seed);
      make_dir(dir);
      check(mofb_agent_save(agent.handle, (dir + "/agent.mofb").c_str()));
      JobHandle job;
      create_job(job, agent, "ftn-6", seed, o);
      Outcome pairs_total;
      for (uint32_t i = 0; i < 6; ++i) {
        for (uint32_t j = i + 1; j < 6; ++j) {
          const uint32_t pair[2] = {i, j};
          check(mofb_job_set_objectives(job.handle, pair, 2));
          check(mofb_job_generate_weights(job.handle, MOFB_WEIGHTS_EVENLY_SPACED, 61, 0));
          const std::string name = std::to_string(i) + "," + std::to_string(j);
          const Outcome out = run_job(job, dir + "/pair_" + std::to_string(i) + std::to_string(j) + ".json");
          pairs_total.recovered += out.recovered;
          pairs_total.archive_recovered += out.archive_recovered;
          pairs_total.reference_size += out.reference_size;
          pairs_total.env_steps += out.env_steps;
          pairs_total.seconds += out.seconds;
          pairs_total.hypervolume += out.hypervolume;
          if (paper_pairs.count(name)) {
            Row& row = by_pair[name];
            row.experiment = "FTN-6 pair (" + name + "), 61 weights";
            row.paper = paper_pairs.at(name) + " (one seed)";
            row.per_seed.push_back(out);
          }
          log("  pair (" + name + "): " + std::to_string(out.recovered) + "/" + std::to_string(out.reference_size) +
              " (archive " + std::to_string(out.archive_recovered) + "), " + std::to_string(out.env_steps) +
              " env steps");
        }
      }
      all_pairs.per_seed.push_back(pairs_total);
      check(mofb_job_set_objectives(job.handle, nullptr, 0));
      check(mofb_job_generate_weights(job.handle, MOFB_WEIGHTS_SIMPLEX_LATTICE, 8, 0));
      const Outcome six = run_job(job, dir + "/all_six.json");
      all_six.per_seed.push_back(six);
      log("  all six: " + std::to_string(six.recovered) + "/" + std::to_string(six.reference_size) + " (archive " +
          std::to_string(six.archive_recovered) + ")");
    }
    for (const char* p : {"0,1", "4,5", "2,3"}) rows.push_back(by_pair[p]);
    rows.push_back(all_pairs);
    rows.push_back(all_six);
    const auto [pm, ps] = mean_std(pretrain_seconds);
    budgets["ftn6"] = {{"pretrain_env_steps", o.ftn_steps}, {"pretrain_seconds_mean", pm}, {"pretrain_seconds_std", ps},
                       {"encoding", "one_hot"}};
  }

  nlohmann::json doc = {{"library_version", mofb_version_string()},
                        {"seeds", o.seeds},
                        {"extraction",
                         {{"utility", "chebyshev (automatic utopia reference)"},
                          {"pool_episodes", o.pool_episodes},
                          {"pool_size", 1000},
                          {"gaussian_candidates", o.gaussians}}},
                        {"budgets", budgets},
                        {"rows", nlohmann::json::array()},
                        {"wall_seconds", seconds_since(total_start)}};
  std::ostringstream md;
  md << "| experiment | paper | libmofb recovery (mean ± std over " << o.seeds
     << " seeds) | perfect seeds | archive recovery | hypervolume (γ 0.99, mean) |\n|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const nlohmann::json j = row_json(r);
    doc["rows"].push_back(j);
    std::vector<double> archive;
    for (const Outcome& out : r.per_seed) {
      archive.push_back(out.reference_size ? double(out.archive_recovered) / double(out.reference_size) : 0.0);
    }
    const auto [am, as] = mean_std(archive);
    uint64_t points = r.per_seed.empty() ? 0 : r.per_seed[0].reference_size;
    md << "| " << r.experiment << " | " << r.paper << " | " << fixed(j["recovery_mean"].get<double>(), 2) << " ± "
       << fixed(j["recovery_std"].get<double>(), 2) << " (of " << points << ") | " << j["perfect_seeds"].get<unsigned>()
       << "/" << r.per_seed.size() << " | " << fixed(am, 2) << " ± " << fixed(as, 2) << " | "
       << fixed(j["hypervolume_mean"].get<double>(), 2) << " |\n";
  }
  std::ofstream(o.out + "/results.json") << doc.dump(2) << '\n';
  std::ofstream(o.out + "/results.md") << md.str();
  std::cout << md.str();
  if (o.plots) draw_plots(o.out, o.quiet);
  std::cout << "\nwall time " << fixed(seconds_since(total_start), 1) << " s; results in " << o.out
            << "/results.{md,json}" << (o.plots ? ", plots beside each extraction's JSON" : "") << '\n';
}

}  // namespace

void add_reproduce_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("reproduce", "Run the paper's DST and Fruit Tree protocol end to end");
  auto o = std::make_shared<ReproduceOptions>();
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "Pretraining seeds (0 .. N-1)")->capture_default_str();
  cmd->add_option("--dst-steps", o->dst_steps, "DST pretraining env steps per seed")->capture_default_str();
  cmd->add_option("--ftn-steps", o->ftn_steps, "Fruit Tree pretraining env steps per seed")->capture_default_str();
  cmd->add_option("--gaussians", o->gaussians, "Gaussian candidates per job")->capture_default_str();
  cmd->add_option("--pool-episodes", o->pool_episodes, "Pool rollouts per job")->capture_default_str();
  cmd->add_option("--threads", o->threads, "Threads, 0 = one per CPU (results do not depend on it)")
      ->capture_default_str();
  cmd->add_option("--only", o->only, "Parts: dst, ftn")->delimiter(',')->capture_default_str();
  cmd->add_flag("-q,--quiet", o->quiet, "No per-seed log");
  cmd->add_flag("!--no-plots", o->plots, "Do not draw the PNG plots");
  cmd->callback([o] { run_reproduce(*o); });
}

}  // namespace mofb_cli
