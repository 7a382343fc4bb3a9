// `mofb version` and `mofb envs`.
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "output.h"

namespace mofb_cli {
namespace {

nlohmann::json describe_env(const std::string& id) {
  const Env env(id);
  const mofb::EnvSpec spec = env.spec();
  const mofb::Bounds bounds = env.obs_bounds();
  nlohmann::json out = {{"id", id},
                        {"obs_dim", spec.obs_dim},
                        {"obs_low", bounds.low},
                        {"obs_high", bounds.high},
                        {"num_actions", spec.num_actions},
                        {"action_dim", spec.action_dim},
                        {"reward_dim", spec.reward_dim},
                        {"max_steps", spec.max_steps},
                        {"objectives", spec.objective_names},
                        {"features", spec.feature_names}};
  if (spec.action_dim != 0) {
    out["action_low"] = spec.action_low;
    out["action_high"] = spec.action_high;
  }
  return out;
}

std::string join(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? separator : "") + parts[i];
  return out;
}

// "Box[0,12]x[0,12]x[0,1]^12": runs of equal intervals are written once with their count.
std::string box(const std::vector<double>& low, const std::vector<double>& high) {
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < low.size();) {
    std::size_t run = 1;
    while (i + run < low.size() && low[i + run] == low[i] && high[i + run] == high[i]) ++run;
    const std::string interval = "[" + format_number(low[i]) + "," + format_number(high[i]) + "]";
    if (run > 2) {
      parts.push_back(interval + "^" + std::to_string(run));
    } else {
      for (std::size_t k = 0; k < run; ++k) parts.push_back(interval);
    }
    i += run;
  }
  return "Box" + join(parts, "x");
}

}  // namespace

void add_version_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "Print the library and header versions");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print JSON");
  cmd->callback([json] {
    if (*json) {
      std::cout << nlohmann::json{{"library", mofb_version_string()},
                                  {"library_number", mofb_version()},
                                  {"header", MOFB_VERSION_STRING},
                                  {"soversion", MOFB_SOVERSION}}
                       .dump(2)
                << '\n';
    } else {
      std::cout << "libmofb " << mofb_version_string() << " (headers " << MOFB_VERSION_STRING
                << ", ABI " << MOFB_SOVERSION << ")\n";
    }
  });
}

void add_envs_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("envs", "List the built-in environments, their spaces and objectives");
  auto json = std::make_shared<bool>(false);
  auto ids = std::make_shared<std::vector<std::string>>();
  cmd->add_flag("--json", *json, "Print JSON");
  cmd->add_option(
      "ID", *ids,
      "Describe these ids instead (any id mofb_env_create accepts, e.g. maze-16x16-k3-s7)");
  cmd->callback([json, ids] {
    nlohmann::json all = nlohmann::json::array();
    std::vector<std::string> listed = *ids;
    if (listed.empty()) {
      listed = Env::builtin_ids();
      for (const std::string& id : Env::registered_ids()) listed.push_back(id);
    }
    for (const std::string& id : listed) all.push_back(describe_env(id));
    if (*json) {
      std::cout << all.dump(2) << '\n';
      return;
    }
    std::vector<std::vector<std::string>> rows;
    for (const auto& e : all) {
      const unsigned max_steps = e["max_steps"].get<unsigned>();
      rows.push_back(
          {e["id"].get<std::string>(),
           box(e["obs_low"].get<std::vector<double>>(), e["obs_high"].get<std::vector<double>>()),
           e["action_dim"].get<unsigned>() != 0
               ? box(e["action_low"].get<std::vector<double>>(),
                     e["action_high"].get<std::vector<double>>())
               : "Discrete(" + std::to_string(e["num_actions"].get<unsigned>()) + ")",
           max_steps == 0 ? "none" : std::to_string(max_steps),
           join(e["objectives"].get<std::vector<std::string>>(), ",")});
    }
    print_table({"id", "observation", "actions", "max_steps", "objectives"}, rows);
    if (ids->empty()) {
      std::cout << "\nprocedural mazes: maze-<rows>x<cols>-k<objectives>[-n<treasures>][-w<wall "
                   "%>][-h<horizon>]-s<seed>,"
                   " e.g. maze-16x16-k3-s7 (docs/environments.md)\n";
    }
  });
}

}  // namespace mofb_cli
