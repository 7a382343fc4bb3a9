// Multi-objective Mountain Car against its reference data (tests/data/refdata/
// mountain_car.json, from MO-Gymnasium 1.3.2 and Gymnasium's MountainCarEnv): the spec, resets,
// every action's physics and rewards step by step against a model built from the JSON, the left
// wall, the speed limit, termination at the goal and truncation at 200 steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/env/mountain_car.h"
#include "core/env/registry.h"
#include "core/util/random.h"
#include "refdata.h"

namespace mofb::core {
namespace {

using test::mountain_car_refdata;

// MOMountainCar.step(), re-derived from the JSON alone.
struct MountainCarReference {
  double position = 0.0, velocity = 0.0;

  double constant(const char* name) const { return mountain_car_refdata()[name].get<double>(); }

  std::vector<double> step(int action, bool& terminated) {
    velocity += (action - 1) * constant("force") + std::cos(3 * position) * (-constant("gravity"));
    velocity = std::min(std::max(velocity, -constant("max_speed")), constant("max_speed"));
    position += velocity;
    position = std::min(std::max(position, constant("min_position")), constant("max_position"));
    if (position == constant("min_position") && velocity < 0) velocity = 0;
    terminated = position >= constant("goal_position") && velocity >= constant("goal_velocity");
    return {terminated ? 0.0 : -1.0, action == 0 ? -1.0 : 0.0, action == 2 ? -1.0 : 0.0};
  }
};

TEST(MountainCar, SpecFollowsTheSource) {
  const auto env = make_builtin("mo-mountaincar-v0", {});
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "mo-mountaincar");
  EXPECT_EQ(spec.obs_dim, 2u);
  EXPECT_EQ(spec.num_actions, 3u);
  EXPECT_EQ(spec.reward_dim, 3u);
  EXPECT_EQ(spec.max_steps, mountain_car_refdata()["max_episode_steps"].get<std::uint32_t>());
  EXPECT_EQ(spec.objective_names,
            mountain_car_refdata()["objectives"].get<std::vector<std::string>>());
  EXPECT_EQ(spec.obs_low, (std::vector<double>{-1.2, -0.07}));
  EXPECT_EQ(spec.obs_high, (std::vector<double>{0.6, 0.07}));
  EXPECT_FALSE(env->deterministic());
  EXPECT_FALSE(env->has_reference_front());
}

TEST(MountainCar, ResetsDrawTheStartFromTheSeed) {
  const auto env = make_builtin("mo-mountaincar", {});
  std::vector<double> obs(2), again(2);
  double low = 1.0, high = -1.0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    env->reset(seed, obs.data());
    EXPECT_GE(obs[0], -0.6);
    EXPECT_LT(obs[0], -0.4);
    EXPECT_EQ(obs[1], 0.0);
    low = std::min(low, obs[0]);
    high = std::max(high, obs[0]);
    env->reset(seed, again.data());
    EXPECT_EQ(obs, again);  // the same seed, the same start
  }
  EXPECT_LT(low, -0.59);  // the whole interval is used
  EXPECT_GT(high, -0.41);
}

// 300 episodes of random actions (biased forward half the time so that some reach the goal),
// every step compared with the model.
TEST(MountainCar, RandomEpisodesMatchTheSourceStepByStep) {
  const auto env = make_builtin("mo-mountaincar", {});
  RandomStream actions(7, 0);
  std::vector<double> obs(2), reward(3);
  int goals = 0, truncations = 0, wall_stops = 0;
  for (int episode = 0; episode < 300; ++episode) {
    env->reset(episode, obs.data());
    MountainCarReference model{obs[0], obs[1]};
    // A bang-bang policy that follows the velocity's sign reaches the goal; random actions
    // mostly do not; mixing both covers every branch.
    const bool swing = episode % 2 == 0;
    for (int t = 1;; ++t) {
      const int action = swing && actions.uniform() < 0.9 ? (model.velocity >= 0 ? 2 : 0)
                                                          : static_cast<int>(actions.below(3));
      const StepOutcome outcome = env->step(action, obs.data(), reward.data());
      bool terminated = false;
      const std::vector<double> expected = model.step(action, terminated);
      ASSERT_EQ(reward, expected) << "episode " << episode << " step " << t;
      ASSERT_EQ(obs[0], model.position) << "episode " << episode << " step " << t;
      ASSERT_EQ(obs[1], model.velocity) << "episode " << episode << " step " << t;
      ASSERT_EQ(outcome.terminated, terminated);
      ASSERT_EQ(outcome.truncated, t == 200);
      wall_stops += model.position == -1.2 ? 1 : 0;
      if (outcome.terminated || outcome.truncated) {
        goals += outcome.terminated ? 1 : 0;
        truncations += outcome.truncated && !outcome.terminated ? 1 : 0;
        break;
      }
    }
  }
  EXPECT_GT(goals, 50);
  EXPECT_GT(truncations, 50);
  EXPECT_GT(wall_stops, 0);
}

TEST(MountainCar, ScaledObservationsMapTheBoxToTheUnitSquare) {
  BuiltinOptions options;
  options.obs_mode = ObsMode::scaled;
  const auto env = make_builtin("mo-mountaincar", options);
  const auto raw = make_builtin("mo-mountaincar", {});
  std::vector<double> obs(2), raw_obs(2), reward(3);
  env->reset(3, obs.data());
  raw->reset(3, raw_obs.data());
  EXPECT_DOUBLE_EQ(obs[0], (raw_obs[0] + 1.2) / 1.8);
  EXPECT_DOUBLE_EQ(obs[1], 0.5);
  EXPECT_EQ(env->spec().obs_high, (std::vector<double>{1.0, 1.0}));
}

}  // namespace
}  // namespace mofb::core
