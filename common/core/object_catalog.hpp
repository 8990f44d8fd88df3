#pragma once
// The objects the system picks (thesis Table 6.1, plus the sand-filled ball of Sec. 6.1 and
// the ticket of Sec. 7.1.3): the one copy of their sizes and masses. Perception sizes piles
// with it, the grasp model takes mass and size from it, the simulator renders it.
//
// Table 6.1 lists tennis ball r = 27 mm, cylinder r = 20 / h = 50 mm, cube l = 45 mm,
// apple "r = 70, h = 64 mm" and lime "r = 49, h = 68 mm". An apple 140 mm wide but 64 mm
// tall is not an apple, so for apple and lime we read "r" as the width (diameter) and
// model them as spheroids with horizontal semi-axis r/2 and vertical semi-axis h/2.
// The ticket's size and mass are not in the thesis: our estimate for a paper ticket
// (80 x 80 mm, 0.4 mm thick, 2 g).
#include <optional>
#include <string>
#include <vector>

namespace ece {

enum class ObjectType { kTennisBall, kTennisBallHeavy, kCylinder, kCube, kApple, kLime, kTicket };

enum class ObjectShape { kSpheroid, kCylinder, kBox };

struct ObjectSpec {
  ObjectType type;
  const char* name;  // the order's and the grasp model's name, e.g. "tennis_ball_60g"
  ObjectShape shape;
  double radius_m;       // spheroid horizontal semi-axis / cylinder radius / half box side (x, y)
  double half_height_m;  // spheroid vertical semi-axis / half cylinder height / half box height
  double mass_kg;
  double volume_m3() const;
  // Largest extent along the object's axes [m] (a cube's side, not its diagonal): the
  // object size of Fig. 6.13's size ratio.
  double size_m() const;
};

const ObjectSpec& objectSpec(ObjectType type);
std::optional<ObjectType> objectTypeFromString(const std::string& name);
const std::vector<ObjectSpec>& objectCatalog();
// "tennis_ball_60g, tennis_ball_180g, ..." for error messages.
std::string objectTypeNames();

}  // namespace ece
