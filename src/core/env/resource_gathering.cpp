#include "core/env/resource_gathering.h"

#include <algorithm>

#include "core/env/reference_front.h"
#include "core/pareto/dominance.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

enum class Cell { empty, gold, gem, enemy, home };

// The map of MO-Gymnasium's ResourceGathering.
Cell cell_at(int row, int col) {
  if (row == 0 && col == 2) return Cell::gold;
  if (row == 1 && col == 4) return Cell::gem;
  if ((row == 1 && col == 2) || (row == 0 && col == 3)) return Cell::enemy;
  if (row == 4 && col == 2) return Cell::home;
  return Cell::empty;
}

constexpr int kHomeRow = 4, kHomeCol = 2;
// (row, col) change of actions up, down, left, right.
constexpr int kMoves[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};

EnvSpec resource_gathering_spec(const BuiltinOptions& options) {
  EnvSpec spec;
  spec.name = "resource-gathering";
  spec.obs_dim = 4;
  spec.num_actions = 4;
  spec.reward_dim = 3;
  spec.max_steps =
      options.max_steps != 0 ? options.max_steps : ResourceGathering::kRegisteredMaxSteps;
  spec.objective_names = {"enemy", "gold", "gem"};
  const double side = options.obs_mode == ObsMode::scaled ? 1.0 : ResourceGathering::kSize - 1;
  spec.obs_low = {0.0, 0.0, 0.0, 0.0};
  spec.obs_high = {side, side, 1.0, 1.0};
  spec.reward_low = {-1.0, 0.0, 0.0};
  spec.reward_high = {0.0, 1.0, 1.0};
  return spec;
}

std::size_t state_index(int row, int col, bool gold, bool gem) {
  return ((static_cast<std::size_t>(row) * ResourceGathering::kSize + col) * 2 + gold) * 2 + gem;
}

}  // namespace

ResourceGathering::ResourceGathering(const BuiltinOptions& options)
    : Environment(resource_gathering_spec(options)), options_(options) {}

std::unique_ptr<Environment> ResourceGathering::clone() const {
  return std::make_unique<ResourceGathering>(options_);
}

void ResourceGathering::write_observation(double* obs) const {
  const double scale = options_.obs_mode == ObsMode::scaled ? 1.0 / (kSize - 1) : 1.0;
  obs[0] = row_ * scale;
  obs[1] = col_ * scale;
  obs[2] = gold_ ? 1.0 : 0.0;
  obs[3] = gem_ ? 1.0 : 0.0;
}

void ResourceGathering::do_reset(std::uint64_t seed, double* obs) {
  row_ = kHomeRow;
  col_ = kHomeCol;
  gold_ = gem_ = false;
  // The encounters of an episode come from the reset seed (MO-Gymnasium: its np_random).
  encounters_ = RandomStream(seed, kPurposeEnvReset, 1);
  write_observation(obs);
}

StepOutcome ResourceGathering::do_step(int action, double* obs, double* reward) {
  const int row = row_ + kMoves[action][0], col = col_ + kMoves[action][1];
  if (row >= 0 && row < kSize && col >= 0 && col < kSize) {
    row_ = row;
    col_ = col;
  }
  reward[0] = reward[1] = reward[2] = 0.0;
  StepOutcome outcome;
  switch (cell_at(row_, col_)) {
    case Cell::gold:
      gold_ = true;
      break;
    case Cell::gem:
      gem_ = true;
      break;
    case Cell::enemy:
      if (encounters_.uniform() < kEnemyKillProbability) {
        reward[0] = -1.0;
        outcome.terminated = true;
      }
      break;
    case Cell::home:
      reward[1] = gold_ ? 1.0 : 0.0;
      reward[2] = gem_ ? 1.0 : 0.0;
      outcome.terminated = true;
      break;
    case Cell::empty:
      break;
  }
  write_observation(obs);
  return outcome;
}

PointSet ResourceGathering::reference_front(double gamma) const {
  return resource_gathering_front(gamma, spec().max_steps);
}

PointSet resource_gathering_front(double gamma, std::uint32_t horizon) {
  check_discount(gamma);
  require(horizon >= 1, ErrorKind::invalid_argument, "horizon must be >= 1");
  constexpr std::size_t kStates = ResourceGathering::kSize * ResourceGathering::kSize * 4;
  // left[s]: the non-dominated expected returns from state s with k steps left (k = 0: none).
  std::vector<PointSet> left(kStates, PointSet(3, {0.0, 0.0, 0.0}));
  const double survive = 1.0 - ResourceGathering::kEnemyKillProbability;
  for (std::uint32_t k = 1; k <= horizon; ++k) {
    std::vector<PointSet> next(kStates, PointSet(3));
    for (int row = 0; row < ResourceGathering::kSize; ++row) {
      for (int col = 0; col < ResourceGathering::kSize; ++col) {
        for (int flags = 0; flags < 4; ++flags) {
          const bool gold = (flags & 2) != 0, gem = (flags & 1) != 0;
          PointSet& out = next[state_index(row, col, gold, gem)];
          for (const auto& move : kMoves) {
            int r = row + move[0], c = col + move[1];
            if (r < 0 || r >= ResourceGathering::kSize || c < 0 || c >= ResourceGathering::kSize) {
              r = row;
              c = col;
            }
            const Cell cell = cell_at(r, c);
            if (cell == Cell::home) {
              const double point[3] = {0.0, gold ? 1.0 : 0.0, gem ? 1.0 : 0.0};
              out.push_back(point);
              continue;
            }
            const bool next_gold = gold || cell == Cell::gold, next_gem = gem || cell == Cell::gem;
            const PointSet& future = left[state_index(r, c, next_gold, next_gem)];
            const double weight = cell == Cell::enemy ? survive * gamma : gamma;
            const double death =
                cell == Cell::enemy ? -ResourceGathering::kEnemyKillProbability : 0.0;
            for (std::size_t i = 0; i < future.size(); ++i) {
              const double* f = future.point(i);
              const double point[3] = {death + weight * f[0], weight * f[1], weight * f[2]};
              out.push_back(point);
            }
          }
          out = nondominated_sorted(out);
        }
      }
    }
    // Once one more step changes no set, no longer limit will: stop (a step limit of 10^9
    // costs as much as the longest useful route).
    const bool converged =
        std::equal(next.begin(), next.end(), left.begin(),
                   [](const PointSet& a, const PointSet& b) { return a.values == b.values; });
    left = std::move(next);
    if (converged) break;
  }
  return left[state_index(kHomeRow, kHomeCol, false, false)];
}

}  // namespace mofb::core
