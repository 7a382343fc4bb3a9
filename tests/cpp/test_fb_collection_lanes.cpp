// Online collection in lanes (collection_envs > 1): every copy is stepped, in lockstep rounds;
// the result is deterministic (thread counts, chunked calls); an environment that cannot be
// cloned is refused before anything changes; the clones live as long as the agent trains on
// the same environment.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "checkpoint_bytes.h"
#include "core/env/registry.h"
#include "core/fb/checkpoint.h"
#include "core/io/safetensors.h"
#include "core_errors.h"
#include "corridor_env.h"
#include "env_architecture.h"

namespace mofb::core {
namespace {

FbHyperparameters lanes_hyperparameters(std::size_t lanes) {
  FbHyperparameters hp;
  hp.batch_size = 32;
  hp.random_steps = 100;
  hp.collection_envs = lanes;
  return hp;
}

std::unique_ptr<FbAgent> small_agent(const Environment& env, std::size_t lanes,
                                     std::uint64_t seed = 3) {
  return std::make_unique<FbAgent>(architecture_for(env, 16, 32, seed),
                                   lanes_hyperparameters(lanes), env.spec().reward_dim);
}

// A corridor that counts, over all its clones, the copies made and each copy's steps.
struct CopyLog {
  int clones = 0;
  std::vector<int> steps;  // per copy, in creation order (the original first)
};

class LoggedCorridor final : public Environment {
 public:
  LoggedCorridor(std::shared_ptr<CopyLog> log, bool clonable = true)
      : Environment(Corridor::spec(6)), log_(std::move(log)), clonable_(clonable) {
    index_ = log_->steps.size();
    log_->steps.push_back(0);
  }
  std::unique_ptr<Environment> clone() const override {
    if (!clonable_) throw Error(ErrorKind::not_supported, "this corridor has no clone");
    ++log_->clones;
    return std::make_unique<LoggedCorridor>(log_);
  }

 protected:
  void do_reset(std::uint64_t, double* obs) override { obs[0] = cell_ = 0; }
  StepOutcome do_step(int action, double* obs, double* reward) override {
    ++log_->steps[index_];
    cell_ = action == 0 ? std::max(0, cell_ - 1) : cell_ + 1;
    obs[0] = cell_;
    reward[0] = cell_ == 5 ? 1.0 : 0.0;
    return {cell_ == 5, false};
  }

 private:
  std::shared_ptr<CopyLog> log_;
  bool clonable_;
  std::size_t index_ = 0;
  int cell_ = 0;
};

TEST(FbCollectionLanes, EveryLaneTakesOneStepPerRound) {
  auto log = std::make_shared<CopyLog>();
  LoggedCorridor env(log);
  auto agent = small_agent(env, 4);
  agent->train_online(env, 402, nullptr, 0);
  EXPECT_EQ(log->clones, 3);
  // 100 full rounds, then a partial one of the first two lanes.
  EXPECT_EQ(log->steps, (std::vector<int>{101, 101, 100, 100}));
  EXPECT_EQ(agent->env_steps(), 402u);
  EXPECT_GT(agent->updates(), 0u);
}

TEST(FbCollectionLanes, TheFirstRoundStartsAnEpisodeInEachLane) {
  auto env = make_builtin("dst-convex", {});
  auto lanes = small_agent(*env, 4);
  lanes->train_online(*env, 8, nullptr, 0);
  // Four episodes in parallel: the first four transitions all leave the start cell.
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(lanes->buffer().obs(i)[0], 0.0) << i;
    EXPECT_EQ(lanes->buffer().obs(i)[1], 0.0) << i;
  }
  auto alone = small_agent(*env, 1);
  alone->train_online(*env, 8, nullptr, 0);
  EXPECT_NE(checkpoint_bytes(*lanes), checkpoint_bytes(*alone));
}

TEST(FbCollectionLanes, SameSeedGivesBitIdenticalAgentsWithOneAndTwoThreads) {
  std::vector<std::string> bytes;
  for (int threads : {1, 2, 1}) {
    auto env = make_builtin("dst-convex", {});
    auto agent = small_agent(*env, 8);
    agent->set_threads(threads);
    agent->train_online(*env, 1200, nullptr, 0);
    EXPECT_GT(agent->updates(), 400u);
    bytes.push_back(checkpoint_bytes(*agent));
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  EXPECT_EQ(bytes[0], bytes[2]);
}

TEST(FbCollectionLanes, CallsOfWholeRoundsResumeTheLanesEpisodes) {
  auto env_a = make_builtin("dst-concave", {});
  auto env_b = make_builtin("dst-concave", {});
  auto one_call = small_agent(*env_a, 4);
  one_call->train_online(*env_a, 1200, nullptr, 0);
  auto chunked = small_agent(*env_b, 4);
  for (int chunk = 0; chunk < 3; ++chunk) chunked->train_online(*env_b, 400, nullptr, 0);
  EXPECT_EQ(checkpoint_bytes(*chunked), checkpoint_bytes(*one_call));
  EXPECT_EQ(chunked->episodes(), one_call->episodes());
}

TEST(FbCollectionLanes, ReportsOncePerRoundThatCrossesAMultipleAndStopsWhenAsked) {
  auto env = make_builtin("dst-convex", {});
  auto agent = small_agent(*env, 3);
  std::vector<std::uint64_t> done;
  agent->train_online(
      *env, 100,
      [&](const TrainProgress& p) {
        done.push_back(p.chunk_done);
        return true;
      },
      10);
  // Rounds end at 3, 6, ..., 99, then 100: the first round end at or past each multiple of 10.
  EXPECT_EQ(done, (std::vector<std::uint64_t>{12, 21, 30, 42, 51, 60, 72, 81, 90, 100}));
  auto stopped = small_agent(*env, 3);
  stopped->train_online(
      *env, 100, [](const TrainProgress& p) { return p.chunk_done < 21; }, 10);
  EXPECT_EQ(stopped->env_steps(), 21u);
}

TEST(FbCollectionLanes, AnEnvironmentWithoutCloneIsRefusedBeforeAnythingChanges) {
  auto log = std::make_shared<CopyLog>();
  LoggedCorridor env(log, /*clonable=*/false);
  auto agent = small_agent(env, 2);
  const std::string message =
      error_message(ErrorKind::not_supported, [&] { agent->train_online(env, 10, nullptr, 0); });
  EXPECT_NE(message.find("collection_envs = 2"), std::string::npos) << message;
  EXPECT_NE(message.find("corridor"), std::string::npos) << message;
  EXPECT_EQ(agent->env_steps(), 0u);
  EXPECT_EQ(agent->buffer().size(), 0u);
  EXPECT_EQ(agent->environment_name(), "");
  EXPECT_EQ(log->steps, std::vector<int>{0});
  // With one lane the same environment trains.
  agent->set_param("collection_envs", 1);
  agent->train_online(env, 10, nullptr, 0);
  EXPECT_EQ(agent->env_steps(), 10u);
}

TEST(FbCollectionLanes, ClonesAreKeptForTheSameEnvironmentAndRemadeForAnother) {
  auto log = std::make_shared<CopyLog>();
  LoggedCorridor first(log);
  auto agent = small_agent(first, 3);
  agent->train_online(first, 30, nullptr, 0);
  agent->train_online(first, 30, nullptr, 0);
  EXPECT_EQ(log->clones, 2);
  LoggedCorridor second(log);
  agent->train_online(second, 30, nullptr, 0);
  EXPECT_EQ(log->clones, 4);
  agent->set_param("collection_envs", 4);
  agent->train_online(second, 40, nullptr, 0);
  EXPECT_EQ(log->clones, 7);
  // Copies in creation order: first, its 2 clones, second, its 2 clones, then the 3 clones made
  // for 4 lanes; each old set stopped stepping when it was replaced.
  EXPECT_EQ(log->steps, (std::vector<int>{20, 20, 20, 20, 10, 10, 10, 10, 10}));
}

TEST(FbCollectionLanes, TheParameterIsNamedAndBounded) {
  auto env = make_builtin("dst-convex", {});
  auto agent = small_agent(*env, 1);
  expect_error(ErrorKind::out_of_range, [&] { agent->set_param("collection_envs", 0); });
  expect_error(ErrorKind::invalid_argument, [&] { agent->set_param("collection_envs", 2.5); });
  agent->set_param("collection_envs", 16);
  EXPECT_EQ(agent->hyperparameters().collection_envs, 16u);
}

}  // namespace
}  // namespace mofb::core
