// Minecart (deterministic mines) against its reference data (tests/data/refdata/minecart.json,
// from MO-Gymnasium 1.3.2's minecart.py and mine_config_det.json): the spec, the reset, every
// action step by step against a model built from the JSON (rotation, acceleration, braking,
// mining with the capacity cap, border sliding, leaving and reaching the base, the action
// repeated after the frame that ended the episode), truncation at 1000 steps, and the two fronts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/env/minecart.h"
#include "core/env/registry.h"
#include "core/pareto/dominance.h"
#include "core/util/error.h"
#include "core/util/random.h"
#include "refdata.h"

namespace mofb::core {
namespace {

using test::minecart_refdata;

double constant(const char* name) { return minecart_refdata()[name].get<double>(); }

double clip(double v, double lo, double hi) { return v <= lo ? lo : v >= hi ? hi : v; }

// Minecart.step() and Cart.step(), re-derived from the JSON's derivation alone.
struct MinecartReference {
  double x = 0, y = 0, speed = 0, angle = 0;
  double content[2] = {0, 0};
  bool departed = false, end = false;
  int slides = 0, mined_frames = 0, capped = 0;

  MinecartReference() { angle = constant("start_angle"); }

  void cart_step() {
    if (speed < constant("eps_speed")) return;
    const double pre_x = x, pre_y = y, eps = constant("eps_speed"), rot = constant("rotation");
    const double vx = speed * std::cos(angle * M_PI / 180),
                 vy = speed * std::sin(angle * M_PI / 180);
    const double before = angle;
    if (y != 0 && y != 1 && std::abs(vy) > eps) {
      if (x == 1 && vx > 0) angle += std::copysign(rot, vy);
      if (x == 0 && vx < 0) angle -= std::copysign(rot, vy);
    }
    if (x != 0 && x != 1 && std::abs(vx) > eps) {
      if (y == 1 && vy > 0) angle -= std::copysign(rot, vx);
      if (y == 0 && vy < 0) angle += std::copysign(rot, vx);
    }
    slides += angle != before ? 1 : 0;
    x = clip(x + vx, 0, 1);
    y = clip(y + vy, 0, 1);
    speed = std::sqrt((pre_x - x) * (pre_x - x) + (pre_y - y) * (pre_y - y));
  }

  void mine() {
    if (speed >= constant("eps_speed")) return;
    const nlohmann::json* closest = nullptr;
    double best = 0;
    for (const auto& m : minecart_refdata()["mines"]) {
      const double d = std::hypot(x - m["x"].get<double>(), y - m["y"].get<double>());
      if (closest == nullptr || d < best) {
        closest = &m;
        best = d;
      }
    }
    if (best > constant("mine_radius")) return;
    const double free = constant("capacity") - (content[0] + content[1]);
    double mined[2] = {std::max(0.0, (*closest)["ore"][0].get<double>()),
                       std::max(0.0, (*closest)["ore"][1].get<double>())};
    const double total = mined[0] + mined[1];
    if (total > free) {
      mined[0] *= free / total;
      mined[1] *= free / total;
      ++capped;
    }
    content[0] += mined[0];
    content[1] += mined[1];
    ++mined_frames;
  }

  std::vector<double> step(int a) {
    const int frames = static_cast<int>(constant("frame_skip"));
    std::vector<double> r = {0, 0, constant("fuel_idle") * frames};
    if (a == 3) r[2] += constant("fuel_accelerate") * frames;
    if (a == 0) r[2] += constant("fuel_mine") * frames;
    for (int f = 0; f < frames; ++f) {
      if (a == 1) angle = std::fmod(std::fmod(angle - constant("rotation"), 360) + 360, 360);
      if (a == 2) angle = std::fmod(angle + constant("rotation"), 360);
      if (a == 3) speed = clip(speed + constant("acceleration"), 0, constant("max_speed"));
      if (a == 4) speed = clip(speed - constant("deceleration"), 0, constant("max_speed"));
      if (a == 0) mine();
      if (end) break;
      cart_step();
      if (std::hypot(x, y) < constant("base_radius")) {
        if (departed) {
          end = true;
          r[0] += content[0];
          r[1] += content[1];
          content[0] = content[1] = 0;
        }
      } else {
        departed = true;
      }
    }
    return r;
  }

  std::vector<double> observation() const {
    const double radians = angle * M_PI / 180;
    return {x,
            y,
            speed,
            std::sin(radians),
            std::cos(radians),
            content[0] / constant("capacity"),
            content[1] / constant("capacity")};
  }
};

void expect_near(const std::vector<double>& actual, const std::vector<double>& expected,
                 const char* what, int episode, int t) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    ASSERT_NEAR(actual[i], expected[i], 1e-12)
        << what << "[" << i << "] episode " << episode << " step " << t;
  }
}

TEST(Minecart, SpecFollowsTheSource) {
  const auto env = make_builtin("minecart-deterministic-v0", {});
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.name, "minecart-deterministic");
  EXPECT_EQ(spec.obs_dim, 7u);
  EXPECT_EQ(spec.num_actions, minecart_refdata()["actions"].size());
  EXPECT_EQ(spec.reward_dim, 3u);
  EXPECT_EQ(spec.max_steps, minecart_refdata()["max_episode_steps"].get<std::uint32_t>());
  EXPECT_EQ(spec.objective_names, minecart_refdata()["objectives"].get<std::vector<std::string>>());
  EXPECT_TRUE(env->deterministic());
  EXPECT_TRUE(env->has_reference_front());
  EXPECT_EQ(env->hypervolume_reference(),
            minecart_refdata()["hypervolume_reference"].get<std::vector<double>>());
  ASSERT_EQ(minecart_mines().size(), minecart_refdata()["mines"].size());
  for (std::size_t i = 0; i < minecart_mines().size(); ++i) {
    EXPECT_EQ(minecart_mines()[i].x, minecart_refdata()["mines"][i]["x"].get<double>());
    EXPECT_EQ(minecart_mines()[i].y, minecart_refdata()["mines"][i]["y"].get<double>());
    EXPECT_EQ(minecart_mines()[i].ore[0], minecart_refdata()["mines"][i]["ore"][0].get<double>());
    EXPECT_EQ(minecart_mines()[i].ore[1], minecart_refdata()["mines"][i]["ore"][1].get<double>());
  }
}

TEST(Minecart, ResetIsTheBaseFacingTheDiagonalWhateverTheSeed) {
  const auto env = make_builtin("minecart-deterministic", {});
  std::vector<double> obs(7), reward(3);
  for (std::uint64_t seed : {0ull, 1ull, 123456789ull}) {
    env->reset(seed, obs.data());
    expect_near(obs, MinecartReference().observation(), "obs", 0, 0);
    EXPECT_NEAR(obs[3], std::sqrt(0.5), 1e-15);
    env->step(kAccelerate, obs.data(), reward.data());  // a reset also clears a running episode
  }
}

// Drives straight to the (0.84, 0.84) mine along the start heading, mines until full, turns
// around and comes home: 0.75 of each ore, the capacity split by the mine's equal amounts.
TEST(Minecart, ATripToTheCornerMineBringsHomeAFullCart) {
  const auto env = make_builtin("minecart-deterministic", {});
  std::vector<double> obs(7), reward(3);
  env->reset(0, obs.data());
  MinecartReference model;
  // Accelerate twice, coast 4 steps, brake 0.87 along the diagonal, mine twice (1.6 units per
  // step: the first already fills the cart, the second mines nothing), turn left 4 x 40 degrees
  // to 245 (20 degrees off the way home, 225) and accelerate 3 times: the cart hits the top
  // border (y = 0), slides along it and creeps into the base.
  const std::vector<int> plan = {kAccelerate, kAccelerate, kNone,       kNone,      kNone, kNone,
                                 kBrake,      kMine,       kMine,       kLeft,      kLeft, kLeft,
                                 kLeft,       kAccelerate, kAccelerate, kAccelerate};
  double ore[2] = {0, 0};
  bool ended = false;
  for (int t = 1; t <= 1000 && !ended; ++t) {
    const int action = t <= static_cast<int>(plan.size()) ? plan[t - 1] : kNone;
    const StepOutcome outcome = env->step(action, obs.data(), reward.data());
    const std::vector<double> expected = model.step(action);
    expect_near(reward, expected, "reward", 0, t);
    expect_near(obs, model.observation(), "obs", 0, t);
    ore[0] += reward[0];
    ore[1] += reward[1];
    ended = outcome.terminated;
    ASSERT_EQ(ended, model.end);
  }
  EXPECT_TRUE(ended);
  EXPECT_EQ(env->episode_steps(), 31u);
  EXPECT_GT(model.capped, 0);
  EXPECT_GT(model.slides, 0);
  EXPECT_NEAR(ore[0], 0.75, 1e-12);
  EXPECT_NEAR(ore[1], 0.75, 1e-12);
}

// Random episodes of three kinds (uniform actions; drive, stop and mine at random moments; turn,
// brake and mine in the base without ever accelerating, until the step limit), every step
// compared with the model.
TEST(Minecart, RandomEpisodesMatchTheSourceStepByStep) {
  const auto env = make_builtin("minecart-deterministic", {});
  RandomStream random(11, 0);
  std::vector<double> obs(7), reward(3);
  int homecomings = 0, with_ore = 0, truncations = 0, slides = 0, mined_frames = 0, capped = 0;
  for (int episode = 0; episode < 240; ++episode) {
    env->reset(episode, obs.data());
    MinecartReference model;
    const int kind = episode % 3;
    for (int t = 1;; ++t) {
      int action = static_cast<int>(random.below(6));
      if (kind == 1) {  // mostly drive, sometimes brake and mine a few steps
        const double u = random.uniform();
        action = u < 0.5    ? kNone
                 : u < 0.7  ? kAccelerate
                 : u < 0.8  ? kLeft
                 : u < 0.9  ? kRight
                 : u < 0.95 ? kBrake
                            : kMine;
        if (model.speed < 0.001 && model.departed && random.uniform() < 0.7) action = kMine;
      } else if (kind == 2 && action == kAccelerate) {
        action = kNone;  // never leaves the base: truncated at the step limit
      }
      const StepOutcome outcome = env->step(action, obs.data(), reward.data());
      const std::vector<double> expected = model.step(action);
      expect_near(reward, expected, "reward", episode, t);
      expect_near(obs, model.observation(), "obs", episode, t);
      ASSERT_EQ(outcome.terminated, model.end) << "episode " << episode << " step " << t;
      ASSERT_EQ(outcome.truncated, t == 1000 && !model.end);
      if (outcome.terminated || outcome.truncated) {
        homecomings += outcome.terminated ? 1 : 0;
        with_ore += expected[0] + expected[1] > 0 ? 1 : 0;
        truncations += outcome.truncated ? 1 : 0;
        break;
      }
    }
    slides += model.slides;
    mined_frames += model.mined_frames;
    capped += model.capped;
  }
  EXPECT_GT(homecomings, 20);
  EXPECT_GT(with_ore, 0);
  EXPECT_GE(truncations, 80);
  EXPECT_GT(slides, 100);
  EXPECT_GT(mined_frames, 10);
  EXPECT_GT(capped, 0);
}

TEST(Minecart, ScaledObservationsMapSineAndCosineOntoTheUnitInterval) {
  BuiltinOptions options;
  options.obs_mode = ObsMode::scaled;
  const auto env = make_builtin("minecart-deterministic", options);
  std::vector<double> obs(7);
  env->reset(0, obs.data());
  EXPECT_NEAR(obs[3], (std::sqrt(0.5) + 1) / 2, 1e-15);
  EXPECT_EQ(env->spec().obs_low, std::vector<double>(7, 0.0));
  EXPECT_EQ(env->spec().obs_high, std::vector<double>(7, 1.0));
}

bool contains(const PointSet& front, const std::vector<double>& point, double tolerance) {
  for (std::size_t i = 0; i < front.size(); ++i) {
    bool same = true;
    for (std::size_t k = 0; k < 3; ++k)
      same = same && std::abs(front.point(i)[k] - point[k]) <= tolerance;
    if (same) return true;
  }
  return false;
}

// The source's pareto_front, checked on values derived by hand at gamma = 1 and 0.98.
TEST(Minecart, SourceFrontHasTheHandDerivedPoints) {
  const PointSet undiscounted = minecart_source_front(1.0);
  EXPECT_EQ(nondominated(undiscounted).size(), undiscounted.size());
  // The empty trip: accelerate, coast, 4 left turns, coast, coast: 0.12 + 7 * 0.02 of fuel.
  EXPECT_TRUE(contains(undiscounted, {0.0, 0.0, -0.26}, 1e-12));
  // Mines that fill the cart: 1.5 of ore 1 (first mine), of ore 2 (last), 0.75 each (corner).
  bool full_first = false, full_last = false, split = false;
  for (std::size_t i = 0; i < undiscounted.size(); ++i) {
    const double* p = undiscounted.point(i);
    full_first = full_first || (std::abs(p[0] - 1.5) < 1e-12 && p[1] == 0.0);
    full_last = full_last || (p[0] == 0.0 && std::abs(p[1] - 1.5) < 1e-12);
    split = split || (std::abs(p[0] - 0.75) < 1e-12 && std::abs(p[1] - 0.75) < 1e-12);
    EXPECT_LE(p[0] + p[1], 1.5 + 1e-12);
    EXPECT_LT(p[2], 0.0);
  }
  EXPECT_TRUE(full_first && full_last && split);
  // Discounted: 0.12 + 0.02 * (0.98 + ... + 0.98^7).
  double coast = 0.0;
  for (int t = 1; t <= 7; ++t) coast += std::pow(0.98, t);
  EXPECT_TRUE(contains(minecart_source_front(0.98), {0.0, 0.0, -0.12 - 0.02 * coast}, 1e-12));
  EXPECT_THROW(minecart_source_front(0.0), Error);
}

// The search runs real action sequences: it finds points the source's model misses (MO-Gymnasium
// issue #78) and, being returns of policies, it cannot exceed the capacity.
TEST(Minecart, SearchedFrontHoldsPointsTheSourceFrontMisses) {
  const PointSet source = minecart_source_front(0.98);
  // A 60-step limit keeps the test fast: the front at 0.98 has no point of longer episodes.
  const PointSet searched = minecart_searched_front(0.98, 60);
  ASSERT_GT(searched.size(), 10u);
  int beyond_source = 0;
  for (std::size_t j = 0; j < searched.size(); ++j) {
    const double* p = searched.point(j);
    EXPECT_LE(p[0] + p[1], 1.5 + 1e-12);
    EXPECT_LT(p[2], 0.0);
    bool dominated = false;
    for (std::size_t i = 0; i < source.size(); ++i)
      dominated = dominated || dominates(source.point(i), p, 3);
    beyond_source += dominated ? 0 : 1;
  }
  EXPECT_GT(beyond_source, 0);
  EXPECT_EQ(minecart_searched_front(0.98, 60).values, searched.values);  // deterministic
}

}  // namespace
}  // namespace mofb::core
