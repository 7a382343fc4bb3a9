#include "agents.h"

#include <chrono>
#include <stdexcept>

#include "output.h"
#include "results.h"

namespace mofb_reproduce {

using mofb::Agent;
using mofb::Env;
using mofb_cli::agent_params_match;
using mofb_cli::set_agent_params;

const char* role_name(AgentRole role) {
  return role == AgentRole::pretrained ? "pretrained" : "control";
}

namespace {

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
                          const std::vector<std::string>& paths, const ReproduceOptions& o,
                          ReproduceContext& context) {
  const std::string who = env_id + " seed " + std::to_string(seed) + ": ";
  const bool control = steps.size() == 1 && steps[0] == 0;
  if (o.reuse_agents) {
    bool all_there = true;
    for (std::size_t i = 0; i < steps.size() && all_there; ++i) {
      all_there = load_matching(agent, paths[i], steps[i], o.agent_params);
    }
    if (all_there) {  // `agent` holds the last budget's checkpoint
      agent.set_threads(o.threads);
      context.log(
          o, who + (control ? "control" : "pretrained") + " agent loaded from " + paths.back());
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
      context.log(o, who + "pretrained " + std::to_string(steps[i]) + " steps in " +
                         fixed(seconds, 1) + " s");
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

void for_each_seed_agent_at(const ReproduceOptions& o, ReproduceContext& context,
                            const std::vector<AgentRole>& roles, const std::string& subdir,
                            const std::string& env_id, int32_t encoding,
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
      context.run_task(
          o, subdir + " seed " + std::to_string(seed) + " " + role_name(role),
          [&](Agent& agent) {
            return make_agent_through(agent, env_id, encoding, budgets, seed, paths, o, context);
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
              const Agent at = context.mode() == TaskMode::run
                                   ? Agent::load(paths[i])
                                   : new_agent(Env(env_id), encoding, seed, o);
              body(seed, role, b, at, budget_dir(dir, steps, b), seconds);
            }
          });
    }
  }
}

void for_each_seed_agent(const ReproduceOptions& o, ReproduceContext& context,
                         const std::vector<AgentRole>& roles, const std::string& subdir,
                         const std::string& env_id, int32_t encoding, uint64_t steps,
                         const SeedAgentFn& body) {
  for_each_seed_agent_at(
      o, context, roles, subdir, env_id, encoding, {steps},
      [&](uint32_t seed, AgentRole role, uint64_t, const Agent& agent, const std::string& dir,
          double seconds) { body(seed, role, agent, dir, seconds); });
}

}  // namespace mofb_reproduce
