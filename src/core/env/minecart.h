// Minecart, deterministic mines (MO-Gymnasium 1.3.2's minecart-deterministic-v0; Abels et al.,
// "Dynamic Weights in Multi-Objective Deep Reinforcement Learning", ICML 2019; see
// docs/environments.md).
//
// A cart starts at the base in the corner (0, 0) of the unit square, facing 45 degrees, and
// drives to five mines, fills up to 1.5 units of two ores and returns. Actions: 0 mine, 1 left,
// 2 right, 3 accelerate, 4 brake, 5 none; each is repeated for 4 frames (rotations of 10
// degrees, accelerations of 0.0075 per frame; brake stops the cart). Mining works when the cart
// stands still within 0.14 of the nearest mine and adds that mine's ore amounts per frame,
// scaled down to the free capacity. The cart slides along the borders, turning by 10 degrees
// per frame. Coming back within 0.15 of the base after leaving it terminates the episode with
// reward [ore 1, ore 2] = the content. Every step also costs fuel: -0.02, -0.12 when
// accelerating, -0.22 when mining. Observation [x, y, speed, sin(angle), cos(angle),
// content 1 / 1.5, content 2 / 1.5]. Reset ignores the seed. Registered with a 1000-step limit.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/env/environment.h"

namespace mofb::core {

struct MinecartMine {
  double x = 0.0, y = 0.0;
  std::array<double, 2> ore{};  // amount of each ore per mining frame
};

// The five mines of MO-Gymnasium's mine_config_det.json.
const std::vector<MinecartMine>& minecart_mines();

// The action numbers of the source.
enum MinecartAction : int {
  kMine = 0,
  kLeft = 1,
  kRight = 2,
  kAccelerate = 3,
  kBrake = 4,
  kNone = 5
};

// The cart and the episode flags: Minecart.step() without the Environment protocol, copyable so
// that the front search can branch from a prefix of actions.
struct MinecartCart {
  double x = 0.0, y = 0.0, speed = 0.0, angle = 45.0;
  std::array<double, 2> content{};
  bool departed = false, ended = false;

  // One step (4 frames) of `action`; reward receives [ore 1, ore 2, fuel].
  void step(int action, double* reward);

 private:
  void move_one_frame();  // Cart.step
  void mine_one_frame();  // Minecart.mine
};

class Minecart final : public Environment {
 public:
  static constexpr int kFrameSkip = 4;
  static constexpr double kRotation = 10.0;  // degrees per frame
  static constexpr double kAcceleration = 0.0075, kMaxSpeed = 1.0, kStillSpeed = 0.001;
  static constexpr double kMineRadius = 0.14, kBaseRadius = 0.15, kCapacity = 1.5;
  static constexpr double kFuelIdle = -0.005, kFuelAccelerate = -0.025, kFuelMine = -0.05;
  static constexpr std::uint32_t kRegisteredMaxSteps = 1000;

  explicit Minecart(const BuiltinOptions& options);

  std::unique_ptr<Environment> clone() const override;
  bool deterministic() const override { return true; }
  bool has_reference_front() const override { return true; }
  // MO-Gymnasium's approximate front (minecart_source_front), as the source ships it.
  PointSet reference_front(double gamma) const override;
  // morl-baselines' point for minecart.
  std::vector<double> hypervolume_reference() const override { return {-1.0, -1.0, -200.0}; }

  const MinecartCart& cart() const { return cart_; }

 protected:
  void do_reset(std::uint64_t seed, double* obs) override;
  StepOutcome do_step(int action, double* obs, double* reward) override;

 private:
  void write_observation(double* obs) const;

  BuiltinOptions options_;
  MinecartCart cart_;
};

// MO-Gymnasium's Minecart.pareto_front(gamma, symmetric=True) for 4-frame incremental steps,
// transcribed: per mine, open-loop patterns (turn left to face it, accelerate/coast until a
// distance model says it is reached, brake, turn, mine 1..ceil(1.5 / ore per step) times, the
// same pattern back) whose returns come from a closed-form model, not from the dynamics. The
// source's own caveat applies: an approximation (its points need not be achievable, and better
// ones exist: MO-Gymnasium issue #78).
PointSet minecart_source_front(double gamma);

// The non-dominated returns, at gamma, of a family of open-loop action sequences actually run
// in the port, each continued with "none" until the episode ends or reaches `horizon` steps:
// out: turn (0-3 steps either way), accelerate 1-10 times, coast 0-25 steps with an optional
// one-step heading correction, brake where a mine is in reach; mine 1-3 times; back: turn (3-5
// steps either way), accelerate, an optional correction, coast home. Stops in the same
// 0.05-wide square that are both later and costlier than another are pruned. Only episodes
// that return to the base count. Every point is the return of a policy: a lower bound on the
// true front.
PointSet minecart_searched_front(double gamma, std::uint32_t horizon);

}  // namespace mofb::core
