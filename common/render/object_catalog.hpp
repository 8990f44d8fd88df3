#pragma once
// The objects of thesis Table 6.1 and their sizes.
//
// Table 6.1 lists tennis ball r = 27 mm, cylinder r = 20 / h = 50 mm, cube l = 45 mm,
// apple "r = 70, h = 64 mm" and lime "r = 49, h = 68 mm". An apple 140 mm wide but 64 mm
// tall is not an apple, so for apple and lime we read "r" as the width (diameter) and
// model them as spheroids with horizontal semi-axis r/2 and vertical semi-axis h/2.

#include <optional>
#include <string>

namespace ece::render {

enum class ObjectType { TennisBall, Cylinder, Cube, Apple, Lime };

enum class Shape { Spheroid, Cylinder, Box };

struct ObjectSpec {
  ObjectType type;
  const char* name;  // grasp-model names: "tennis_ball_60g", "cylinder", "cube", "apple", "lime_net_bag"
  Shape shape;
  double radius_m;       // spheroid horizontal semi-axis / cylinder radius / half cube side
  double half_height_m;  // spheroid vertical semi-axis / half cylinder height / half cube side
  double mass_kg;
  double volume_m3() const;
};

const ObjectSpec& objectSpec(ObjectType type);
std::optional<ObjectType> objectTypeFromString(const std::string& name);

}  // namespace ece::render
