#include "common/core/object_catalog.hpp"

#include <algorithm>

namespace ece {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

const std::vector<ObjectSpec>& objectCatalog() {
  // In ObjectType order (objectSpec indexes by it).
  static const std::vector<ObjectSpec> catalog = {
      {ObjectType::kTennisBall, "tennis_ball_60g", ObjectShape::kSpheroid, 0.027, 0.027, 0.060},
      {ObjectType::kTennisBallHeavy, "tennis_ball_180g", ObjectShape::kSpheroid, 0.027, 0.027, 0.180},
      {ObjectType::kCylinder, "cylinder", ObjectShape::kCylinder, 0.020, 0.025, 0.045},
      {ObjectType::kCube, "cube", ObjectShape::kBox, 0.0225, 0.0225, 0.065},
      {ObjectType::kApple, "apple", ObjectShape::kSpheroid, 0.035, 0.032, 0.168},
      {ObjectType::kLime, "lime_net_bag", ObjectShape::kSpheroid, 0.0245, 0.034, 0.087},
      {ObjectType::kTicket, "ticket", ObjectShape::kBox, 0.040, 0.0002, 0.002},
  };
  return catalog;
}

double ObjectSpec::volume_m3() const {
  switch (shape) {
    case ObjectShape::kSpheroid: return 4.0 / 3.0 * kPi * radius_m * radius_m * half_height_m;
    case ObjectShape::kCylinder: return kPi * radius_m * radius_m * 2.0 * half_height_m;
    case ObjectShape::kBox: return 8.0 * radius_m * radius_m * half_height_m;
  }
  return 0.0;
}

double ObjectSpec::size_m() const { return std::max(2.0 * radius_m, 2.0 * half_height_m); }

const ObjectSpec& objectSpec(ObjectType type) { return objectCatalog()[static_cast<std::size_t>(type)]; }

std::optional<ObjectType> objectTypeFromString(const std::string& name) {
  for (const ObjectSpec& s : objectCatalog())
    if (name == s.name) return s.type;
  return std::nullopt;
}

std::string objectTypeNames() {
  std::string out;
  for (const ObjectSpec& s : objectCatalog()) out += (out.empty() ? "" : ", ") + std::string(s.name);
  return out;
}

}  // namespace ece
