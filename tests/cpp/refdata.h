// Access to the reference data (tests/data/refdata/*.json, transcribed from MO-Gymnasium
// 1.3.2) for the environment tests: an independent source of truth for the library's tables.
#pragma once

#include <nlohmann/json.hpp>

namespace mofb::test {

const nlohmann::json& dst_refdata();
const nlohmann::json& fruit_tree_refdata();
const nlohmann::json& four_room_refdata();
const nlohmann::json& minecart_refdata();
const nlohmann::json& mountain_car_refdata();
const nlohmann::json& resource_gathering_refdata();

}  // namespace mofb::test
