#include "core/env/maze.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include "core/util/error.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

constexpr int kMaxTreasures = 32;
constexpr int kDefaultTreasures = 10;
constexpr int kMaxWallPercent = 70;
constexpr std::uint32_t kMaxHorizon = 100000;
constexpr int kAttempts = 64;

// Parses the decimal digits of `text` (no sign, at least one digit, no overflow).
bool parse_unsigned(const std::string& text, std::uint64_t& value) {
  if (text.empty()) return false;
  value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (value > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) return false;
    value = value * 10 + digit;
  }
  return true;
}

void check_range(const std::string& id, const char* what, std::uint64_t value, std::uint64_t low,
                 std::uint64_t high) {
  require(value >= low && value <= high, ErrorKind::out_of_range,
          "maze id '" + id + "': " + what + " must be in [" + std::to_string(low) + ", " +
              std::to_string(high) + "], got " + std::to_string(value));
}

std::uint32_t default_horizon(const MazeParams& params) {
  return static_cast<std::uint32_t>(2 * (params.rows + params.cols));
}

// Walking distances from the start (-1 = unreachable). Cells in `absorbing` are entered but
// not walked through.
std::vector<int> distances_from_start(const GridMap& map,
                                      const std::vector<std::uint8_t>& absorbing) {
  std::vector<int> distance(map.walls.size(), -1);
  std::deque<std::size_t> queue{map.cell(map.start_row, map.start_col)};
  distance[queue.front()] = 0;
  while (!queue.empty()) {
    const std::size_t cell = queue.front();
    queue.pop_front();
    if (!absorbing.empty() && absorbing[cell]) continue;
    const int row = static_cast<int>(cell / map.cols), col = static_cast<int>(cell % map.cols);
    for (const auto& move : map.moves) {
      const int r = row + move[0], c = col + move[1];
      if (!map.inside(r, c) || map.is_wall(r, c) || distance[map.cell(r, c)] >= 0) continue;
      distance[map.cell(r, c)] = distance[cell] + 1;
      queue.push_back(map.cell(r, c));
    }
  }
  return distance;
}

GridMap empty_maze(const MazeParams& params) {
  GridMap map;
  map.name = maze_id(params);
  map.rows = params.rows;
  map.cols = params.cols;
  map.walls.assign(static_cast<std::size_t>(params.rows) * params.cols, 0);
  map.start_row = 0;
  map.start_col = 0;
  map.step_reward.assign(params.objectives, 0.0);
  map.step_reward.back() = -1.0;
  for (int j = 1; j < params.objectives; ++j) {
    map.objective_names.push_back("treasure_" + std::to_string(j));
  }
  map.objective_names.push_back("time");
  // Up, down, left, right, as in Deep Sea Treasure.
  const int moves[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  map.set_moves(moves);
  map.max_steps = params.horizon != 0 ? params.horizon : default_horizon(params);
  map.hypervolume_reference.assign(params.objectives, 0.0);
  map.hypervolume_reference.back() = -static_cast<double>(map.max_steps);
  map.row_scale = params.rows - 1;
  map.col_scale = params.cols - 1;
  return map;
}

double round_to_hundredths(double x) { return std::round(x * 100.0) / 100.0; }

// One attempt at a layout; false if the treasures cannot all be placed on it.
bool try_layout(const MazeParams& params, int attempt, GridMap& map) {
  RandomStream stream(params.seed, kPurposeMazeLayout, static_cast<std::uint64_t>(attempt));
  const double wall_probability = params.wall_percent / 100.0;
  for (std::size_t cell = 0; cell < map.walls.size(); ++cell) {
    map.walls[cell] = stream.uniform() < wall_probability ? 1 : 0;
  }
  map.walls[map.cell(map.start_row, map.start_col)] = 0;
  std::vector<int> distance = distances_from_start(map, {});
  int farthest = 0;
  for (std::size_t cell = 0; cell < map.walls.size(); ++cell) {
    if (distance[cell] < 0) map.walls[cell] = 1;  // cut off from the start: make it rock
    farthest = std::max(farthest, distance[cell]);
  }
  farthest = std::min(farthest, static_cast<int>(map.max_steps));
  const int count =
      params.treasures != 0 ? params.treasures : std::min(kDefaultTreasures, farthest);
  if (count < 1 || farthest < count) return false;

  // Treasure i lies in the i-th of `count` equal bands of distances [1, farthest], so the
  // treasures have distinct distances that grow with i.
  map.objects.clear();
  std::vector<std::uint8_t> absorbing(map.walls.size(), 0);
  std::vector<std::size_t> band;
  for (int i = 0; i < count; ++i) {
    const int low = 1 + (i * farthest) / count;
    const int high = ((i + 1) * farthest) / count;
    band.clear();
    for (std::size_t cell = 0; cell < map.walls.size(); ++cell) {
      if (distance[cell] >= low && distance[cell] <= high && !absorbing[cell]) band.push_back(cell);
    }
    if (band.empty()) return false;
    const std::size_t cell = band[stream.below(band.size())];
    absorbing[cell] = 1;
    GridObject treasure;
    treasure.row = static_cast<int>(cell / map.cols);
    treasure.col = static_cast<int>(cell % map.cols);
    treasure.terminal = true;
    // Value grows with the square of the relative distance, from 1 to 10; with k > 2 it is
    // split over the treasure objectives by a uniformly random direction (normalised
    // exponentials: the flat Dirichlet distribution).
    const double fraction = static_cast<double>(distance[cell]) / farthest;
    const double value = 1.0 + 9.0 * fraction * fraction;
    const int split = params.objectives - 1;
    std::vector<double> direction(split);
    double total = 0.0;
    for (double& d : direction) total += (d = split == 1 ? 1.0 : stream.exponential());
    treasure.reward.assign(params.objectives, 0.0);
    for (int j = 0; j < split; ++j)
      treasure.reward[j] = round_to_hundredths(value * direction[j] / total);
    map.objects.push_back(treasure);
  }
  // Every treasure must stay reachable within the horizon when the others absorb.
  const std::vector<int> walk = distances_from_start(map, absorbing);
  for (const GridObject& treasure : map.objects) {
    const int d = walk[map.cell(treasure.row, treasure.col)];
    if (d < 0 || d > static_cast<int>(map.max_steps)) return false;
  }
  return true;
}

Error malformed_maze_id(const std::string& id, const std::string& why) {
  return Error(ErrorKind::invalid_argument,
               "maze id '" + id + "': " + why +
                   " (expected maze-<rows>x<cols>-k<objectives>[-n<treasures>][-w<wall "
                   "%>][-h<horizon>]-s<seed>)");
}

// The id's dash-separated tokens after "maze-".
std::vector<std::string> maze_id_tokens(const std::string& id) {
  std::vector<std::string> tokens;
  std::size_t begin = 5;
  while (true) {
    const std::size_t end = id.find('-', begin);
    tokens.push_back(id.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return tokens;
}

// The value of one token <key><value> after the size.
void set_maze_option(const std::string& id, char key, std::uint64_t value, MazeParams& params) {
  switch (key) {
    case 'k':
      check_range(id, "k (objectives)", value, 2, 6);
      params.objectives = static_cast<int>(value);
      break;
    case 'n':
      check_range(id, "n (treasures)", value, 1, kMaxTreasures);
      params.treasures = static_cast<int>(value);
      break;
    case 'w':
      check_range(id, "w (wall percent)", value, 0, kMaxWallPercent);
      params.wall_percent = static_cast<int>(value);
      break;
    case 'h':
      check_range(id, "h (horizon)", value, 1, kMaxHorizon);
      params.horizon = static_cast<std::uint32_t>(value);
      break;
    case 's':
      params.seed = value;
      break;
    default:
      throw malformed_maze_id(id, std::string("unknown token '") + key + "'");
  }
}

}  // namespace

bool is_maze_id(const std::string& id) { return id.rfind("maze-", 0) == 0; }

MazeParams parse_maze_id(const std::string& id) {
  const auto malformed = [&](const std::string& why) { return malformed_maze_id(id, why); };
  if (!is_maze_id(id)) throw malformed("it does not start with 'maze-'");
  const std::vector<std::string> tokens = maze_id_tokens(id);
  MazeParams params;
  const std::size_t x = tokens[0].find('x');
  std::uint64_t rows = 0, cols = 0;
  if (x == std::string::npos || !parse_unsigned(tokens[0].substr(0, x), rows) ||
      !parse_unsigned(tokens[0].substr(x + 1), cols)) {
    throw malformed("the size '" + tokens[0] + "' is not <rows>x<cols>");
  }
  check_range(id, "rows", rows, MazeParams::kMinSide, MazeParams::kMaxSide);
  check_range(id, "cols", cols, MazeParams::kMinSide, MazeParams::kMaxSide);
  params.rows = static_cast<int>(rows);
  params.cols = static_cast<int>(cols);
  bool seen[26] = {};
  for (std::size_t i = 1; i < tokens.size(); ++i) {
    const std::string& token = tokens[i];
    std::uint64_t value = 0;
    if (token.size() < 2 || token[0] < 'a' || token[0] > 'z' ||
        !parse_unsigned(token.substr(1), value)) {
      throw malformed("the token '" + token + "' is not a letter followed by a number");
    }
    const char key = token[0];
    if (seen[key - 'a']) throw malformed(std::string("'") + key + "' is given twice");
    seen[key - 'a'] = true;
    set_maze_option(id, key, value, params);
  }
  if (!seen['k' - 'a']) throw malformed("k (objectives) is missing");
  if (!seen['s' - 'a']) throw malformed("s (seed) is missing");
  if (params.horizon == default_horizon(params)) params.horizon = 0;
  return params;
}

std::string maze_id(const MazeParams& params) {
  std::string id = "maze-" + std::to_string(params.rows) + "x" + std::to_string(params.cols) +
                   "-k" + std::to_string(params.objectives);
  if (params.treasures != 0) id += "-n" + std::to_string(params.treasures);
  if (params.wall_percent != MazeParams{}.wall_percent)
    id += "-w" + std::to_string(params.wall_percent);
  if (params.horizon != 0 && params.horizon != default_horizon(params)) {
    id += "-h" + std::to_string(params.horizon);
  }
  return id + "-s" + std::to_string(params.seed);
}

std::shared_ptr<const GridMap> make_maze(const MazeParams& params) {
  require(params.rows >= MazeParams::kMinSide && params.rows <= MazeParams::kMaxSide &&
              params.cols >= MazeParams::kMinSide && params.cols <= MazeParams::kMaxSide,
          ErrorKind::out_of_range, "maze: rows and cols must be in [3, 128]");
  require(params.objectives >= 2 && params.objectives <= 6, ErrorKind::out_of_range,
          "maze: objectives must be in [2, 6]");
  GridMap map = empty_maze(params);
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    if (try_layout(params, attempt, map)) {
      map.finalize();
      return std::make_shared<const GridMap>(std::move(map));
    }
  }
  throw Error(ErrorKind::invalid_argument,
              "maze '" + map.name + "': seed " + std::to_string(params.seed) +
                  " cannot produce a connected " + std::to_string(params.rows) + "x" +
                  std::to_string(params.cols) + " maze with " +
                  std::to_string(params.wall_percent) + "% walls and " +
                  (params.treasures != 0 ? std::to_string(params.treasures)
                                         : std::string("the default number of")) +
                  " treasures at distinct distances within " + std::to_string(map.max_steps) +
                  " steps in " + std::to_string(kAttempts) +
                  " attempts; lower w, lower n, or choose another seed");
}

}  // namespace mofb::core
