// `mofb pretrain` and `mofb info`.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "output.h"

namespace mofb_cli {
namespace {

struct PretrainOptions {
  std::string env;
  uint64_t steps = 100000;
  uint64_t seed = 0;
  uint32_t threads = 0;
  std::string output;
  std::string encoding = "one_hot";
  // The library's defaults, so `--help` shows what an agent gets when nothing is given.
  uint32_t z_dim = mofb::agent_options().z_dim;
  uint32_t f_hidden = mofb::agent_options().f_hidden;
  uint32_t b_hidden = mofb::agent_options().b_hidden;
  uint64_t actor_hidden = mofb::agent_options().actor_hidden;
  std::vector<std::string> params;  // name=value
  bool quiet = false;
  bool json = false;
};

int32_t encoding_from(const std::string& name) {
  return enum_option(MOFB_ENUM_OBS_ENCODING, name, "--encoding");
}

std::string encoding_name(int32_t encoding) {
  return mofb::enum_name(MOFB_ENUM_OBS_ENCODING, encoding);
}

// The progress line: steps, throughput, losses and the time left; redrawn at most about five
// times a second, and a milestone (a line of its own in a log) at every tenth of the budget.
struct ProgressState {
  double last_draw = -1.0;
  uint64_t next_milestone = 0;
};

bool print_training_progress(const mofb_train_progress& p, ProgressState& state) {
  const bool milestone = p.done >= state.next_milestone || p.done == p.total;
  if (!milestone && p.elapsed_seconds - state.last_draw < 0.2) return true;
  if (milestone) state.next_milestone = p.done + std::max<uint64_t>(1, p.total / 10);
  state.last_draw = p.elapsed_seconds;
  const double rate = p.elapsed_seconds > 0 ? p.done / p.elapsed_seconds : 0;
  const double eta = rate > 0 ? (p.total - p.done) / rate : 0;
  char line[256];
  std::snprintf(
      line, sizeof line,
      "%10llu/%llu steps  %7.0f steps/s  %8llu updates  fb %.3g %+.3g  ortho %.3g  ETA %4.0fs ",
      (unsigned long long)p.done, (unsigned long long)p.total, rate, (unsigned long long)p.updates,
      p.loss_fb_offdiag, p.loss_fb_diag, p.ortho_error, eta);
  progress_line(line, milestone);
  return true;
}

void run_pretrain(const PretrainOptions& o) {
  Env env(o.env);
  mofb_agent_options options = mofb::agent_options();
  options.encoding = encoding_from(o.encoding);
  options.z_dim = o.z_dim;
  options.f_hidden = o.f_hidden;
  options.b_hidden = o.b_hidden;
  options.seed = o.seed;
  options.num_threads = o.threads;
  options.actor_hidden = o.actor_hidden;
  Agent agent(env, options);
  set_agent_params(agent, o.params);
  // --steps 0 saves the initial networks: the untrained-network control of this architecture
  // and seed.
  if (o.steps > 0) {
    const uint64_t report_every = o.steps >= 200 ? o.steps / 200 : 1;
    ProgressState progress;
    mofb::TrainProgressFn show;
    if (!o.quiet)
      show = [&progress](const mofb_train_progress& p) {
        return print_training_progress(p, progress);
      };
    agent.train(env, o.steps, report_every, show);
    if (!o.quiet) end_progress();
  }
  agent.save(o.output);
  const mofb_agent_info info = agent.info();
  if (o.json) {
    std::cout << nlohmann::json{{"checkpoint", o.output},
                                {"env", o.env},
                                {"env_steps", info.env_steps},
                                {"updates", info.updates},
                                {"episodes", info.episodes}}
                     .dump(2)
              << '\n';
  } else {
    std::cout << "saved " << o.output << ": " << info.env_steps << " env steps, " << info.updates
              << " updates, " << info.episodes << " episodes on " << o.env << '\n';
  }
}

void run_info(const std::string& path, bool json) {
  const Agent agent = Agent::load(path);
  const mofb_agent_info info = agent.info();
  nlohmann::json params = nlohmann::json::object();
  for (const mofb_param_info& p : Agent::params(info.kind)) params[p.name] = agent.param(p.name);
  const bool continuous = info.kind == MOFB_AGENT_CONTINUOUS;
  nlohmann::json out = {{"checkpoint", path},
                        {"kind", continuous ? "continuous" : "discrete"},
                        {"obs_dim", info.obs_dim},
                        {"num_actions", info.num_actions},
                        {"action_dim", info.action_dim},
                        {"feature_dim", info.feature_dim},
                        {"reward_dim", info.reward_dim},
                        {"encoding", continuous ? "normalised" : encoding_name(info.encoding)},
                        {"actor_hidden", info.actor_hidden},
                        {"z_dim", info.z_dim},
                        {"f_hidden", info.f_hidden},
                        {"b_hidden", info.b_hidden},
                        {"seed", info.seed},
                        {"env_steps", info.env_steps},
                        {"updates", info.updates},
                        {"episodes", info.episodes},
                        {"transitions_kept", info.transitions},
                        {"hyperparameters", params}};
  if (json) {
    std::cout << out.dump(2) << '\n';
    return;
  }
  std::vector<std::vector<std::string>> rows;
  for (auto it = out.begin(); it != out.end(); ++it) {
    if (it.key() == "hyperparameters") continue;
    rows.push_back({it.key(), it->is_string() ? it->get<std::string>() : it->dump()});
  }
  print_table({"field", "value"}, rows);
  std::cout << '\n';
  rows.clear();
  for (auto it = params.begin(); it != params.end(); ++it)
    rows.push_back({it.key(), format_number(it->get<double>())});
  print_table({"hyperparameter", "value"}, rows);
}

std::string parameter_help() {
  std::string help = "Set a hyperparameter, name=value (repeatable). Names, defaults and bounds";
  for (const std::int32_t kind : {MOFB_AGENT_DISCRETE, MOFB_AGENT_CONTINUOUS}) {
    help += kind == MOFB_AGENT_DISCRETE
                ? " (discrete actions):\n"
                : "\nfor environments with continuous actions (an actor):\n";
    for (const mofb_param_info& p : Agent::params(kind)) {
      help += std::string("  ") + p.name + " = " + format_number(p.default_value) + " in [" +
              format_number(p.min_value) + ", " + format_number(p.max_value) +
              "]: " + p.description + "\n";
    }
  }
  return help;
}

}  // namespace

void add_pretrain_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("pretrain", "Pretrain a reward-free FB agent and save a checkpoint");
  auto o = std::make_shared<PretrainOptions>();
  cmd->add_option("--env", o->env, "Environment id (see `mofb envs`)")->required();
  cmd->add_option(
         "--steps", o->steps,
         "Environment steps to collect and train on; 0 writes the initial, untrained networks "
         "of this architecture and seed (the control: extract it with --allow-untrained)")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of every random choice")->capture_default_str();
  cmd->add_option("--threads", o->threads,
                  "Threads to train with, 0 = one per CPU (the result does not depend on it)")
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output, "Checkpoint file to write (atomically)")->required();
  cmd->add_option("--encoding", o->encoding,
                  "Observation encoding: " + joined_names(MOFB_ENUM_OBS_ENCODING))
      ->capture_default_str();
  cmd->add_option("--z-dim", o->z_dim, "Latent dimension d")->capture_default_str();
  cmd->add_option("--f-hidden", o->f_hidden, "Width of F's layers")->capture_default_str();
  cmd->add_option("--b-hidden", o->b_hidden, "Width of B's layers")->capture_default_str();
  cmd->add_option("--actor-hidden", o->actor_hidden,
                  "Width of the actor's layers (environments with continuous actions, whose "
                  "agents normalise their inputs and ignore --encoding)")
      ->capture_default_str();
  cmd->add_option("--set", o->params, parameter_help());
  cmd->add_flag("-q,--quiet", o->quiet, "No progress line");
  cmd->add_flag("--json", o->json, "Print the result as JSON");
  cmd->callback([o] { run_pretrain(*o); });
}

void add_info_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Describe an agent checkpoint");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("CHECKPOINT", *path, "Checkpoint file written by `mofb pretrain`")->required();
  cmd->add_flag("--json", *json, "Print JSON");
  cmd->callback([path, json] { run_info(*path, *json); });
}

}  // namespace mofb_cli
