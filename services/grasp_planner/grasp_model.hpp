#pragma once
// Grasp-success model: predicted success of each ECE grasp strategy per end-effector and
// object type, loaded from YAML (config/grasp_model.yaml; every number there names the
// thesis table or figure it comes from). See README.md "Grasp-success model".
//
//   P(pile alone)        = h(n)                     * f(ee, type)   Sec. 6.2.2, Table 6.2
//   P(wall / corner)     = max(g(angle), h(n))      * f(ee, type)   Fig. 6.9, Sec. 6.2.1
//   P(surface, n == 1)   = p_surface                * f(ee, type)   Sec. 7.1.2
//   P(edge, n == 1, flat)= p_edge                   * f(ee, type)   Sec. 7.1.3
//
// h and g are piecewise linear through the YAML breakpoints and clamped at both ends;
// a wall counts as a 180 deg corner (Sec. 6.2.2).

#include "common/core/result.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ece::grasp {

enum class ObjectShape { kSphere, kCylinder, kCube, kIrregular, kFlat };
const char* toString(ObjectShape shape);
std::optional<ObjectShape> objectShapeFromString(const std::string& name);

// The grasp model's view of an object type. Loading takes mass and size from the object
// catalog (common/core/object_catalog.hpp, Table 6.1) and the shape class from the YAML.
struct ObjectType {
  std::string name;
  double mass_g = 0.0;   // catalog mass_kg
  double size_mm = 0.0;  // catalog size_m(): largest extent along the object's axes
  ObjectShape shape = ObjectShape::kSphere;
};

struct EndEffector {
  std::string name;
  double hand_width_m = 0.10;  // palm width: inflates ECE regions (Eq. 6.2)
  double finger_length_m = 0.10;
  double max_object_size_mm = 0.0;              // larger objects are not graspable (Fig. 6.13)
  double multi_object_rate = 0.0;               // share of successful grasps with > 1 object (Sec. 6.1.4)
  std::map<std::string, double> object_factor;  // f(ee, type), Figs. 6.10-6.11
};

// Piecewise-linear function through (x, y) breakpoints, x strictly increasing, clamped.
struct PiecewiseLinear {
  std::vector<std::pair<double, double>> points;
  double operator()(double x) const;
};

struct GraspModel {
  PiecewiseLinear pile_alone;          // h(|pile|)
  PiecewiseLinear supported_by_angle;  // g(corner angle deg)
  double single_surface = 0.0;         // surface grasp of a single object
  double single_edge = 0.0;            // edge grasp of a single flat object
  double heavy_mass_g = 120.0;         // objects at least this heavy use the heavy strategy parameters
  std::map<std::string, ObjectType> object_types;
  std::map<std::string, EndEffector> end_effectors;

  // Lookups that name the missing key in the error.
  const ObjectType* objectType(const std::string& name) const;
  const EndEffector* endEffector(const std::string& name) const;

  // Factor f(ee, type) in [0, 1]; 0 when the object is too large for the end-effector.
  double objectFactor(const EndEffector& ee, const ObjectType& type) const;
  bool isHeavy(const ObjectType& type) const { return type.mass_g >= heavy_mass_g; }

  double pileAlone(int cardinality) const;
  // corner_angle_deg: 180 for a single wall.
  double supported(double corner_angle_deg, int cardinality) const;
};

// The error names the file and key ("model.yaml: heavy_mass_g: expected a number, got 'heavy'").
Result<GraspModel> loadGraspModel(const std::string& path);
Result<GraspModel> parseGraspModel(const std::string& yaml_text, const std::string& source_name = "<string>");

// Ok when the model is usable, else the first problem (breakpoints sorted, values in
// [0, 1], every end-effector factor names a known object type, ...).
Status validate(const GraspModel& model);

}  // namespace ece::grasp
