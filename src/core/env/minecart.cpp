#include "core/env/minecart.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "core/env/reference_front.h"
#include "core/pareto/dominance.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

constexpr double kPi = 3.14159265358979323846;  // math.pi

// The source's clip(): lo when val <= lo, hi when val >= hi.
double clip(double value, double low, double high) {
  return value <= low ? low : value >= high ? high : value;
}

// Python's float modulo (the result takes the sign of the divisor), as Cart.rotate uses it.
double python_mod(double value, double divisor) {
  double result = std::fmod(value, divisor);
  if (result != 0.0) {
    if ((divisor < 0.0) != (result < 0.0)) result += divisor;
  } else {
    result = std::copysign(0.0, divisor);
  }
  return result;
}

double magnitude(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

EnvSpec minecart_spec(const BuiltinOptions& options) {
  EnvSpec spec;
  spec.name = "minecart-deterministic";
  spec.obs_dim = 7;
  spec.num_actions = 6;
  spec.reward_dim = 3;
  spec.max_steps = options.max_steps != 0 ? options.max_steps : Minecart::kRegisteredMaxSteps;
  spec.objective_names = {"ore_1", "ore_2", "fuel"};
  spec.obs_low = {0.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0};
  spec.obs_high = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  if (options.obs_mode == ObsMode::scaled) spec.obs_low = std::vector<double>(7, 0.0);
  constexpr double kFrames = Minecart::kFrameSkip;
  spec.reward_low = {0.0, 0.0, (Minecart::kFuelIdle + Minecart::kFuelMine) * kFrames};
  spec.reward_high = {Minecart::kCapacity, Minecart::kCapacity, Minecart::kFuelIdle * kFrames};
  return spec;
}

}  // namespace

const std::vector<MinecartMine>& minecart_mines() {
  static const std::vector<MinecartMine> mines = {
      {0.16, 0.84, {0.2, 0.0}}, {0.5, 0.84, {0.15, 0.1}}, {0.84, 0.84, {0.2, 0.2}},
      {0.84, 0.5, {0.1, 0.15}}, {0.84, 0.16, {0.0, 0.2}},
  };
  return mines;
}

void MinecartCart::move_one_frame() {
  if (speed < Minecart::kStillSpeed) return;
  const double pre_x = x, pre_y = y;
  const double x_velocity = speed * std::cos(angle * kPi / 180);
  const double y_velocity = speed * std::sin(angle * kPi / 180);
  const double eps = Minecart::kStillSpeed;
  // Sliding along a border turns the cart (the velocities above are those before the turn).
  if (y != 0 && y != 1 && (y_velocity > 0 + eps || y_velocity < 0 - eps)) {
    if (x == 1 && x_velocity > 0) angle += std::copysign(Minecart::kRotation, y_velocity);
    if (x == 0 && x_velocity < 0) angle -= std::copysign(Minecart::kRotation, y_velocity);
  }
  if (x != 0 && x != 1 && (x_velocity > 0 + eps || x_velocity < 0 - eps)) {
    if (y == 1 && y_velocity > 0) angle -= std::copysign(Minecart::kRotation, x_velocity);
    if (y == 0 && y_velocity < 0) angle += std::copysign(Minecart::kRotation, x_velocity);
  }
  x = clip(pre_x + x_velocity, 0.0, 1.0);
  y = clip(pre_y + y_velocity, 0.0, 1.0);
  speed = magnitude(pre_x - x, pre_y - y);
}

void MinecartCart::mine_one_frame() {
  if (speed >= Minecart::kStillSpeed) return;
  const MinecartMine* closest = nullptr;
  double closest_distance = 0.0;
  for (const MinecartMine& mine : minecart_mines()) {  // the first of equally close mines
    const double distance = magnitude(x - mine.x, y - mine.y);
    if (closest == nullptr || distance < closest_distance) {
      closest = &mine;
      closest_distance = distance;
    }
  }
  if (closest_distance > Minecart::kMineRadius) return;
  const double free = Minecart::kCapacity - (content[0] + content[1]);
  std::array<double, 2> mined = {std::max(0.0, closest->ore[0]), std::max(0.0, closest->ore[1])};
  const double total = mined[0] + mined[1];
  if (total > free) {
    const double scale = free / total;
    mined = {mined[0] * scale, mined[1] * scale};
  }
  content[0] += mined[0];
  content[1] += mined[1];
}

void MinecartCart::step(int action, double* reward) {
  reward[0] = 0.0;
  reward[1] = 0.0;
  reward[2] = Minecart::kFuelIdle * Minecart::kFrameSkip;
  if (action == kAccelerate) reward[2] += Minecart::kFuelAccelerate * Minecart::kFrameSkip;
  if (action == kMine) reward[2] += Minecart::kFuelMine * Minecart::kFrameSkip;
  for (int frame = 0; frame < Minecart::kFrameSkip; ++frame) {
    switch (action) {
      case kLeft:
        angle = python_mod(angle - Minecart::kRotation, 360.0);
        break;
      case kRight:
        angle = python_mod(angle + Minecart::kRotation, 360.0);
        break;
      case kAccelerate:
        speed = clip(speed + Minecart::kAcceleration, 0.0, Minecart::kMaxSpeed);
        break;
      case kBrake:
        speed = clip(speed - 1.0, 0.0, Minecart::kMaxSpeed);
        break;
      case kMine:
        mine_one_frame();
        break;
      default:
        break;
    }
    // The source applies the action once more in the frame after the one that ended the
    // episode, then stops.
    if (ended) break;
    move_one_frame();
    if (magnitude(x, y) < Minecart::kBaseRadius) {
      if (departed) {
        ended = true;
        reward[0] += content[0];
        reward[1] += content[1];
        content = {0.0, 0.0};
      }
    } else {
      departed = true;
    }
  }
}

Minecart::Minecart(const BuiltinOptions& options)
    : Environment(minecart_spec(options)), options_(options) {}

std::unique_ptr<Environment> Minecart::clone() const {
  return std::make_unique<Minecart>(options_);
}

void Minecart::write_observation(double* obs) const {
  const double radians = cart_.angle * (kPi / 180.0);  // math.radians
  const double sine = std::sin(radians), cosine = std::cos(radians);
  const bool scaled = options_.obs_mode == ObsMode::scaled;
  obs[0] = cart_.x;
  obs[1] = cart_.y;
  obs[2] = cart_.speed;
  obs[3] = scaled ? (sine + 1.0) / 2.0 : sine;
  obs[4] = scaled ? (cosine + 1.0) / 2.0 : cosine;
  obs[5] = cart_.content[0] / kCapacity;
  obs[6] = cart_.content[1] / kCapacity;
}

void Minecart::do_reset(std::uint64_t /*seed: the mines are fixed and reset is deterministic*/,
                        double* obs) {
  cart_ = MinecartCart{};
  write_observation(obs);
}

StepOutcome Minecart::do_step(int action, double* obs, double* reward) {
  cart_.step(action, reward);
  write_observation(obs);
  StepOutcome outcome;
  outcome.terminated = cart_.ended;
  return outcome;
}

PointSet Minecart::reference_front(double gamma) const { return minecart_source_front(gamma); }

// --- MO-Gymnasium's pareto_front(gamma, symmetric=True), transcribed -------------------------

namespace {

// The source's compute_angle(p0, home, [1, 1]) in degrees: the signed angle from the mine's
// direction to the start heading.
double angle_to_start_heading(double x, double y) {
  const double det = x * 1.0 - y * 1.0, dot = x * 1.0 + y * 1.0;
  return std::atan2(det, dot) * 180.0 / kPi;
}

// Every accelerate/coast pattern that starts with one acceleration and ends as soon as the
// source's distance model says `distance` is covered.
std::vector<std::vector<int>> approach_patterns(double distance) {
  constexpr double kFrames = Minecart::kFrameSkip, kAcc = Minecart::kAcceleration;
  struct Partial {
    double speed, distance;
    std::vector<int> actions;
  };
  std::vector<Partial> stack = {
      {kAcc * kFrames, distance - kFrames * (kFrames + 1) / 2 * kAcc, {kAccelerate}}};
  std::vector<std::vector<int>> patterns;
  while (!stack.empty()) {
    Partial partial = std::move(stack.back());
    stack.pop_back();
    const double new_speed = partial.speed + kAcc * kFrames;
    const double n = new_speed / kAcc;  // accelerations so far
    const double movement = n * (n + 1) / 2 * kAcc - (n - kFrames) * ((n - kFrames) + 1) / 2 * kAcc;
    std::vector<int> accelerated = partial.actions;
    accelerated.push_back(kAccelerate);
    const double after_acceleration = partial.distance - movement;
    if (after_acceleration <= 0) {
      patterns.push_back(std::move(accelerated));
    } else {
      stack.push_back({new_speed, after_acceleration, std::move(accelerated)});
    }
    std::vector<int> coasted = std::move(partial.actions);
    coasted.push_back(kNone);
    const double after_coasting = partial.distance - partial.speed * kFrames;
    if (after_coasting <= 0) {
      patterns.push_back(std::move(coasted));
    } else {
      stack.push_back({partial.speed, after_coasting, std::move(coasted)});
    }
  }
  return patterns;
}

// The returns of every trip to `mine` (per_step_fuel: the fuel of each action over a frame skip):
// turn towards it, approach by each pattern, mine each amount up to a full cart (or turn round
// at once at the empty "mine"), and come back by the same pattern.
void add_mine_returns(const MinecartMine& mine, double gamma, const double (&fuel)[6],
                      int half_turn, PointSet& returns) {
  constexpr int kFrames = Minecart::kFrameSkip;
  const double distance =
      magnitude(mine.x, mine.y) - Minecart::kMineRadius - Minecart::kBaseRadius / 2;
  const double angle = angle_to_start_heading(mine.x, mine.y);
  const int rotations =
      static_cast<int>(std::ceil(std::abs(angle) / (Minecart::kRotation * kFrames)));
  const std::vector<std::vector<int>> patterns = approach_patterns(distance);
  const std::array<double, 2> per_step = {mine.ore[0] * kFrames, mine.ore[1] * kFrames};
  const double per_step_total = per_step[0] + per_step[1];
  const int max_mining =
      per_step_total == 0 ? 0 : static_cast<int>(std::ceil(Minecart::kCapacity / per_step_total));

  auto add = [&](const std::vector<int>& actions, int mining) {
    double point[3] = {0.0, 0.0, 0.0};
    for (std::size_t t = 0; t < actions.size(); ++t)
      point[2] += std::pow(gamma, static_cast<double>(t)) * fuel[actions[t]];
    const double scale =
        mining * 1.0 / std::max(1.0, per_step_total * mining / Minecart::kCapacity);
    const double last = std::pow(gamma, static_cast<double>(actions.size() - 1));
    point[0] = last * per_step[0] * scale;
    point[1] = last * per_step[1] * scale;
    returns.push_back(point);
  };
  for (const std::vector<int>& pattern : patterns) {
    std::vector<int> actions(rotations, kLeft);
    actions.insert(actions.end(), pattern.begin(), pattern.end());
    if (max_mining == 0) {
      actions.insert(actions.end(), half_turn, kLeft);
      actions.push_back(kNone);
      actions.insert(actions.end(), pattern.begin() + 1, pattern.end());
      add(actions, 0);
      continue;
    }
    actions.push_back(kBrake);
    actions.insert(actions.end(), half_turn, kLeft);
    for (int mining = 1; mining <= max_mining; ++mining) {
      std::vector<int> full = actions;
      full.insert(full.end(), mining, kMine);
      full.insert(full.end(), pattern.begin(), pattern.end());
      add(full, mining);
    }
  }
}

}  // namespace

PointSet minecart_source_front(double gamma) {
  check_discount(gamma);
  constexpr int kFrames = Minecart::kFrameSkip;
  const double fuel[6] = {(Minecart::kFuelMine + Minecart::kFuelIdle) * kFrames,
                          Minecart::kFuelIdle * kFrames,
                          Minecart::kFuelIdle * kFrames,
                          (Minecart::kFuelIdle + Minecart::kFuelAccelerate) * kFrames,
                          Minecart::kFuelIdle * kFrames,
                          Minecart::kFuelIdle * kFrames};
  std::vector<MinecartMine> mines = minecart_mines();
  // An empty "mine" just outside the base: leaving and coming straight back.
  const double corner = std::sqrt(Minecart::kBaseRadius * Minecart::kBaseRadius / 2);
  mines.push_back({corner, corner, {0.0, 0.0}});
  const int half_turn =
      180 / (static_cast<int>(Minecart::kRotation) * kFrames);  // 4 steps: 160 degrees

  PointSet returns(3);
  for (const MinecartMine& mine : mines) add_mine_returns(mine, gamma, fuel, half_turn, returns);
  return nondominated_sorted(returns);
}

// --- Open-loop sequences run in the port -----------------------------------------------------

namespace {

struct Branch {
  MinecartCart cart;
  std::uint32_t steps = 0;
  double discount = 1.0;  // gamma^steps
  double value[3] = {0.0, 0.0, 0.0};
};

// Steps `branch` with `action`; false once the episode is over or out of steps.
bool advance(Branch& branch, int action, double gamma, std::uint32_t horizon) {
  if (branch.cart.ended || branch.steps >= horizon) return false;
  double reward[3];
  branch.cart.step(action, reward);
  for (int i = 0; i < 3; ++i) branch.value[i] += branch.discount * reward[i];
  branch.discount *= gamma;
  ++branch.steps;
  return true;
}

bool repeat(Branch& branch, int action, int times, double gamma, std::uint32_t horizon) {
  for (int i = 0; i < times; ++i) {
    if (!advance(branch, action, gamma, horizon)) return false;
  }
  return true;
}

// Coasts until the episode ends or runs out of steps; true if the cart came home.
bool coast_home(Branch& branch, double gamma, std::uint32_t horizon) {
  while (advance(branch, kNone, gamma, horizon)) {
  }
  return branch.cart.ended;
}

// True if the cart stands still within reach of a mine (mining would fill it).
bool at_a_mine(const MinecartCart& cart) {
  if (cart.speed >= Minecart::kStillSpeed) return false;
  for (const MinecartMine& mine : minecart_mines()) {
    if (magnitude(cart.x - mine.x, cart.y - mine.y) <= Minecart::kMineRadius) return true;
  }
  return false;
}

// One leg: turn (min_turn..max_turn steps either way), accelerate, coast, optionally correct the
// heading by one step and coast on. Calls `arrive` with the branch after each coasting step
// when `stop_anywhere` (outbound legs end with a brake there), else only where coasting
// starts: a return leg coasts home by itself.
template <typename Arrive>
void drive_legs(const Branch& start, int min_turn, int max_turn, int max_coast, bool stop_anywhere,
                double gamma, std::uint32_t horizon, Arrive&& arrive) {
  constexpr int kMaxAccelerations = 10;
  for (int turn = -max_turn; turn <= max_turn; ++turn) {
    if (std::abs(turn) < min_turn) continue;
    Branch turned = start;
    if (!repeat(turned, turn < 0 ? kLeft : kRight, std::abs(turn), gamma, horizon)) continue;
    for (int accelerations = 1; accelerations <= kMaxAccelerations; ++accelerations) {
      Branch launched = turned;
      if (!repeat(launched, kAccelerate, accelerations, gamma, horizon)) {
        arrive(launched);
        break;
      }
      for (int coast = 0; coast <= max_coast; ++coast) {
        Branch coasting = launched;
        if (!repeat(coasting, kNone, coast, gamma, horizon)) {
          arrive(coasting);
          break;
        }
        if (stop_anywhere || coast == 0) arrive(coasting);
        for (const int correction : {kLeft, kRight}) {
          Branch corrected = coasting;
          if (!advance(corrected, correction, gamma, horizon)) break;
          arrive(corrected);
          for (int more = 1; stop_anywhere && more <= max_coast; ++more) {
            if (!advance(corrected, kNone, gamma, horizon)) break;
            arrive(corrected);
          }
        }
      }
    }
  }
}

constexpr int kMaxCoast = 25, kMaxMining = 3;

// Outbound legs that end standing at a mine. Of the stops with the same step count in the
// same 0.05-wide square, the one with the best fuel value stands for all (the return legs
// from nearby stops differ little), which keeps the search to seconds.
std::vector<Branch> mine_stops(double gamma, std::uint32_t horizon) {
  std::vector<Branch> stops;
  std::map<std::array<long, 3>, std::size_t> seen;
  drive_legs(Branch{}, 0, 3, kMaxCoast, true, gamma, horizon, [&](const Branch& moving) {
    Branch stopped = moving;
    if (!advance(stopped, kBrake, gamma, horizon) || !at_a_mine(stopped.cart)) return;
    const std::array<long, 3> key = {std::lround(stopped.cart.x * 20),
                                     std::lround(stopped.cart.y * 20),
                                     static_cast<long>(stopped.steps)};
    auto [it, inserted] = seen.emplace(key, stops.size());
    if (inserted) {
      stops.push_back(stopped);
    } else if (stopped.value[2] > stops[it->second].value[2]) {
      stops[it->second] = stopped;
    }
  });
  // A stop that is later and costs more fuel than another in its square is dominated there.
  std::sort(stops.begin(), stops.end(),
            [](const Branch& a, const Branch& b) { return a.steps < b.steps; });
  std::map<std::array<long, 2>, double> best_fuel;
  std::vector<Branch> kept;
  for (const Branch& stop : stops) {
    const std::array<long, 2> square = {std::lround(stop.cart.x * 20),
                                        std::lround(stop.cart.y * 20)};
    auto [it, inserted] = best_fuel.emplace(square, stop.value[2]);
    if (!inserted && stop.value[2] <= it->second) continue;
    it->second = stop.value[2];
    kept.push_back(stop);
  }
  return kept;
}

// The empty trip: leave the base and come straight back.
void add_empty_trips(double gamma, std::uint32_t horizon, PointSet& returns) {
  drive_legs(Branch{}, 0, 0, 2, true, gamma, horizon, [&](const Branch& moving) {
    Branch back = moving;
    if (!advance(back, kBrake, gamma, horizon)) return;
    drive_legs(back, 4, 5, 2, false, gamma, horizon, [&](Branch returning) {
      if (coast_home(returning, gamma, horizon)) returns.push_back(returning.value);
    });
  });
}

// The trips that mine at `stop`. Mining leaves the cart where it stands, so the ways home are
// those of the stop itself: simulated once from the empty stop, as (steps, fuel value
// discounted from their start), and combined with each amount mined.
void add_mining_trips(const Branch& stop, double gamma, std::uint32_t horizon, PointSet& returns) {
  Branch start;
  start.cart = stop.cart;
  std::vector<std::pair<std::uint32_t, double>> ways_home;
  drive_legs(start, 3, 5, kMaxCoast, false, gamma, horizon, [&](Branch returning) {
    if (coast_home(returning, gamma, horizon))
      ways_home.emplace_back(returning.steps, returning.value[2]);
  });
  for (int mining = 1; mining <= kMaxMining; ++mining) {
    Branch loaded = stop;
    if (!repeat(loaded, kMine, mining, gamma, horizon)) break;
    for (const auto& [steps, fuel] : ways_home) {
      if (loaded.steps + steps > horizon) continue;
      const double arrival = loaded.discount * std::pow(gamma, static_cast<double>(steps - 1));
      const double point[3] = {loaded.value[0] + arrival * loaded.cart.content[0],
                               loaded.value[1] + arrival * loaded.cart.content[1],
                               loaded.value[2] + loaded.discount * fuel};
      returns.push_back(point);
    }
    if (loaded.cart.content[0] + loaded.cart.content[1] >= Minecart::kCapacity) break;
  }
}

}  // namespace

PointSet minecart_searched_front(double gamma, std::uint32_t horizon) {
  check_discount(gamma);
  require(horizon >= 1, ErrorKind::invalid_argument, "horizon must be >= 1");
  PointSet returns(3);
  const std::vector<Branch> stops = mine_stops(gamma, horizon);
  add_empty_trips(gamma, horizon, returns);
  for (const Branch& stop : stops) add_mining_trips(stop, gamma, horizon, returns);
  return nondominated_sorted(returns);
}

}  // namespace mofb::core
