// The continuous FB agent on mo-mountaincarcontinuous: its checks of the environment, bit-exact
// determinism over thread counts and training chunks, actions in the box, reward latents.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/actor/actor_agent.h"
#include "core/actor/actor_checkpoint.h"
#include "core/env/registry.h"
#include "core/fb/checkpoint.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

std::unique_ptr<Environment> mountain_car() { return make_builtin("mo-mountaincarcontinuous", {}); }

ActorHyperparameters quick_hyperparameters() {
  ActorHyperparameters hp;
  hp.batch_size = 32;
  hp.random_steps = 200;
  hp.z_resample_every = 50;
  hp.replay_capacity = 10000;
  return hp;
}

ActorFbAgent small_agent(const Environment& env, std::uint64_t seed) {
  ActorArchitecture arch = actor_architecture_for(env.spec(), seed);
  arch.z_dim = 8;
  arch.f_hidden = arch.b_hidden = arch.actor_hidden = 32;
  return ActorFbAgent(arch, quick_hyperparameters(), env.spec().reward_dim);
}

std::vector<float> all_parameters(ActorFbAgent& agent) {
  std::vector<float> out;
  const auto append = [&](const nn::Mlp<float>& net) {
    out.insert(out.end(), net.parameters(), net.parameters() + net.num_parameters());
  };
  append(agent.online().fb.f_trunk);
  append(agent.online().fb.f_heads[0]);
  append(agent.online().fb.f_heads[1]);
  append(agent.online().fb.b);
  append(agent.online().actor);
  append(agent.target().f_trunk);
  append(agent.target().b);
  return out;
}

TEST(ActorFbAgent, RefusesDiscreteEnvironmentsAndOtherSpaces) {
  auto dst = make_builtin("dst-convex", {});
  try {
    actor_architecture_for(dst->spec(), 0);
    FAIL() << "a discrete environment was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::not_supported);
  }
  auto car = mountain_car();
  ActorFbAgent agent = small_agent(*car, 1);
  try {
    agent.train_online(*dst, 10, nullptr, 0);
    FAIL() << "training on a discrete environment was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::not_supported);
  }
  ActorArchitecture wider = agent.architecture();
  wider.obs_dim = 3;
  ActorFbAgent other(wider, quick_hyperparameters(), 2);
  try {
    other.train_online(*car, 10, nullptr, 0);
    FAIL() << "an environment of other spaces was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::invalid_argument);
  }
  EXPECT_EQ(other.env_steps(), 0u);
  ActorHyperparameters bad = quick_hyperparameters();
  bad.noise_clip = std::nan("");
  EXPECT_THROW(ActorFbAgent(agent.architecture(), bad, 2), Error);
}

TEST(ActorFbAgent, SameSeedGivesBitIdenticalNetworksOnOneAndTwoThreads) {
  std::vector<float> first;
  for (const int threads : {1, 2}) {
    auto car = mountain_car();
    ActorFbAgent agent = small_agent(*car, 7);
    agent.set_threads(threads);
    agent.train_online(*car, 600, nullptr, 0);
    EXPECT_EQ(agent.env_steps(), 600u);
    EXPECT_EQ(agent.updates(), 285u);  // at every even step from the 32nd (a batch) to the 600th
    if (first.empty()) {
      first = all_parameters(agent);
    } else {
      EXPECT_EQ(all_parameters(agent), first);
    }
  }
}

TEST(ActorFbAgent, TrainingInChunksEqualsOneCall) {
  auto car_one = mountain_car();
  ActorFbAgent one = small_agent(*car_one, 3);
  one.train_online(*car_one, 500, nullptr, 0);
  auto car_chunks = mountain_car();
  ActorFbAgent chunks = small_agent(*car_chunks, 3);
  chunks.train_online(*car_chunks, 180, nullptr, 0);
  chunks.train_online(*car_chunks, 320, nullptr, 0);
  EXPECT_EQ(all_parameters(one), all_parameters(chunks));
  EXPECT_EQ(one.obs_normalizer().mean(), chunks.obs_normalizer().mean());
  // Another seed trains other networks.
  auto car_other = mountain_car();
  ActorFbAgent other = small_agent(*car_other, 4);
  other.train_online(*car_other, 500, nullptr, 0);
  EXPECT_NE(all_parameters(one), all_parameters(other));
}

// The largest |z - B(x'_i)| coordinate over the nearest stored outcome i.
double distance_to_nearest_embedding(const ActorFbAgent& agent, const std::vector<double>& z) {
  const TransitionStore& buffer = agent.buffer();
  const std::size_t d = agent.z_dim();
  std::vector<double> embedded(d);
  double nearest = 1e300;
  for (std::size_t i = 0; i < buffer.size(); ++i) {
    agent.embed(buffer.next_obs(i), buffer.action(i), nullptr, 1, embedded.data());
    double worst = 0;
    for (std::size_t c = 0; c < d; ++c) worst = std::max(worst, std::abs(embedded[c] - z[c]));
    nearest = std::min(nearest, worst);
  }
  return nearest;
}

TEST(ActorFbAgent, GoalSeekingCollectionFollowsStoredOutcomesAndStaysDeterministic) {
  std::vector<float> first;
  for (const int threads : {1, 2}) {
    auto car = mountain_car();
    ActorFbAgent agent = small_agent(*car, 5);
    agent.set_param("collection_goal_ratio", 1.0);
    agent.set_param("collection_goal_candidates", 16);
    agent.set_threads(threads);
    // 401 steps: the latent drawn before step 400 (past random_steps) is a goal's, and the
    // networks have not changed since (the next update comes after step 402). The embedding is
    // not exact only because the observation normaliser saw one more state after the draw.
    agent.train_online(*car, 401, nullptr, 0);
    EXPECT_LT(distance_to_nearest_embedding(agent, agent.collection_latent()), 1e-2);
    agent.train_online(*car, 199, nullptr, 0);
    if (first.empty()) {
      first = all_parameters(agent);
    } else {
      EXPECT_EQ(all_parameters(agent), first);
    }
  }
  // Off (the default), the latents are points of the sphere, not embeddings, and the run differs.
  auto car = mountain_car();
  ActorFbAgent plain = small_agent(*car, 5);
  EXPECT_EQ(plain.hyperparameters().collection_goal_ratio, 0.0);
  plain.train_online(*car, 401, nullptr, 0);
  EXPECT_GT(distance_to_nearest_embedding(plain, plain.collection_latent()), 0.5);
  plain.train_online(*car, 199, nullptr, 0);
  EXPECT_NE(all_parameters(plain), first);
}

TEST(ActorFbAgent, ActsInsideTheActionBoxAndReportsProgress) {
  auto car = mountain_car();
  ActorFbAgent agent = small_agent(*car, 5);
  std::vector<TrainProgress> reports;
  agent.train_online(
      *car, 400,
      [&](const TrainProgress& p) {
        reports.push_back(p);
        return true;
      },
      100);
  ASSERT_EQ(reports.size(), 4u);
  EXPECT_EQ(reports.back().env_steps, 400u);
  EXPECT_TRUE(std::isfinite(reports.back().loss.total()));
  EXPECT_NE(reports.back().actor_loss, 0.0);
  std::vector<double> obs = {-0.5, 0.0, 0.3, 0.05}, z(16, 0.0), actions(2);
  z[0] = z[8] = std::sqrt(8.0);
  agent.act(obs.data(), z.data(), 2, actions.data());
  for (const double a : actions) {
    EXPECT_GE(a, car->spec().action_low[0]);
    EXPECT_LE(a, car->spec().action_high[0]);
  }
  // Q of the policy's own action is finite and depends on the action.
  std::vector<double> q(2), other_actions = {-actions[0], -actions[1]}, q_other(2);
  agent.q_values(obs.data(), actions.data(), z.data(), 2, q.data());
  agent.q_values(obs.data(), other_actions.data(), z.data(), 2, q_other.data());
  EXPECT_TRUE(std::isfinite(q[0]));
  EXPECT_NE(q[0], q_other[0]);
}

TEST(ActorFbAgent, RewardLatentsComeFromTheBufferAndRefuseBadWeights) {
  auto car = mountain_car();
  ActorFbAgent agent = small_agent(*car, 9);
  std::vector<double> w = {1.0, 0.0}, z(8);
  try {
    agent.reward_latent_for_weights(w.data(), z.data());
    FAIL() << "an empty buffer gave a latent";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_state);
  }
  agent.train_online(*car, 100, nullptr, 0);
  agent.reward_latent_for_weights(w.data(), z.data());
  double norm = 0;
  for (const double v : z) norm += v * v;
  EXPECT_NEAR(norm, 8.0, 1e-9);
  std::vector<double> other(8), w2 = {0.0, 1.0};
  agent.reward_latent_for_weights(w2.data(), other.data());
  EXPECT_NE(z, other);
  std::vector<double> zero = {0.0, 0.0}, nan = {std::nan(""), 1.0};
  EXPECT_THROW(agent.reward_latent_for_weights(zero.data(), z.data()), Error);
  EXPECT_THROW(agent.reward_latent_for_weights(nan.data(), z.data()), Error);
}

TEST(ActorFbAgent, CheckpointsRoundTripTheNetworksNormalisersAndData) {
  auto car = mountain_car();
  ActorFbAgent agent = small_agent(*car, 11);
  agent.set_param("exploration_noise", 0.3);
  agent.train_online(*car, 400, nullptr, 0);
  const io::TensorFile file = actor_agent_to_tensors(agent, "test");
  EXPECT_TRUE(is_actor_checkpoint(file));
  const auto loaded = actor_agent_from_tensors(file, "memory");
  EXPECT_EQ(loaded->updates(), agent.updates());
  EXPECT_EQ(loaded->env_steps(), 400u);
  EXPECT_EQ(loaded->buffer().size(), 400u);
  EXPECT_EQ(loaded->hyperparameters().exploration_noise, 0.3);
  EXPECT_EQ(loaded->obs_normalizer().mean(), agent.obs_normalizer().mean());
  EXPECT_EQ(loaded->obs_normalizer().count(), agent.obs_normalizer().count());
  EXPECT_EQ(loaded->environment_name(), "mo-mountaincarcontinuous");
  std::vector<double> obs = {-0.5, 0.01}, z(8, 1.0), a(1), b(1), w = {0.5, 0.5}, za(8), zb(8);
  agent.act(obs.data(), z.data(), 1, a.data());
  loaded->act(obs.data(), z.data(), 1, b.data());
  EXPECT_EQ(a, b);
  agent.reward_latent_for_weights(w.data(), za.data());
  loaded->reward_latent_for_weights(w.data(), zb.data());
  EXPECT_EQ(za, zb);
  // A discrete agent's reader refuses the file, naming what it lacks; a later format is refused.
  EXPECT_THROW(agent_from_tensors(file, "memory"), Error);
  io::TensorFile later = file;
  auto config = later.metadata["mofb.actor_agent"];
  config.replace(config.find("\"format_version\":1"), 18, "\"format_version\":9");
  later.metadata["mofb.actor_agent"] = config;
  try {
    actor_agent_from_tensors(later, "later");
    FAIL() << "a later format was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::version);
  }
}

TEST(ActorFbAgent, SetParamChecksNamesRangesAndState) {
  auto car = mountain_car();
  ActorFbAgent agent = small_agent(*car, 12);
  agent.set_param("replay_capacity", 500);
  EXPECT_EQ(agent.buffer().capacity(), 500u);
  EXPECT_THROW(agent.set_param("epsilon", 0.1), Error);  // a discrete agent's parameter
  EXPECT_THROW(agent.set_param("gamma", 1.5), Error);
  EXPECT_THROW(agent.set_param("batch_size", 2.5), Error);
  agent.train_online(*car, 10, nullptr, 0);
  try {
    agent.set_param("replay_capacity", 600);
    FAIL() << "the capacity changed under stored data";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::bad_state);
  }
}

}  // namespace
}  // namespace mofb::core
