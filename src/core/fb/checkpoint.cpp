#include "core/fb/checkpoint.h"

#include <nlohmann/json.hpp>

#include "core/fb/checkpoint_parts.h"
#include "core/fb/hyperparameters.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

using nlohmann::json;

constexpr const char* kConfigKey = "mofb.agent";
constexpr const char* kLibraryKey = "mofb.library_version";
// The version of the stored transitions' layout: 1 (libmofb 1.0-1.1) has no episode
// structure; 2 adds data.truncated and data.episode_next (docs/checkpoint-format.md).
constexpr const char* kDataVersionKey = "mofb.agent_data_version";
constexpr int kDataVersion = 2;

// The online networks' tensor-name prefixes.
std::vector<std::pair<std::string, const nn::Mlp<float>*>> networks(const FbNetworks<float>& net) {
  return {{"F.trunk.", &net.f_trunk},
          {"F.head0.", &net.f_heads[0]},
          {"F.head1.", &net.f_heads[1]},
          {"B.", &net.b}};
}

ObsEncoding encoding_from(const std::string& name, const std::string& what) {
  if (name == "raw") return ObsEncoding::raw;
  if (name == "scaled") return ObsEncoding::scaled;
  if (name == "one_hot") return ObsEncoding::one_hot;
  throw Error(ErrorKind::io, what + ": unknown observation encoding '" + name + "'");
}

json config_json(const FbAgent& agent) {
  const FbArchitecture& a = agent.architecture();
  json hp = json::object();
  for (const HyperparameterInfo& info : hyperparameter_table()) {
    hp[info.name] = get_hyperparameter(agent.hyperparameters(), info.name);
  }
  return {{"architecture",
           {{"encoding", encoding_name(a.encoding)},
            {"obs_dim", a.obs_dim},
            {"num_actions", a.num_actions},
            {"obs_low", a.obs_low},
            {"obs_high", a.obs_high},
            {"z_dim", a.z_dim},
            {"f_hidden", a.f_hidden},
            {"b_hidden", a.b_hidden},
            {"seed", a.seed},
            {"layer_norm", a.layer_norm},
            {"normalize_b", a.normalize_b},
            {"twin_heads", a.twin_heads}}},
          {"hyperparameters", hp},
          {"environment", checkpoint::environment_json(agent, agent.buffer().reward_dim())},
          {"counters", checkpoint::counters_json(agent)}};
}

// Indices of up to kCheckpointTransitions transitions, evenly spread.
std::vector<std::size_t> kept_transitions(std::size_t size) {
  std::vector<std::size_t> kept;
  const std::size_t count = std::min(size, kCheckpointTransitions);
  for (std::size_t i = 0; i < count; ++i) kept.push_back(i * size / count);
  return kept;
}

// The architecture part of the configuration JSON.
FbArchitecture architecture_from(const json& a, const std::string& what) {
  FbArchitecture arch;
  arch.encoding = encoding_from(a.at("encoding").get<std::string>(), what);
  arch.obs_dim = a.at("obs_dim").get<std::size_t>();
  arch.num_actions = a.at("num_actions").get<std::size_t>();
  arch.obs_low = a.at("obs_low").get<std::vector<double>>();
  arch.obs_high = a.at("obs_high").get<std::vector<double>>();
  arch.z_dim = a.at("z_dim").get<std::size_t>();
  arch.f_hidden = a.at("f_hidden").get<std::size_t>();
  arch.b_hidden = a.at("b_hidden").get<std::size_t>();
  arch.seed = a.at("seed").get<std::uint64_t>();
  // The network variant (since 1.1); older checkpoints are the default variant.
  arch.layer_norm = a.value("layer_norm", true);
  arch.normalize_b = a.value("normalize_b", true);
  arch.twin_heads = a.value("twin_heads", true);
  return arch;
}

// The hyperparameters part of the configuration JSON.
FbHyperparameters hyperparameters_from(const json& stored) {
  // Hyperparameters added after 1.0 take the value that reproduces the behaviour of the
  // library that wrote a checkpoint without them (1.0 had none of them), not today's default.
  FbHyperparameters hp;
  hp.q_loss_coef = 0.0;
  hp.absorbing_terminals = false;
  hp.learning_rate_half_life = 0;
  hp.double_target = false;
  hp.collection_goal_rarity = 0.0;
  hp.hindsight_ratio = 0.0;
  hp.multistep = 1;
  hp.gamma_anneal_updates = 0;
  hp.update_repeats = 1;
  hp.restart_ratio = 0.0;
  hp.multistep_cut = true;
  hp.bf16_products = false;
  hp.collection_disagreement = 0;
  for (const auto& [name, value] : stored.items()) {
    set_hyperparameter(hp, name, value.get<double>());
  }
  return hp;
}

// The stored transitions' tensors (version 1 has no episode structure: none truncated, no links).
struct StoredTransitions {
  std::int64_t n = 0;
  std::string version;
  std::vector<double> obs, next_obs, rewards;
  std::vector<std::int64_t> actions, episode_next;
  std::vector<std::uint8_t> terminals, truncated;
};

StoredTransitions read_transitions(const io::TensorFile& file, std::int64_t d, std::int64_t r,
                                   const std::string& what) {
  StoredTransitions t;
  const io::Tensor* actions_tensor = io::find_tensor(file, "data.actions");
  require(actions_tensor != nullptr && actions_tensor->shape.size() == 1, ErrorKind::io,
          what + ": missing tensor 'data.actions'");
  const std::int64_t n = t.n = actions_tensor->shape[0];
  t.obs = io::require_values<double>(file, "data.obs", {n, d});
  t.next_obs = io::require_values<double>(file, "data.next_obs", {n, d});
  t.actions = io::require_values<std::int64_t>(file, "data.actions", {n});
  t.terminals = io::require_values<std::uint8_t>(file, "data.terminals", {n});
  t.rewards = io::require_values<double>(file, "data.rewards", {n, r});
  const auto version_it = file.metadata.find(kDataVersionKey);
  t.version = version_it == file.metadata.end() ? "1" : version_it->second;
  require(t.version == "1" || t.version == "2", ErrorKind::io,
          what + ": stored transitions of version " + t.version + " (this library reads 1 and 2)");
  t.truncated.assign(static_cast<std::size_t>(n), 0);
  t.episode_next.assign(static_cast<std::size_t>(n), -1);
  if (t.version == "2") {
    t.truncated = io::require_values<std::uint8_t>(file, "data.truncated", {n});
    t.episode_next = io::require_values<std::int64_t>(file, "data.episode_next", {n});
  }
  return t;
}

// Each stored transition's predecessor in its episode (-1 for none), from data.episode_next.
std::vector<std::int64_t> episode_predecessors(const StoredTransitions& t,
                                               const std::string& what) {
  const std::int64_t n = t.n;
  std::vector<std::int64_t> previous(static_cast<std::size_t>(n), -1);
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t next = t.episode_next[static_cast<std::size_t>(i)];
    require(next == -1 || (next > i && next < n), ErrorKind::io,
            what + ": data.episode_next[" + std::to_string(i) + "] is out of range");
    if (next != -1) {
      require(previous[static_cast<std::size_t>(next)] == -1, ErrorKind::io,
              what + ": data.episode_next links two transitions to " + std::to_string(next));
      previous[static_cast<std::size_t>(next)] = i;
    }
  }
  return previous;
}

// Adds the stored transitions to the agent's buffer, each continuing its predecessor. Version 1
// kept no episodes: a transition continues the one before it when that one led exactly to its
// observation.
void restore_transitions(const StoredTransitions& t, std::int64_t d, std::int64_t r,
                         std::size_t num_actions, const std::string& what, FbAgent& agent) {
  const std::vector<std::int64_t> previous = episode_predecessors(t, what);
  std::vector<std::uint64_t> serials(static_cast<std::size_t>(t.n));
  for (std::int64_t i = 0; i < t.n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    require(t.actions[k] >= 0 && static_cast<std::size_t>(t.actions[k]) < num_actions,
            ErrorKind::io, what + ": data.actions[" + std::to_string(i) + "] is out of range");
    require(!(t.terminals[k] != 0 && t.truncated[k] != 0), ErrorKind::io,
            what + ": transition " + std::to_string(i) + " is both terminal and truncated");
    const EpisodeEnd end = t.terminals[k] != 0   ? EpisodeEnd::terminal
                           : t.truncated[k] != 0 ? EpisodeEnd::truncated
                                                 : EpisodeEnd::none;
    const double* o = t.obs.data() + i * d;
    const std::uint64_t before = t.version == "1" ? agent.buffer().continued_by(o)
                                 : previous[k] == -1
                                     ? ReplayBuffer::kNoPrevious
                                     : serials[static_cast<std::size_t>(previous[k])];
    serials[k] = agent.buffer().add(o, static_cast<int>(t.actions[k]), t.next_obs.data() + i * d,
                                    end, r != 0 ? t.rewards.data() + i * r : nullptr, before);
  }
}

}  // namespace

io::TensorFile agent_to_tensors(const FbAgent& agent, const std::string& library_version) {
  io::TensorFile file;
  for (const auto& [prefix, mlp] : networks(agent.online())) {
    checkpoint::write_network(file, prefix, *mlp);
  }
  const ReplayBuffer& buffer = agent.buffer();
  const std::vector<std::size_t> kept = kept_transitions(buffer.size());
  const auto n = static_cast<std::int64_t>(kept.size());
  const auto d = static_cast<std::int64_t>(buffer.obs_dim());
  const auto r = static_cast<std::int64_t>(buffer.reward_dim());
  std::vector<double> obs, next_obs, rewards;
  std::vector<std::int64_t> actions, episode_next;
  std::vector<std::uint8_t> terminals, truncated;
  // Where each buffer slot sits among the kept transitions (links to a dropped one are cut).
  std::vector<std::int64_t> kept_index(buffer.size(), -1);
  for (std::size_t k = 0; k < kept.size(); ++k) kept_index[kept[k]] = static_cast<std::int64_t>(k);
  for (std::size_t i : kept) {
    obs.insert(obs.end(), buffer.obs(i), buffer.obs(i) + d);
    next_obs.insert(next_obs.end(), buffer.next_obs(i), buffer.next_obs(i) + d);
    if (r != 0) rewards.insert(rewards.end(), buffer.reward(i), buffer.reward(i) + r);
    actions.push_back(buffer.action(i));
    terminals.push_back(buffer.terminal(i) ? 1 : 0);
    truncated.push_back(buffer.end(i) == EpisodeEnd::truncated ? 1 : 0);
    const std::size_t next = buffer.next_in_episode(i);
    episode_next.push_back(next == ReplayBuffer::kNoSlot ? -1 : kept_index[next]);
  }
  io::add_tensor(file, "data.obs", {n, d}, obs);
  io::add_tensor(file, "data.actions", {n}, actions);
  io::add_tensor(file, "data.next_obs", {n, d}, next_obs);
  io::add_tensor(file, "data.terminals", {n}, terminals);
  io::add_tensor(file, "data.rewards", {n, r}, rewards);
  io::add_tensor(file, "data.truncated", {n}, truncated);
  io::add_tensor(file, "data.episode_next", {n}, episode_next);
  file.metadata[kConfigKey] = config_json(agent).dump();
  file.metadata[kLibraryKey] = library_version;
  file.metadata[kDataVersionKey] = std::to_string(kDataVersion);
  return file;
}

std::unique_ptr<FbAgent> agent_from_tensors(const io::TensorFile& file, const std::string& what) {
  const auto config_it = file.metadata.find(kConfigKey);
  require(config_it != file.metadata.end(), ErrorKind::io,
          what + ": not an FB agent checkpoint (no '" + std::string(kConfigKey) + "' metadata)");
  json config;
  try {
    config = json::parse(config_it->second);
    const FbArchitecture arch = architecture_from(config.at("architecture"), what);
    const FbHyperparameters hp = hyperparameters_from(config.at("hyperparameters"));
    const auto reward_dim = checkpoint::reward_dim(config);
    auto agent = std::make_unique<FbAgent>(arch, hp, reward_dim);
    checkpoint::restore_environment_and_counters(config, *agent);
    for (const auto& [prefix, mlp_view] : networks(agent->online())) {
      checkpoint::read_network(file, prefix, *const_cast<nn::Mlp<float>*>(mlp_view));
    }
    agent->target().copy_parameters_from(agent->online());
    const auto d = static_cast<std::int64_t>(arch.obs_dim);
    const auto r = static_cast<std::int64_t>(reward_dim);
    restore_transitions(read_transitions(file, d, r, what), d, r, arch.num_actions, what, *agent);
    return agent;
  } catch (const json::exception& e) {
    throw Error(ErrorKind::io, what + ": malformed agent configuration: " + e.what());
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::io) throw;
    throw Error(ErrorKind::io, what + ": inconsistent agent configuration: " + e.what());
  }
}

void save_agent(const std::string& path, const FbAgent& agent, const std::string& library_version) {
  io::save_safetensors(path, agent_to_tensors(agent, library_version));
}

std::unique_ptr<FbAgent> load_agent(const std::string& path) {
  return agent_from_tensors(io::load_safetensors(path), path);
}

}  // namespace mofb::core
