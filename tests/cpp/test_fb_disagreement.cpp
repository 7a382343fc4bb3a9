// Collection latents chosen by the twin heads' disagreement (collection_disagreement): the
// choice is the latent whose heads' values differ most at the observation, checked against the
// heads' mean and minimum; nothing changes during the warm-up or with one candidate; training
// with it stays bit-identical for any thread count and in lanes; old checkpoints load it off.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "checkpoint_bytes.h"
#include "core/env/registry.h"
#include "core/fb/checkpoint.h"
#include "core/fb/fb_agent.h"
#include "core/io/safetensors.h"
#include "core/util/random.h"
#include "env_architecture.h"

namespace mofb::core {
namespace {

FbHyperparameters disagreement_hyperparameters(std::size_t candidates) {
  FbHyperparameters hp;
  hp.batch_size = 32;
  hp.random_steps = 200;
  hp.z_resample_every = 10;
  hp.collection_disagreement = candidates;
  return hp;
}

std::unique_ptr<FbAgent> trained_with_disagreement(std::size_t candidates, std::uint64_t steps,
                                                   int threads = 1, std::size_t lanes = 1,
                                                   std::uint64_t random_steps = 200) {
  auto env = make_builtin("dst-convex", BuiltinOptions{});
  FbHyperparameters hp = disagreement_hyperparameters(candidates);
  hp.collection_envs = lanes;
  hp.random_steps = random_steps;
  auto agent =
      std::make_unique<FbAgent>(architecture_for(*env, 8, 32, 5), hp, env->spec().reward_dim);
  agent->set_threads(threads);
  agent->train_online(*env, steps, nullptr, 0);
  return agent;
}

// The checkpoint with the setting itself left out: the networks, counters and data.
std::string learned_bytes(FbAgent& agent) {
  const std::size_t kept = agent.hyperparameters().collection_disagreement;
  agent.hyperparameters().collection_disagreement = 0;
  std::string bytes = checkpoint_bytes(agent);
  agent.hyperparameters().collection_disagreement = kept;
  return bytes;
}

// max_a |Q_0 - Q_1| = max_a 2 (mean - min) of the two heads, from the agent's own reductions.
std::vector<double> disagreements(FbAgent& agent, const double* obs, const std::vector<double>& z,
                                  std::size_t count) {
  const std::size_t actions = agent.architecture().num_actions;
  std::vector<double> repeated;
  for (std::size_t k = 0; k < count; ++k) {
    repeated.insert(repeated.end(), obs, obs + agent.architecture().obs_dim);
  }
  std::vector<double> mean(count * actions), min(count * actions);
  const TwinReduction kept = agent.hyperparameters().target_reduction;
  agent.hyperparameters().target_reduction = TwinReduction::mean;
  agent.q_values(repeated.data(), z.data(), count, mean.data());
  agent.hyperparameters().target_reduction = TwinReduction::min;
  agent.q_values(repeated.data(), z.data(), count, min.data());
  agent.hyperparameters().target_reduction = kept;
  std::vector<double> gap(count, 0.0);
  for (std::size_t k = 0; k < count; ++k) {
    for (std::size_t a = 0; a < actions; ++a) {
      gap[k] = std::max(gap[k], 2.0 * (mean[k * actions + a] - min[k * actions + a]));
    }
  }
  return gap;
}

TEST(DisagreementLatents, TheChoiceIsTheLatentWhoseHeadsDisagreeMost) {
  const auto agent = trained_with_disagreement(1, 1500);
  const std::size_t d = agent->architecture().z_dim, count = 32;
  RandomStream stream(11, 0, 0);
  for (const std::vector<double>& obs : {std::vector<double>{0, 0}, std::vector<double>{3, 2}}) {
    std::vector<double> z(count * d);
    for (double& v : z) v = stream.normal();
    const std::vector<double> gap = disagreements(*agent, obs.data(), z, count);
    const std::size_t expected =
        static_cast<std::size_t>(std::max_element(gap.begin(), gap.end()) - gap.begin());
    // The heads do disagree, and not alike for every latent: the choice is not a default.
    ASSERT_GT(gap[expected], 1e-3);
    ASSERT_LT(*std::min_element(gap.begin(), gap.end()), 0.9 * gap[expected]);
    EXPECT_EQ(agent->most_disputed_latent(obs.data(), z.data(), count), expected);
    // One latent: that one.
    EXPECT_EQ(agent->most_disputed_latent(obs.data(), z.data(), 1), 0u);
  }
}

TEST(DisagreementLatents, ChangeNothingWithOneCandidateOrDuringTheWarmUp) {
  EXPECT_TRUE(learned_bytes(*trained_with_disagreement(0, 600)) ==
              learned_bytes(*trained_with_disagreement(1, 600)));
  // Random actions throughout: the same data and networks as without them.
  EXPECT_TRUE(learned_bytes(*trained_with_disagreement(0, 600, 1, 1, 1000)) ==
              learned_bytes(*trained_with_disagreement(8, 600, 1, 1, 1000)));
  // After the warm-up they choose other latents, so other data.
  EXPECT_FALSE(learned_bytes(*trained_with_disagreement(0, 1500)) ==
               learned_bytes(*trained_with_disagreement(8, 1500)));
}

TEST(DisagreementLatents, TrainBitIdenticallyOnOneAndTwoThreadsAndInLanes) {
  EXPECT_TRUE(checkpoint_bytes(*trained_with_disagreement(8, 1500, 1)) ==
              checkpoint_bytes(*trained_with_disagreement(8, 1500, 2)));
  EXPECT_TRUE(checkpoint_bytes(*trained_with_disagreement(8, 1500, 1, 4)) ==
              checkpoint_bytes(*trained_with_disagreement(8, 1500, 2, 4)));
}

TEST(DisagreementLatents, RoundTripInCheckpointsAndLoadOffFromOlderOnes) {
  const auto agent = trained_with_disagreement(8, 600);
  io::TensorFile file = agent_to_tensors(*agent, "1.2.0");
  EXPECT_EQ(
      agent_from_tensors(file, "a current checkpoint")->hyperparameters().collection_disagreement,
      8u);
  std::string& config_text = file.metadata.at("mofb.agent");
  nlohmann::json config = nlohmann::json::parse(config_text);
  ASSERT_EQ(config.at("hyperparameters").erase("collection_disagreement"), 1u);
  config_text = config.dump();
  EXPECT_EQ(
      agent_from_tensors(file, "an older checkpoint")->hyperparameters().collection_disagreement,
      0u);
}

}  // namespace
}  // namespace mofb::core
