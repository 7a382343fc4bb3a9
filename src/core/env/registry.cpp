#include "core/env/registry.h"

#include "core/env/deep_sea_treasure.h"
#include "core/env/four_room.h"
#include "core/env/fruit_tree.h"
#include "core/env/maze.h"
#include "core/env/minecart.h"
#include "core/env/mountain_car.h"
#include "core/env/mountain_car_continuous.h"
#include "core/env/resource_gathering.h"
#include "core/util/error.h"

namespace mofb::core {

const std::vector<BuiltinInfo>& builtin_environments() {
  static const std::vector<BuiltinInfo> list = {
      {"dst-convex", "deep-sea-treasure-v0",
       "Deep Sea Treasure, convex values (Yang et al. 2019), 11x11"},
      {"dst-concave", "deep-sea-treasure-concave-v0",
       "Deep Sea Treasure, concave values (Vamplew et al.), 11x11"},
      {"dst-mirrored", "deep-sea-treasure-mirrored-v0",
       "Deep Sea Treasure, mirrored map (Felten et al. 2022), 11x20"},
      {"ftn-5", nullptr, "Fruit Tree Navigation, depth 5 (32 leaves)"},
      {"ftn-6", "fruit-tree-v0", "Fruit Tree Navigation, depth 6 (64 leaves)"},
      {"ftn-7", nullptr, "Fruit Tree Navigation, depth 7 (128 leaves)"},
      {"four-room", "four-room-v0",
       "Four-Room item collection (Barreto et al. 2017), 13x13, 3 objectives"},
      {"resource-gathering", "resource-gathering-v0",
       "Resource Gathering (Barrett & Narayanan 2008), 5x5, stochastic enemies"},
      {"mo-mountaincar", "mo-mountaincar-v0",
       "Mountain Car with time, reverse and forward penalties, continuous state"},
      {"minecart-deterministic", "minecart-deterministic-v0",
       "Minecart (Abels et al. 2019), deterministic mines: 2 ores and fuel, continuous state"},
      {"mo-mountaincarcontinuous", "mo-mountaincarcontinuous-v0",
       "Continuous Mountain Car with time and fuel penalties: one continuous action", true},
  };
  return list;
}

std::size_t discrete_builtin_count() {
  std::size_t n = 0;
  while (n < builtin_environments().size() && !builtin_environments()[n].continuous_actions) ++n;
  return n;
}

const char* canonical_builtin_id(const std::string& id_or_alias) {
  for (const BuiltinInfo& info : builtin_environments()) {
    if (id_or_alias == info.id || (info.alias != nullptr && id_or_alias == info.alias)) {
      return info.id;
    }
  }
  return nullptr;
}

std::unique_ptr<Environment> make_builtin(const std::string& id_or_alias,
                                          const BuiltinOptions& options) {
  if (is_maze_id(id_or_alias)) {
    return std::make_unique<GridWorld>(make_maze(parse_maze_id(id_or_alias)), options);
  }
  const char* id = canonical_builtin_id(id_or_alias);
  if (id == nullptr) {
    throw Error(ErrorKind::not_found,
                "unknown environment id '" + id_or_alias +
                    "' (see mofb_env_builtin_id for the list; procedural mazes are "
                    "'maze-<rows>x<cols>-k<objectives>-s<seed>')");
  }
  const std::string canonical = id;
  if (canonical == "dst-convex")
    return std::make_unique<DeepSeaTreasure>(DstVariant::convex, options);
  if (canonical == "dst-concave")
    return std::make_unique<DeepSeaTreasure>(DstVariant::concave, options);
  if (canonical == "dst-mirrored")
    return std::make_unique<DeepSeaTreasure>(DstVariant::mirrored, options);
  if (canonical == "ftn-5") return std::make_unique<FruitTree>(5, options);
  if (canonical == "ftn-6") return std::make_unique<FruitTree>(6, options);
  if (canonical == "four-room") return std::make_unique<GridWorld>(four_room_map(), options);
  if (canonical == "resource-gathering") return std::make_unique<ResourceGathering>(options);
  if (canonical == "mo-mountaincar") return std::make_unique<MountainCar>(options);
  if (canonical == "minecart-deterministic") return std::make_unique<Minecart>(options);
  if (canonical == "mo-mountaincarcontinuous")
    return std::make_unique<MountainCarContinuous>(options);
  return std::make_unique<FruitTree>(7, options);
}

}  // namespace mofb::core
