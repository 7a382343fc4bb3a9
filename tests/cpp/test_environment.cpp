// The episode protocol that Environment enforces for every implementation, and the registry.
#include <gtest/gtest.h>

#include <iterator>

#include <cmath>
#include <functional>
#include <limits>

#include "core/env/batch.h"
#include "core/env/registry.h"
#include "core/util/error.h"
#include "core_errors.h"

namespace mofb::core {
namespace {

// A one-dimensional environment whose outputs a test controls.
class ScriptedEnv final : public Environment {
 public:
  explicit ScriptedEnv(std::uint32_t max_steps = 0) : Environment(make_spec(max_steps)) {}
  double next_obs = 0.0;
  double next_reward = 1.0;
  bool terminate = false;
  std::uint64_t last_seed = 0;

  std::unique_ptr<Environment> clone() const override { return std::make_unique<ScriptedEnv>(); }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override {
    last_seed = seed;
    obs[0] = next_obs;
  }
  StepOutcome do_step(int, double* obs, double* reward) override {
    obs[0] = next_obs;
    reward[0] = next_reward;
    StepOutcome outcome;
    outcome.terminated = terminate;
    return outcome;
  }

 private:
  static EnvSpec make_spec(std::uint32_t max_steps) {
    EnvSpec spec;
    spec.name = "scripted";
    spec.obs_dim = 1;
    spec.num_actions = 3;
    spec.reward_dim = 1;
    spec.max_steps = max_steps;
    return spec;
  }
};

ErrorKind kind_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no Error thrown";
  return ErrorKind::internal;
}

TEST(Environment, StepBeforeResetIsAStateError) {
  ScriptedEnv env;
  double obs, reward;
  EXPECT_EQ(kind_of([&] { env.step(0, &obs, &reward); }), ErrorKind::bad_state);
}

TEST(Environment, ActionsOutsideTheRangeAreRefused) {
  ScriptedEnv env;
  double obs, reward;
  env.reset(7, &obs);
  EXPECT_EQ(env.last_seed, 7u);
  EXPECT_EQ(kind_of([&] { env.step(-1, &obs, &reward); }), ErrorKind::out_of_range);
  EXPECT_EQ(kind_of([&] { env.step(3, &obs, &reward); }), ErrorKind::out_of_range);
  // A refused action does not end the episode.
  EXPECT_NO_THROW(env.step(2, &obs, &reward));
}

TEST(Environment, TerminationEndsTheEpisodeUntilReset) {
  ScriptedEnv env;
  double obs, reward;
  env.reset(0, &obs);
  env.terminate = true;
  EXPECT_TRUE(env.step(0, &obs, &reward).terminated);
  EXPECT_FALSE(env.episode_running());
  EXPECT_EQ(kind_of([&] { env.step(0, &obs, &reward); }), ErrorKind::bad_state);
  env.terminate = false;
  env.reset(0, &obs);
  EXPECT_EQ(env.episode_steps(), 0u);
  EXPECT_NO_THROW(env.step(0, &obs, &reward));
  EXPECT_EQ(env.episode_steps(), 1u);
}

TEST(Environment, StepLimitTruncates) {
  ScriptedEnv env(2);
  double obs, reward;
  env.reset(0, &obs);
  EXPECT_FALSE(env.step(0, &obs, &reward).truncated);
  const StepOutcome last = env.step(0, &obs, &reward);
  EXPECT_TRUE(last.truncated);
  EXPECT_FALSE(last.terminated);
  EXPECT_EQ(kind_of([&] { env.step(0, &obs, &reward); }), ErrorKind::bad_state);
}

TEST(Environment, NonFiniteOutputsAreCallbackErrorsAndEndTheEpisode) {
  ScriptedEnv env;
  double obs, reward;
  env.reset(0, &obs);
  env.next_reward = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(kind_of([&] { env.step(0, &obs, &reward); }), ErrorKind::callback);
  EXPECT_EQ(kind_of([&] { env.step(0, &obs, &reward); }), ErrorKind::bad_state);
  env.next_reward = 1.0;
  env.next_obs = std::numeric_limits<double>::infinity();
  EXPECT_EQ(kind_of([&] { env.reset(0, &obs); }), ErrorKind::callback);
  EXPECT_FALSE(env.episode_running());
}

TEST(Environment, NoReferenceFrontByDefault) {
  ScriptedEnv env;
  EXPECT_FALSE(env.has_reference_front());
  EXPECT_EQ(kind_of([&] { env.reference_front(1.0); }), ErrorKind::not_supported);
}

TEST(Environment, CompleteSpecFillsDefaultsAndValidates) {
  EnvSpec spec;
  spec.obs_dim = 2;
  spec.num_actions = 2;
  spec.reward_dim = 2;
  complete_spec(spec);
  EXPECT_EQ(spec.name, "custom");
  EXPECT_EQ(spec.objective_names, (std::vector<std::string>{"objective_0", "objective_1"}));
  EXPECT_TRUE(std::isinf(spec.obs_low[0]) && spec.obs_low[0] < 0);
  EnvSpec bad = spec;
  bad.reward_dim = 0;
  EXPECT_EQ(kind_of([&] { complete_spec(bad); }), ErrorKind::invalid_argument);
}

TEST(Registry, ListsTheBuiltInsInOrder) {
  const auto& list = builtin_environments();
  const char* expected[] = {"dst-convex",
                            "dst-concave",
                            "dst-mirrored",
                            "ftn-5",
                            "ftn-6",
                            "ftn-7",
                            "four-room",
                            "resource-gathering",
                            "mo-mountaincar",
                            "minecart-deterministic",
                            "mo-mountaincarcontinuous"};
  ASSERT_EQ(list.size(), std::size(expected));
  for (std::size_t i = 0; i < list.size(); ++i) EXPECT_STREQ(list[i].id, expected[i]);
}

TEST(Registry, UnknownIdIsNotFound) {
  EXPECT_EQ(kind_of([] { make_builtin("dst-nope", {}); }), ErrorKind::not_found);
  EXPECT_EQ(canonical_builtin_id("DeepSeaTreasure-v0"), nullptr);  // the docstring's wrong id
}

TEST(Registry, ClonesAreIndependent) {
  auto env = make_builtin("dst-convex", {});
  double obs[2], reward[2];
  env->reset(0, obs);
  env->step(3, obs, reward);
  auto copy = env->clone();
  EXPECT_FALSE(copy->episode_running());
  copy->reset(0, obs);
  EXPECT_EQ(obs[1], 0.0);
  env->step(3, obs, reward);
  EXPECT_EQ(obs[1], 2.0);
}

}  // namespace
// A bad argument anywhere in a batch is refused before any environment steps, naming it.
TEST(EnvironmentBatch, BadArgumentsChangeNoEnvironment) {
  auto a = make_builtin("dst-convex", {});
  auto b = make_builtin("dst-convex", {});
  auto other = make_builtin("ftn-5", {});
  double obs[4], rewards[4];
  std::vector<StepOutcome> outcomes;
  reset_batch({a.get(), b.get()}, 7, obs);
  EXPECT_EQ(a->episode_steps(), 0u);

  const std::int32_t bad_action[2] = {1, 4};
  EXPECT_NE(error_message(ErrorKind::out_of_range,
                          [&] {
                            step_batch({a.get(), b.get()}, bad_action, obs, rewards, outcomes);
                          })
                .find("actions[1] = 4"),
            std::string::npos);
  EXPECT_EQ(a->episode_steps(), 0u) << "envs[0] stepped before envs[1]'s action was checked";
  const std::int32_t good[2] = {1, 1};
  EXPECT_NE(error_message(ErrorKind::invalid_argument,
                          [&] {
                            step_batch({a.get(), a.get()}, good, obs, rewards, outcomes);
                          })
                .find("envs[1] repeats envs[0]"),
            std::string::npos);
  EXPECT_NE(error_message(ErrorKind::invalid_argument,
                          [&] {
                            step_batch({a.get(), other.get()}, good, obs, rewards, outcomes);
                          })
                .find("envs[1] has different dimensions"),
            std::string::npos);
  auto fresh = make_builtin("dst-convex", {});
  EXPECT_NE(error_message(ErrorKind::bad_state,
                          [&] {
                            step_batch({a.get(), fresh.get()}, good, obs, rewards, outcomes);
                          })
                .find("envs[1] has no running episode"),
            std::string::npos);
  EXPECT_EQ(a->episode_steps(), 0u);

  step_batch({a.get(), b.get()}, good, obs, rewards, outcomes);
  ASSERT_EQ(outcomes.size(), 2u);
  EXPECT_EQ(a->episode_steps(), 1u);
  EXPECT_EQ(b->episode_steps(), 1u);
}

}  // namespace mofb::core
