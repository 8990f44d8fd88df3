#pragma once
// Grasp-success model: predicted success of each ECE grasp strategy per end-effector and
// object type, loaded from YAML (config/grasp_model.yaml; every number there names the
// thesis table, figure or text it comes from, or says it is our decision and why). Fitted
// to Sec. 6.1 (Tables 6.1-6.2, Figs. 6.7-6.13) only: Table 6.3 is what the system is judged
// against (bin_picking.hpp predictOrderAttempts()). See README.md "Grasp-success model".
//
// Granular strategies (the hand slides palm up into the pile), mass m, n objects:
//   P(pile alone)  = h(n, m)                            * F
//   P(wall/corner) = max(h(n, m), g(angle, m))          * F   (n >= supported.min_cardinality)
//                  = h(n, m)                            * F   (smaller piles: no support data)
//   F = shape(type) * orientation(shape, alpha, beta) * size(ee, type) * f(ee, type)
// Single-object strategies (n == 1, palm down):
//   P(surface) = single_object.surface * size(ee, type) * f(ee, type)
//   P(edge)    = single_object.edge    * size(ee, type) * f(ee, type)   (flat objects)
//
// h(n, m) = sigmoid(intercept(m) + log_cardinality * ln n); h and g are given for a few
// masses and interpolated linearly in mass between them (clamped outside), as Fig. 6.12
// plots them. g, size and the mass interpolation are piecewise linear and clamped at the
// ends; a wall counts as a 180 deg corner (Sec. 6.2.2).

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

// Piecewise-linear function through (x, y) breakpoints, x strictly increasing, clamped.
struct PiecewiseLinear {
  std::vector<std::pair<double, double>> points;
  double operator()(double x) const;
};

struct EndEffector {
  std::string name;
  double hand_width_m = 0.10;  // palm width: inflates ECE regions (Eq. 6.2), the size ratio's denominator
  double finger_length_m = 0.10;
  double multi_object_rate = 0.0;  // share of successful grasps with > 1 object (Sec. 6.1.4)
  // size(ee, type): factor over object size / hand width (Fig. 6.13).
  PiecewiseLinear size_ratio;
  // f(ee, type): this end-effector against the RBO Hand 2 (Fig. 6.10); a missing type is 0.
  std::map<std::string, double> object_factor;
};

// h(n) of one object mass: sigmoid(intercept + log_cardinality * ln n).
struct PileCurve {
  double mass_g = 0.0;
  double intercept = 0.0;
};

// g(angle) of one object mass.
struct SupportCurve {
  double mass_g = 0.0;
  PiecewiseLinear by_angle;
};

// Fig. 6.11: the hand turned by alpha (against the wall normal / corner bisector) and the
// fingers by beta (against the direction of motion). The factor falls linearly from 1 at
// (0, 0) to off_axis_factor[shape] at d = max(|alpha| / full_alpha_deg, |beta| /
// full_beta_deg) = 1 and stays there; beyond max_alpha_deg / max_beta_deg (what the thesis
// tried) it is 0.
struct OrientationEffect {
  double full_alpha_deg = 30.0;
  double full_beta_deg = 10.0;
  double max_alpha_deg = 45.0;
  double max_beta_deg = 20.0;
  std::map<ObjectShape, double> off_axis_factor;
};

// Which grasp the model is asked about.
enum class GraspEc {
  kPileAlone,  // granular EC alone
  kSupported,  // granular EC with a wall (180 deg) or corner
  kSurface,    // surface grasp of a single object
  kEdge,       // edge grasp of a single flat object
};

struct GraspSituation {
  GraspEc ec = GraspEc::kPileAlone;
  int cardinality = 0;              // objects in the target
  double corner_angle_deg = 180.0;  // kSupported: 180 for a wall
  // The request's hand orientation (Fig. 6.11). Granular strategies only, and alpha for
  // kSupported only: like computeGeometry(), which turns only wall and corner slides by alpha.
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
};

struct GraspModel {
  double log_cardinality = 0.0;                // h's slope over ln n
  std::vector<PileCurve> pile_curves;          // h by mass, strictly increasing
  int min_supported_cardinality = 1;           // walls and corners count from this pile size
  std::vector<SupportCurve> support_curves;    // g by mass, strictly increasing
  std::map<ObjectShape, double> shape_factor;  // granular strategies, against round objects
  OrientationEffect orientation;
  double single_surface = 0.0;  // surface grasp of a single object
  double single_edge = 0.0;     // edge grasp of a single flat object
  double heavy_mass_g = 120.0;  // objects at least this heavy use the heavy strategy parameters
  // Candidates whose probabilities differ by less than this rank as equals (fewer steps,
  // then larger margin to walls; GraspPlanner::enumerate).
  double probability_tolerance = 0.0;
  std::map<std::string, ObjectType> object_types;
  std::map<std::string, EndEffector> end_effectors;

  // Lookups; nullptr when unknown.
  const ObjectType* objectType(const std::string& name) const;
  const EndEffector* endEffector(const std::string& name) const;
  bool isHeavy(const ObjectType& type) const { return type.mass_g >= heavy_mass_g; }

  // The terms above, each in [0, 1].
  double pileAlone(const ObjectType& type, int cardinality) const;                           // h(n, m)
  double supported(const ObjectType& type, double corner_angle_deg, int cardinality) const;  // max(h, g) or h
  double shapeFactor(ObjectShape shape) const;
  double orientationFactor(ObjectShape shape, double alpha_deg, double beta_deg) const;
  double sizeFactor(const EndEffector& ee, const ObjectType& type) const;
  double endEffectorFactor(const EndEffector& ee, const ObjectType& type) const;
  // False when no strategy of this end-effector can grasp the type (f = 0 or too large).
  bool canGrasp(const EndEffector& ee, const ObjectType& type) const;

  // The whole product for one grasp; the one place the terms are combined (search and PDDL export).
  double probability(const EndEffector& ee, const ObjectType& type, const GraspSituation& s) const;
};

// The error names the file and key ("model.yaml: heavy_mass_g: expected a number, got 'heavy'").
Result<GraspModel> loadGraspModel(const std::string& path);
Result<GraspModel> parseGraspModel(const std::string& yaml_text, const std::string& source_name = "<string>");

// Ok when the model is usable, else the first problem naming its key (breakpoints sorted,
// probabilities in [0, 1], every end-effector factor names a known object type, ...).
Status validate(const GraspModel& model);

}  // namespace ece::grasp
