// Episodes in the replay buffer and what trains on them: the buffer links each transition to
// the next step of its episode and records how episodes end (terminal, truncated); collection,
// datasets and checkpoints (versioned: version-1 files infer episodes) keep those links;
// hindsight goal latents and multi-step targets (cut at the first non-greedy action) follow
// them, deterministically for any thread count; the gamma schedule and update repeats.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "checkpoint_bytes.h"
#include "core/env/registry.h"
#include "core/fb/checkpoint.h"
#include "core/fb/fb_agent.h"
#include "core/io/safetensors.h"
#include "core/util/error.h"
#include "corridor_env.h"
#include "env_architecture.h"

namespace mofb::core {
namespace {

constexpr std::size_t kNoSlot = ReplayBuffer::kNoSlot;

// Adds the corridor walk 0 -> 1 -> ... -> length as one episode ending as told.
std::vector<std::uint64_t> add_walk(ReplayBuffer& buffer, int first, int length, EpisodeEnd end) {
  std::vector<std::uint64_t> serials;
  std::uint64_t previous = ReplayBuffer::kNoPrevious;
  for (int i = 0; i < length; ++i) {
    const double obs = first + i, next = first + i + 1;
    previous =
        buffer.add(&obs, 1, &next, i + 1 == length ? end : EpisodeEnd::none, nullptr, previous);
    serials.push_back(previous);
  }
  return serials;
}

TEST(ReplayEpisodes, LinksFollowTheEpisodeAndStopAtItsEnd) {
  ReplayBuffer buffer(100, 1, 0);
  add_walk(buffer, 0, 5, EpisodeEnd::terminal);    // slots 0-4
  add_walk(buffer, 10, 3, EpisodeEnd::truncated);  // slots 5-7
  EXPECT_EQ(buffer.next_in_episode(0), 1u);
  EXPECT_EQ(buffer.next_in_episode(3), 4u);
  EXPECT_EQ(buffer.next_in_episode(4), kNoSlot);  // terminal: the episode ends
  EXPECT_EQ(buffer.next_in_episode(7), kNoSlot);  // truncated too
  EXPECT_TRUE(buffer.terminal(4));
  EXPECT_EQ(buffer.end(7), EpisodeEnd::truncated);
  EXPECT_FALSE(buffer.terminal(7));
  // later_in_episode(i, j): the slot whose next observation is j steps after obs(i).
  EXPECT_EQ(buffer.later_in_episode(0, 1), 0u);
  EXPECT_EQ(*buffer.next_obs(buffer.later_in_episode(0, 3)), 3.0);
  EXPECT_EQ(*buffer.next_obs(buffer.later_in_episode(1, 100)), 5.0);  // stopped at the end
  EXPECT_EQ(*buffer.next_obs(buffer.later_in_episode(5, 2)), 12.0);
  EXPECT_EQ(*buffer.next_obs(buffer.later_in_episode(6, 9)), 13.0);  // not into another episode
}

TEST(ReplayEpisodes, OverwrittenStepsAreNeverLinkedAndLinksSurviveTheRing) {
  ReplayBuffer buffer(4, 1, 0);
  const auto serials = add_walk(buffer, 0, 6, EpisodeEnd::terminal);  // wraps the ring
  // Slots now hold steps 4, 5, 2, 3 (serials 4, 5, 2, 3): 2 -> 3 -> 4 -> 5 still link.
  EXPECT_EQ(buffer.later_in_episode(2, 4), 1u);
  EXPECT_EQ(*buffer.next_obs(buffer.later_in_episode(2, 4)), 6.0);
  EXPECT_EQ(buffer.next_in_episode(1), kNoSlot);
  // A predecessor that was overwritten gives no link (and does not link the slot it became).
  const double obs = 42, next = 43;
  buffer.add(&obs, 0, &next, EpisodeEnd::none, nullptr, serials[0]);
  EXPECT_EQ(buffer.next_in_episode(2), kNoSlot);  // slot 2 held serials[2]: not serials[0]
  EXPECT_EQ(buffer.next_in_episode(3), 0u);       // 3 -> 4 (slot 0) kept
}

TEST(ReplayEpisodes, ContinuedByCutsADatasetIntoEpisodes) {
  ReplayBuffer buffer(16, 1, 0);
  const double a = 0, b = 1, c = 2, far = 7;
  EXPECT_EQ(buffer.continued_by(&a), ReplayBuffer::kNoPrevious);
  const std::uint64_t first = buffer.add(&a, 1, &b, EpisodeEnd::none, nullptr);
  EXPECT_EQ(buffer.continued_by(&b), first);
  EXPECT_EQ(buffer.continued_by(&far), ReplayBuffer::kNoPrevious);
  buffer.add(&b, 1, &c, EpisodeEnd::terminal, nullptr, buffer.continued_by(&b));
  EXPECT_EQ(buffer.next_in_episode(0), 1u);
  EXPECT_EQ(buffer.continued_by(&c), ReplayBuffer::kNoPrevious);  // after a terminal
}

// Every stored transition's link leads to the step that followed it: its observation is the
// linked one's predecessor's next observation, and nothing links past an episode's end.
void expect_consistent_episodes(const ReplayBuffer& buffer, std::size_t* linked = nullptr) {
  std::size_t links = 0;
  std::vector<int> incoming(buffer.size(), 0);
  for (std::size_t i = 0; i < buffer.size(); ++i) {
    const std::size_t next = buffer.next_in_episode(i);
    if (next == kNoSlot) continue;
    ++links;
    ++incoming[next];
    EXPECT_EQ(buffer.end(i), EpisodeEnd::none) << i;
    for (std::size_t c = 0; c < buffer.obs_dim(); ++c)
      ASSERT_EQ(buffer.obs(next)[c], buffer.next_obs(i)[c]) << i << " -> " << next;
  }
  for (std::size_t i = 0; i < buffer.size(); ++i) EXPECT_LE(incoming[i], 1) << i;
  if (linked) *linked = links;
}

FbHyperparameters hindsight_hyperparameters() {
  FbHyperparameters hp;
  hp.batch_size = 32;
  hp.random_steps = 200;
  return hp;
}

TEST(ReplayEpisodes, CollectionLinksEveryEpisodeAloneAndInLanes) {
  for (std::size_t lanes : {std::size_t{1}, std::size_t{3}}) {
    BuiltinOptions options;
    options.max_steps = 7;  // short episodes: many truncations
    auto env = make_builtin("dst-convex", options);
    FbHyperparameters hp = hindsight_hyperparameters();
    hp.collection_envs = lanes;
    FbAgent agent(architecture_for(*env, 8, 16, 1), hp, env->spec().reward_dim);
    agent.train_online(*env, 700, nullptr, 0);
    const ReplayBuffer& buffer = agent.buffer();
    std::size_t links = 0, ends = 0, truncations = 0;
    expect_consistent_episodes(buffer, &links);
    for (std::size_t i = 0; i < buffer.size(); ++i) {
      ends += buffer.end(i) != EpisodeEnd::none;
      truncations += buffer.end(i) == EpisodeEnd::truncated;
    }
    EXPECT_GT(truncations, 0u) << lanes;
    EXPECT_EQ(ends, agent.episodes()) << lanes;
    // Every step links onward but the last of each episode, ended or still running (at most
    // one per lane).
    ASSERT_GE(buffer.size(), links + ends);
    EXPECT_LE(buffer.size() - links - ends, lanes) << lanes;
    EXPECT_GT(links, buffer.size() / 2) << lanes;
  }
}

TEST(ReplayEpisodes, AddTransitionsInfersEpisodesFromContinuity) {
  Corridor corridor(6);
  FbAgent agent(architecture_for(corridor, 8, 16), hindsight_hyperparameters(), 0);
  const std::vector<double> obs = {0, 1, 2, 0, 1}, next = {1, 2, 3, 1, 0};
  const std::vector<std::int32_t> actions = {1, 1, 1, 1, 0}, terminals = {0, 0, 1, 0, 0};
  agent.add_transitions(obs.data(), actions.data(), next.data(), terminals.data(), 5);
  const ReplayBuffer& buffer = agent.buffer();
  EXPECT_EQ(buffer.next_in_episode(0), 1u);
  EXPECT_EQ(buffer.next_in_episode(1), 2u);
  EXPECT_EQ(buffer.next_in_episode(2), kNoSlot);  // terminal
  EXPECT_EQ(buffer.next_in_episode(3), 4u);       // 0 -> 1, then 1 -> 0
  // A later call continues the last episode when it starts where that one stopped.
  const double more_obs = 0, more_next = 1;
  const std::int32_t action = 1, terminal = 0;
  agent.add_transitions(&more_obs, &action, &more_next, &terminal, 1);
  EXPECT_EQ(buffer.next_in_episode(4), 5u);
}

std::unique_ptr<FbAgent> trained_with_hindsight(double hindsight_ratio, int threads,
                                                std::uint64_t steps = 900) {
  BuiltinOptions options;
  options.max_steps = 30;
  auto env = make_builtin("dst-convex", options);
  FbHyperparameters hp = hindsight_hyperparameters();
  hp.hindsight_ratio = hindsight_ratio;
  auto agent =
      std::make_unique<FbAgent>(architecture_for(*env, 8, 16, 5), hp, env->spec().reward_dim);
  agent->set_threads(threads);
  agent->train_online(*env, steps, nullptr, 0);
  return agent;
}

TEST(HindsightGoals, ChangeTrainingAndStayDeterministicAcrossThreads) {
  const auto off = trained_with_hindsight(0.0, 1), on = trained_with_hindsight(0.5, 1),
             on_two = trained_with_hindsight(0.5, 2);
  EXPECT_NE(checkpoint_bytes(*off), checkpoint_bytes(*on));
  EXPECT_EQ(checkpoint_bytes(*on), checkpoint_bytes(*on_two));
  EXPECT_EQ(on->hyperparameters().hindsight_ratio, 0.5);
}

TEST(HindsightGoals, EveryRowHindsightTrainsOnlineAndOnADataset) {
  const auto online = trained_with_hindsight(1.0, 1, 600);
  EXPECT_GT(online->updates(), 0u);
  // A dataset of walks 0 -> 1 -> ... -> 4 -> 3 (linked while each next is the following obs,
  // cut where the next walk starts at 0): hindsight goals follow the walks, and a walk's last
  // step takes its own next state.
  Corridor corridor(6);
  FbHyperparameters hp = hindsight_hyperparameters();
  hp.hindsight_ratio = 1.0;
  FbAgent agent(architecture_for(corridor, 8, 16), hp, 0);
  std::vector<double> obs, next;
  std::vector<std::int32_t> actions, terminals;
  for (int i = 0; i < 64; ++i) {
    obs.push_back(i % 5);
    next.push_back(i % 5 == 4 ? 3 : i % 5 + 1);
    actions.push_back(i % 5 == 4 ? 0 : 1);
    terminals.push_back(0);
  }
  agent.add_transitions(obs.data(), actions.data(), next.data(), terminals.data(), obs.size());
  std::size_t links = 0;
  expect_consistent_episodes(agent.buffer(), &links);
  EXPECT_EQ(links, 64u - 13u);  // 13 walks (the last one cut at 4 steps)
  agent.train_offline(50, nullptr, 0);
  std::vector<double> q(2), z(8, 1.0);
  agent.q_values(obs.data(), z.data(), 1, q.data());
  EXPECT_TRUE(std::isfinite(q[0]) && std::isfinite(q[1]));
}

TEST(CheckpointEpisodes, RoundTripKeepsEpisodesAndVersionOneInfersThem) {
  const auto agent = trained_with_hindsight(0.5, 1, 500);
  std::size_t links = 0;
  expect_consistent_episodes(agent->buffer(), &links);
  ASSERT_GT(links, 0u);
  io::TensorFile file = agent_to_tensors(*agent, "test");
  EXPECT_EQ(file.metadata.at("mofb.agent_data_version"), "2");
  const auto loaded = agent_from_tensors(file, "a version-2 checkpoint");
  ASSERT_EQ(loaded->buffer().size(), agent->buffer().size());
  for (std::size_t i = 0; i < agent->buffer().size(); ++i) {
    EXPECT_EQ(loaded->buffer().next_in_episode(i), agent->buffer().next_in_episode(i)) << i;
    EXPECT_EQ(loaded->buffer().end(i), agent->buffer().end(i)) << i;
  }
  // Version 1 (no episode tensors, no version key): links inferred by continuity, so every one
  // the agent had is found (collection stores an episode's steps in order), and truncations
  // are not known.
  io::TensorFile old;
  for (const io::Tensor& t : file.tensors)
    if (t.name != "data.truncated" && t.name != "data.episode_next") old.tensors.push_back(t);
  old.metadata = file.metadata;
  old.metadata.erase("mofb.agent_data_version");
  const auto inferred = agent_from_tensors(old, "a version-1 checkpoint");
  std::size_t inferred_links = 0;
  expect_consistent_episodes(inferred->buffer(), &inferred_links);
  EXPECT_GE(inferred_links, links);
  for (std::size_t i = 0; i < agent->buffer().size(); ++i) {
    const std::size_t next = agent->buffer().next_in_episode(i);
    if (next != kNoSlot) {
      EXPECT_EQ(inferred->buffer().next_in_episode(i), next) << i;
    }
  }
}

TEST(CheckpointEpisodes, BadEpisodeTensorsAndUnknownVersionsAreRefused) {
  const auto agent = trained_with_hindsight(0.0, 1, 300);
  const io::TensorFile file = agent_to_tensors(*agent, "test");
  auto expect_refused = [](io::TensorFile f, const std::string& needle) {
    try {
      agent_from_tensors(f, "bad");
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::io);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  io::TensorFile future = file;
  future.metadata["mofb.agent_data_version"] = "3";
  expect_refused(future, "version 3");
  // A link backwards (to itself) and two links into one transition.
  for (const std::int64_t bad : {std::int64_t{0}, std::int64_t{5}}) {
    io::TensorFile broken = file;
    for (io::Tensor& t : broken.tensors) {
      if (t.name != "data.episode_next") continue;
      std::vector<std::int64_t> values(t.shape[0]);
      std::memcpy(values.data(), t.bytes.data(), t.bytes.size());
      values[0] = bad;
      values[1] = 5;
      values[2] = 5;
      std::memcpy(t.bytes.data(), values.data(), t.bytes.size());
    }
    expect_refused(broken, "data.episode_next");
  }
  io::TensorFile missing;
  for (const io::Tensor& t : file.tensors)
    if (t.name != "data.truncated") missing.tensors.push_back(t);
  missing.metadata = file.metadata;
  expect_refused(missing, "data.truncated");
}

// A corridor dataset of walks to the right, from every start cell to the terminal last cell.
void add_rightward_walks(FbAgent& agent, int cells, int repeats) {
  std::vector<double> obs, next;
  std::vector<std::int32_t> actions, terminals;
  for (int r = 0; r < repeats; ++r) {
    for (int start = 0; start + 1 < cells; ++start) {
      for (int c = start; c + 1 < cells; ++c) {
        obs.push_back(c);
        next.push_back(c + 1);
        actions.push_back(1);
        terminals.push_back(c + 2 == cells ? 1 : 0);
      }
    }
  }
  agent.add_transitions(obs.data(), actions.data(), next.data(), terminals.data(), obs.size());
}

constexpr int kCells = 12;  // the corridor of the multi-step tests

// An agent on rightward walks of a kCells corridor, after `updates` offline updates.
std::unique_ptr<FbAgent> corridor_walk_agent(const FbHyperparameters& hp, std::uint64_t updates) {
  Corridor corridor(kCells);
  auto agent = std::make_unique<FbAgent>(architecture_for(corridor, 8, 16, 2), hp, 0);
  add_rightward_walks(*agent, kCells, 2);
  agent->train_offline(updates, nullptr, 0);
  return agent;
}

int decode_cell(const Mat<float>& one_hot, Eigen::Index row) {
  Eigen::Index cell = 0;
  one_hot.row(row).maxCoeff(&cell);
  return static_cast<int>(cell);
}

// Every row's later positives are the next states of its episode's following steps, as long as
// the latent's greedy action (of the networks before the update) is the stored one, up to
// multistep - 1 of them and up to the terminal; weights gamma^k, the target bootstraps from the
// last one with gamma^(k+1).
TEST(MultistepTargets, FollowTheEpisodeWhileTheStoredActionIsGreedy) {
  FbHyperparameters hp = hindsight_hyperparameters();
  hp.multistep = 5;
  hp.absorbing_terminals = false;
  const auto owned = corridor_walk_agent(hp, 40);
  FbAgent& agent = *owned;
  // A copy with the same online networks takes the next update; `agent` answers what the
  // greedy actions were before it.
  auto copy = agent_from_tensors(agent_to_tensors(agent, "test"), "copy");
  copy->set_counters(agent.env_steps(), agent.updates(), agent.episodes());
  const FbLossTerms terms = copy->update();
  const FbBatch<float>& b = copy->last_batch();
  EXPECT_DOUBLE_EQ(terms.later_steps,
                   static_cast<double>(b.later_rows.size()) / static_cast<double>(b.obs.rows()));
  const double gamma = hp.gamma;
  std::size_t later = 0, cut_by_policy = 0, continued = 0;
  for (Eigen::Index i = 0; i < b.obs.rows(); ++i) {
    const int cell = decode_cell(b.obs, i);
    ASSERT_EQ(decode_cell(b.next_obs, i), cell + 1);
    std::vector<double> z(8);
    for (int c = 0; c < 8; ++c) z[static_cast<std::size_t>(c)] = b.z(i, c);
    int expected = 0;  // later steps kept
    for (int k = 1; k < static_cast<int>(hp.multistep); ++k) {
      const int at = cell + k;      // the state of step t + k
      if (at + 1 >= kCells) break;  // the row's step k - 1 entered the terminal
      double obs = at;
      int greedy = 0;
      agent.greedy_actions(&obs, z.data(), 1, &greedy);
      if (greedy != 1) {
        ++cut_by_policy;
        break;
      }
      ++expected;
    }
    int kept = 0;
    double weight = 1;
    while (later < b.later_rows.size() && b.later_rows[later] == i) {
      ++kept;
      weight *= gamma;
      EXPECT_EQ(decode_cell(b.later_obs, static_cast<Eigen::Index>(later)), cell + 1 + kept);
      EXPECT_FLOAT_EQ(b.later_weights[later], static_cast<float>(weight));
      ++later;
    }
    EXPECT_EQ(kept, expected) << "row " << i << " at cell " << cell;
    continued += kept != 0;
    EXPECT_EQ(decode_cell(b.bootstrap_obs, i), cell + 1 + kept);
    const bool ends = cell + 1 + kept == kCells - 1;  // the last step kept entered the terminal
    EXPECT_FLOAT_EQ(b.discount[static_cast<std::size_t>(i)],
                    ends ? 0.0f : static_cast<float>(weight * gamma));
  }
  EXPECT_EQ(later, b.later_rows.size());
  EXPECT_GT(continued, 0u);  // the test sees both kinds of rows
  EXPECT_GT(cut_by_policy, 0u);
}

// Without the cut every row keeps its episode's next multistep - 1 steps, or up to the terminal.
TEST(MultistepTargets, UncutTracesFollowTheStoredActionsToTheirLength) {
  FbHyperparameters hp = hindsight_hyperparameters();
  hp.multistep = 5;
  hp.multistep_cut = false;
  const auto owned = corridor_walk_agent(hp, 3);
  const FbAgent& agent = *owned;
  const FbBatch<float>& b = agent.last_batch();
  std::vector<int> kept(static_cast<std::size_t>(b.obs.rows()), 0);
  for (int row : b.later_rows) ++kept[static_cast<std::size_t>(row)];
  for (Eigen::Index i = 0; i < b.obs.rows(); ++i) {
    const int cell = decode_cell(b.obs, i);
    if (cell == decode_cell(b.next_obs, i)) continue;  // an absorbing self-loop: no trace
    EXPECT_EQ(kept[static_cast<std::size_t>(i)], std::min(4, kCells - 2 - cell)) << cell;
  }
}

TEST(MultistepTargets, ChangeTrainingAndStayDeterministicAcrossThreads) {
  auto train = [](std::size_t multistep, int threads) {
    BuiltinOptions options;
    options.max_steps = 30;
    auto env = make_builtin("dst-convex", options);
    FbHyperparameters hp = hindsight_hyperparameters();
    hp.multistep = multistep;
    hp.hindsight_ratio = 0.3;
    auto agent =
        std::make_unique<FbAgent>(architecture_for(*env, 8, 16, 5), hp, env->spec().reward_dim);
    agent->set_threads(threads);
    agent->train_online(*env, 800, nullptr, 0);
    return checkpoint_bytes(*agent);
  };
  const std::string one = train(1, 1), four = train(4, 1), four_two = train(4, 2);
  EXPECT_NE(one, four);
  EXPECT_EQ(four, four_two);
}

TEST(GammaSchedule, MovesLinearlyInTheHorizonAndStays) {
  Corridor corridor(6);
  FbHyperparameters hp = hindsight_hyperparameters();
  hp.gamma = 0.9;         // horizon 10
  hp.gamma_final = 0.99;  // horizon 100
  hp.gamma_anneal_updates = 100;
  FbAgent agent(architecture_for(corridor, 8, 16), hp, 0);
  EXPECT_DOUBLE_EQ(agent.training_gamma(), 0.9);
  add_rightward_walks(agent, 6, 4);
  agent.train_offline(50, nullptr, 0);
  EXPECT_NEAR(agent.training_gamma(), 1.0 - 1.0 / 55.0, 1e-12);  // halfway: horizon 55
  agent.train_offline(100, nullptr, 0);
  EXPECT_DOUBLE_EQ(agent.training_gamma(), 1.0 - 1.0 / 100.0);
  // The batch's discounts follow it.
  EXPECT_FLOAT_EQ(
      *std::max_element(agent.last_batch().discount.begin(), agent.last_batch().discount.end()),
      static_cast<float>(1.0 - 1.0 / 100.0));
  agent.set_param("gamma_anneal_updates", 0);
  EXPECT_DOUBLE_EQ(agent.training_gamma(), 0.9);
}

TEST(UpdateRepeats, TakeThatManyUpdatesPerDueStep) {
  BuiltinOptions options;
  auto env = make_builtin("dst-convex", options);
  FbHyperparameters hp = hindsight_hyperparameters();
  hp.update_every = 2;
  hp.update_repeats = 3;
  FbAgent agent(architecture_for(*env, 8, 16), hp, env->spec().reward_dim);
  agent.train_online(*env, 600, nullptr, 0);
  // Updates are due at steps 200, 202, ..., 600 (random_steps 200, batch 32 by then).
  EXPECT_EQ(agent.updates(), 3u * ((600 - 200) / 2 + 1));
}

}  // namespace
}  // namespace mofb::core
