// `mofb front ENV [--gamma G] [--objectives i,j,...] [--all] [--ref r1,r2,...] [--json]`.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "output.h"

namespace mofb_cli {
namespace {

struct FrontOptions {
  std::string env;
  double gamma = 1.0;
  std::vector<uint32_t> objectives;
  std::vector<double> ref;
  bool all = false;
  bool json = false;
};

void run_front(const FrontOptions& o) {
  const Env env(o.env);
  const mofb::Points points =
      env.reference_front(o.gamma, o.objectives, o.all ? 0u : MOFB_FRONT_NONDOMINATED);
  const std::vector<std::string> all_names = env.spec().objective_names;
  std::vector<std::string> names;
  if (o.objectives.empty()) {
    names = all_names;
  } else {
    for (uint32_t i : o.objectives) names.push_back(all_names.at(i));
  }
  const size_t count = points.size();
  nlohmann::json out = {{"env", o.env},
                        {"gamma", o.gamma},
                        {"objectives", names},
                        {"nondominated_only", !o.all},
                        {"num_points", count}};
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = 0; i < count; ++i)
    rows.push_back(std::vector<double>(points[i].begin(), points[i].end()));
  out["points"] = rows;
  double hv = 0.0;
  if (!o.ref.empty()) {
    hv = mofb::pareto::hypervolume(points, o.ref);
    out["hypervolume"] = {{"value", hv}, {"ref", o.ref}};
  }
  if (o.json) {
    std::cout << out.dump(2) << '\n';
    return;
  }
  std::cout << o.env << ": " << count << " reference points, gamma = " << format_number(o.gamma)
            << (o.all ? "" : ", non-dominated") << '\n';
  std::vector<std::string> header = {"#"};
  header.insert(header.end(), names.begin(), names.end());
  std::vector<std::vector<std::string>> table;
  for (size_t i = 0; i < count; ++i) {
    std::vector<std::string> row = {std::to_string(i)};
    for (const double v : points[i]) row.push_back(format_number(v));
    table.push_back(row);
  }
  print_table(header, table);
  if (!o.ref.empty()) std::cout << "hypervolume: " << format_number(hv) << '\n';
}

}  // namespace

void add_front_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("front", "Print an environment's reference Pareto front");
  auto o = std::make_shared<FrontOptions>();
  cmd->add_option("ENV", o->env, "Environment id (see `mofb envs`) or MO-Gymnasium alias")
      ->required();
  cmd->add_option("--gamma", o->gamma, "Discount factor in (0, 1]; 1 = undiscounted")
      ->capture_default_str();
  cmd->add_option("--objectives", o->objectives,
                  "Comma-separated objective indices to project onto, e.g. 2,3")
      ->delimiter(',');
  cmd->add_option("--ref", o->ref, "Reference point for the hypervolume, comma-separated")
      ->delimiter(',');
  cmd->add_flag("--all", o->all, "Keep projected points that are dominated");
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->callback([o] { run_front(*o); });
}

}  // namespace mofb_cli
