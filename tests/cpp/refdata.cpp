#include "refdata.h"

#include <fstream>
#include <stdexcept>
#include <string>

namespace mofb::test {
namespace {

nlohmann::json load(const std::string& name) {
  const std::string path = std::string(MOFB_REFDATA_DIR) + "/" + name;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return nlohmann::json::parse(in);
}

}  // namespace

const nlohmann::json& dst_refdata() {
  static const nlohmann::json data = load("dst.json");
  return data;
}

const nlohmann::json& four_room_refdata() {
  static const nlohmann::json data = load("four_room.json");
  return data;
}

const nlohmann::json& minecart_refdata() {
  static const nlohmann::json data = load("minecart.json");
  return data;
}

const nlohmann::json& mountain_car_refdata() {
  static const nlohmann::json data = load("mountain_car.json");
  return data;
}

const nlohmann::json& resource_gathering_refdata() {
  static const nlohmann::json data = load("resource_gathering.json");
  return data;
}

const nlohmann::json& fruit_tree_refdata() {
  static const nlohmann::json data = load("fruit_tree.json");
  return data;
}

}  // namespace mofb::test
