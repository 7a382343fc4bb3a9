#include "core/actor/actor_checkpoint.h"

#include <nlohmann/json.hpp>

#include "core/actor/actor_hyperparameters.h"
#include "core/fb/checkpoint.h"
#include "core/fb/checkpoint_parts.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

using nlohmann::json;

constexpr const char* kConfigKey = "mofb.actor_agent";
constexpr const char* kLibraryKey = "mofb.library_version";
// The layout of this file's tensors and configuration; a reader refuses a later one.
constexpr int kFormatVersion = 1;

// Each network's tensor-name prefix (const or not, as `net`).
template <class Networks>
auto networks(Networks& net) {
  using Pointer = decltype(&net.actor);
  return std::vector<std::pair<std::string, Pointer>>{{"F.trunk.", &net.fb.f_trunk},
                                                      {"F.head0.", &net.fb.f_heads[0]},
                                                      {"F.head1.", &net.fb.f_heads[1]},
                                                      {"B.", &net.fb.b},
                                                      {"actor.", &net.actor}};
}

json config_json(const ActorFbAgent& agent) {
  const ActorArchitecture& a = agent.architecture();
  json hp = json::object();
  for (const HyperparameterInfo& info : actor_hyperparameter_table()) {
    hp[info.name] = get_actor_hyperparameter(agent.hyperparameters(), info.name);
  }
  return {{"format_version", kFormatVersion},
          {"architecture",
           {{"obs_dim", a.obs_dim},
            {"action_dim", a.action_dim},
            {"action_low", a.action_low},
            {"action_high", a.action_high},
            {"feature_dim", a.feature_dim},
            {"z_dim", a.z_dim},
            {"f_hidden", a.f_hidden},
            {"b_hidden", a.b_hidden},
            {"actor_hidden", a.actor_hidden},
            {"seed", a.seed}}},
          {"hyperparameters", hp},
          {"environment", checkpoint::environment_json(agent, agent.reward_dim())},
          {"counters", checkpoint::counters_json(agent)},
          {"normalizers",
           {{"obs_count", agent.obs_normalizer().count()},
            {"feature_count", agent.feature_normalizer().count()}}}};
}

void add_normalizer(io::TensorFile& file, const std::string& prefix, const RunningNormalizer& n) {
  const auto dim = static_cast<std::int64_t>(n.dim());
  io::add_tensor(file, prefix + "mean", {dim}, n.mean());
  io::add_tensor(file, prefix + "squared_deviations", {dim}, n.squared_deviations());
}

void read_normalizer(const io::TensorFile& file, const std::string& prefix, std::uint64_t count,
                     RunningNormalizer& n) {
  const auto dim = static_cast<std::int64_t>(n.dim());
  n.restore(count, io::require_values<double>(file, prefix + "mean", {dim}),
            io::require_values<double>(file, prefix + "squared_deviations", {dim}));
}

// The stored transitions' tensors, as rows.
struct StoredData {
  std::vector<double> obs, actions, next_obs, features, rewards;
  std::vector<std::uint8_t> terminals;
};

// The architecture part of the configuration JSON.
ActorArchitecture architecture_from(const json& a) {
  ActorArchitecture arch;
  arch.obs_dim = a.at("obs_dim").get<std::size_t>();
  arch.action_dim = a.at("action_dim").get<std::size_t>();
  arch.action_low = a.at("action_low").get<std::vector<double>>();
  arch.action_high = a.at("action_high").get<std::vector<double>>();
  arch.feature_dim = a.at("feature_dim").get<std::size_t>();
  arch.z_dim = a.at("z_dim").get<std::size_t>();
  arch.f_hidden = a.at("f_hidden").get<std::size_t>();
  arch.b_hidden = a.at("b_hidden").get<std::size_t>();
  arch.actor_hidden = a.at("actor_hidden").get<std::size_t>();
  arch.seed = a.at("seed").get<std::uint64_t>();
  return arch;
}

// The stored transitions, checked against the architecture, into the agent's store.
void restore_transitions(const io::TensorFile& file, const ActorArchitecture& arch,
                         std::size_t reward_dim, const std::string& what, ActorFbAgent& agent) {
  const io::Tensor* terminals_tensor = io::find_tensor(file, "data.terminals");
  require(terminals_tensor != nullptr && terminals_tensor->shape.size() == 1, ErrorKind::io,
          what + ": missing tensor 'data.terminals'");
  const std::int64_t n = terminals_tensor->shape[0];
  const auto obs_dim = static_cast<std::int64_t>(arch.obs_dim);
  StoredData data;
  data.obs = io::require_values<double>(file, "data.obs", {n, obs_dim});
  data.actions = io::require_values<double>(file, "data.actions",
                                            {n, static_cast<std::int64_t>(arch.action_dim)});
  data.next_obs = io::require_values<double>(file, "data.next_obs", {n, obs_dim});
  data.features = io::require_values<double>(file, "data.features",
                                             {n, static_cast<std::int64_t>(arch.feature_dim)});
  data.rewards =
      io::require_values<double>(file, "data.rewards", {n, static_cast<std::int64_t>(reward_dim)});
  data.terminals = io::require_values<std::uint8_t>(file, "data.terminals", {n});
  for (std::int64_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double* action = data.actions.data() + k * arch.action_dim;
    for (std::size_t j = 0; j < arch.action_dim; ++j) {
      require(
          action[j] >= arch.action_low[j] && action[j] <= arch.action_high[j], ErrorKind::io,
          [&] { return what + ": data.actions[" + std::to_string(i) + "] is outside the box"; });
    }
    agent.restore_transition(data.obs.data() + k * arch.obs_dim, action,
                             data.next_obs.data() + k * arch.obs_dim,
                             data.features.data() + k * arch.feature_dim,
                             data.rewards.data() + k * reward_dim, data.terminals[k] != 0);
  }
}

}  // namespace

bool is_actor_checkpoint(const io::TensorFile& file) {
  return file.metadata.count(kConfigKey) != 0;
}

io::TensorFile actor_agent_to_tensors(const ActorFbAgent& agent,
                                      const std::string& library_version) {
  io::TensorFile file;
  for (const auto& [prefix, mlp] : networks(agent.online())) {
    checkpoint::write_network(file, prefix, *mlp);
  }
  add_normalizer(file, "norm.obs.", agent.obs_normalizer());
  add_normalizer(file, "norm.features.", agent.feature_normalizer());
  const TransitionStore& buffer = agent.buffer();
  const std::size_t count = std::min(buffer.size(), kCheckpointTransitions);
  StoredData data;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = k * buffer.size() / count;  // evenly spread, as the discrete agent's
    const auto append = [](std::vector<double>& to, const double* from, std::size_t n) {
      to.insert(to.end(), from, from + n);
    };
    append(data.obs, buffer.obs(i), buffer.obs_dim());
    append(data.actions, buffer.action(i), buffer.action_dim());
    append(data.next_obs, buffer.next_obs(i), buffer.obs_dim());
    append(data.features, buffer.features(i), buffer.feature_dim());
    append(data.rewards, buffer.reward(i), buffer.reward_dim());
    data.terminals.push_back(buffer.terminal(i) ? 1 : 0);
  }
  const auto n = static_cast<std::int64_t>(count);
  io::add_tensor(file, "data.obs", {n, static_cast<std::int64_t>(buffer.obs_dim())}, data.obs);
  io::add_tensor(file, "data.actions", {n, static_cast<std::int64_t>(buffer.action_dim())},
                 data.actions);
  io::add_tensor(file, "data.next_obs", {n, static_cast<std::int64_t>(buffer.obs_dim())},
                 data.next_obs);
  io::add_tensor(file, "data.features", {n, static_cast<std::int64_t>(buffer.feature_dim())},
                 data.features);
  io::add_tensor(file, "data.rewards", {n, static_cast<std::int64_t>(buffer.reward_dim())},
                 data.rewards);
  io::add_tensor(file, "data.terminals", {n}, data.terminals);
  file.metadata[kConfigKey] = config_json(agent).dump();
  file.metadata[kLibraryKey] = library_version;
  return file;
}

std::unique_ptr<ActorFbAgent> actor_agent_from_tensors(const io::TensorFile& file,
                                                       const std::string& what) {
  const auto config_it = file.metadata.find(kConfigKey);
  require(
      config_it != file.metadata.end(), ErrorKind::io,
      what + ": not a continuous agent checkpoint (no '" + std::string(kConfigKey) + "' metadata)");
  try {
    const json config = json::parse(config_it->second);
    const int version = config.at("format_version").get<int>();
    require(version >= 1 && version <= kFormatVersion, ErrorKind::version, [&] {
      return what + ": continuous agent checkpoint of format " + std::to_string(version) +
             " (this library reads 1 to " + std::to_string(kFormatVersion) + ")";
    });
    const ActorArchitecture arch = architecture_from(config.at("architecture"));
    ActorHyperparameters hp;
    for (const auto& [name, value] : config.at("hyperparameters").items()) {
      set_actor_hyperparameter(hp, name, value.get<double>());
    }
    const auto reward_dim = checkpoint::reward_dim(config);
    auto agent = std::make_unique<ActorFbAgent>(arch, hp, reward_dim);
    checkpoint::restore_environment_and_counters(config, *agent);
    for (const auto& [prefix, mlp] : networks(agent->online())) {
      checkpoint::read_network(file, prefix, *mlp);
    }
    agent->target().copy_parameters_from(agent->online().fb);
    const json& norms = config.at("normalizers");
    read_normalizer(file, "norm.obs.", norms.at("obs_count").get<std::uint64_t>(),
                    agent->obs_normalizer());
    read_normalizer(file, "norm.features.", norms.at("feature_count").get<std::uint64_t>(),
                    agent->feature_normalizer());
    restore_transitions(file, arch, reward_dim, what, *agent);
    return agent;
  } catch (const json::exception& e) {
    throw Error(ErrorKind::io, what + ": malformed agent configuration: " + e.what());
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::io || e.kind() == ErrorKind::version) throw;
    throw Error(ErrorKind::io, what + ": inconsistent agent configuration: " + e.what());
  }
}

}  // namespace mofb::core
