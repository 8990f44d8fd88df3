#include "services/grasp_planner/grasp_model.hpp"

#include "common/core/file.hpp"
#include "common/core/object_catalog.hpp"
#include "common/core/yaml.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace ece::grasp {

namespace {

constexpr std::array<std::pair<ObjectShape, const char*>, 5> kShapes = {{
    {ObjectShape::kSphere, "sphere"},
    {ObjectShape::kCylinder, "cylinder"},
    {ObjectShape::kCube, "cube"},
    {ObjectShape::kIrregular, "irregular"},
    {ObjectShape::kFlat, "flat"},
}};

bool inUnit(double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; }

double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

std::string checkCurve(const PiecewiseLinear& f, const std::string& name) {
  if (f.points.empty()) return name + " has no breakpoints";
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const auto& [x, y] = f.points[i];
    const std::string key = name + "[" + std::to_string(i) + "]";
    if (!std::isfinite(x)) return key + " x is not finite";
    if (!inUnit(y)) return key + " probability must be in [0, 1]";
    if (i > 0 && x <= f.points[i - 1].first) return key + " x must be strictly increasing";
  }
  return {};
}

// Masses of per-mass curves: positive and strictly increasing, so the interpolation is defined.
template <class Curve>
std::string checkMasses(const std::vector<Curve>& curves, const std::string& name) {
  if (curves.empty()) return name + " is empty";
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const std::string key = name + "[" + std::to_string(i) + "]";
    if (!std::isfinite(curves[i].mass_g) || curves[i].mass_g <= 0.0) return key + " mass_g must be > 0";
    if (i > 0 && curves[i].mass_g <= curves[i - 1].mass_g) return key + " mass_g must be strictly increasing";
  }
  return {};
}

// Linear in mass between the two curves around mass_g, the end curves outside (Fig. 6.12
// draws its mass series the same way: segment-wise linear).
template <class Curve, class Value>
double byMass(const std::vector<Curve>& curves, double mass_g, const Value& value) {
  if (curves.empty()) return 0.0;
  if (mass_g <= curves.front().mass_g) return value(curves.front());
  if (mass_g >= curves.back().mass_g) return value(curves.back());
  const auto hi = std::find_if(curves.begin(), curves.end(), [&](const Curve& c) { return c.mass_g > mass_g; });
  const auto lo = hi - 1;
  const double t = (mass_g - lo->mass_g) / (hi->mass_g - lo->mass_g);
  return (1.0 - t) * value(*lo) + t * value(*hi);
}

// A map-valued key, e.g. object_types; ece::Error naming it otherwise.
YAML::Node map(const YAML::Node& parent, const std::string& where, const char* key) {
  const YAML::Node n = yaml::required(parent, where, key);
  if (!n.IsMap()) yaml::fail(yaml::child(where, key), "expected a map");
  return n;
}

double number(const YAML::Node& parent, const std::string& where, const char* key) {
  return yaml::number(yaml::required(parent, where, key), yaml::child(where, key));
}

PiecewiseLinear breakpoints(const YAML::Node& parent, const std::string& where, const char* key) {
  const YAML::Node n = yaml::required(parent, where, key);
  const std::string name = yaml::child(where, key);
  if (!n.IsSequence() || n.size() == 0) yaml::fail(name, "expected a non-empty list of [x, probability] pairs");
  PiecewiseLinear f;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::vector<double> xy = yaml::numbers(n[i], yaml::item(name, i), 2);
    f.points.emplace_back(xy[0], xy[1]);
  }
  return f;
}

// {sphere: x, cylinder: x, cube: x, irregular: x, flat: x}: every shape, so that no shape
// gets a silent default.
std::map<ObjectShape, double> perShape(const YAML::Node& parent, const std::string& where, const char* key) {
  const YAML::Node n = map(parent, where, key);
  const std::string name = yaml::child(where, key);
  std::vector<std::string> names;
  for (const auto& shape : kShapes) names.emplace_back(shape.second);
  yaml::onlyKeys(n, name, names);
  std::map<ObjectShape, double> out;
  for (const auto& [shape, shape_name] : kShapes) out[shape] = number(n, name, shape_name);
  return out;
}

// Mass and size come from the object catalog (common/core/object_catalog.hpp), the one copy
// that perception and the simulator use too. The YAML adds only what is grasp-model
// specific: the shape class, which the catalog's spheroid / cylinder / box cannot give (a
// ball and an apple are both spheroids, a cube and a ticket both boxes). A YAML type the
// catalog lacks has no size, so it is an error; mass_g or size_mm in the YAML would be
// ignored overrides, so they are errors too. Size is the catalog's size_m(), the largest
// extent along the object's axes.
ObjectType objectType(const std::string& name, const YAML::Node& node, const std::string& where) {
  const std::optional<ece::ObjectType> id = ece::objectTypeFromString(name);
  if (!id)
    yaml::fail(where, "not in the object catalog (common/core/object_catalog.hpp: " + ece::objectTypeNames() + ")");
  if (!node.IsMap()) yaml::fail(where, "expected a map");
  for (const char* key : {"mass_g", "size_mm"}) {
    if (node[key])
      yaml::fail(yaml::child(where, key), "comes from the object catalog (common/core/object_catalog.hpp); remove it");
  }
  yaml::onlyKeys(node, where, {"shape"});
  const ece::ObjectSpec& spec = ece::objectSpec(*id);
  ObjectType t;
  t.name = name;
  t.mass_g = 1000.0 * spec.mass_kg;
  t.size_mm = 1000.0 * spec.size_m();
  const std::string shape = yaml::text(yaml::required(node, where, "shape"), yaml::child(where, "shape"));
  const std::optional<ObjectShape> s = objectShapeFromString(shape);
  if (!s) throw Error(where + ".shape \"" + shape + "\" is not one of sphere, cylinder, cube, irregular, flat");
  t.shape = *s;
  return t;
}

EndEffector endEffector(const std::string& name, const YAML::Node& node, const std::string& where) {
  if (!node.IsMap()) yaml::fail(where, "expected a map");
  if (node["max_object_size_mm"])  // the removed key, named with its replacement
    yaml::fail(yaml::child(where, "max_object_size_mm"),
               "was replaced by size_ratio (Fig. 6.13; README.md \"Grasp-success model\")");
  yaml::onlyKeys(node, where, {"hand_width_m", "finger_length_m", "multi_object_rate", "size_ratio", "object_factor"});
  EndEffector ee;
  ee.name = name;
  ee.hand_width_m = number(node, where, "hand_width_m");
  ee.finger_length_m = number(node, where, "finger_length_m");
  yaml::read(node, where, "multi_object_rate", &ee.multi_object_rate);
  ee.size_ratio = breakpoints(node, where, "size_ratio");
  const std::string factors_key = yaml::child(where, "object_factor");
  for (const auto& f : map(node, where, "object_factor")) {
    const std::string type = yaml::text(f.first, factors_key);
    ee.object_factor[type] = yaml::number(f.second, yaml::child(factors_key, type));
  }
  return ee;
}

GraspModel parse(const YAML::Node& root) {
  yaml::onlyKeys(root, "",
                 {"pile_alone", "supported", "shape_factor", "orientation", "single_object", "heavy_mass_g",
                  "probability_tolerance", "object_types", "end_effectors"});
  GraspModel m;

  const YAML::Node pile = map(root, "", "pile_alone");
  yaml::onlyKeys(pile, "pile_alone", {"log_cardinality", "intercepts"});
  m.log_cardinality = number(pile, "pile_alone", "log_cardinality");
  const YAML::Node intercepts = yaml::required(pile, "pile_alone", "intercepts");
  if (!intercepts.IsSequence() || intercepts.size() == 0)
    yaml::fail("pile_alone.intercepts", "expected a non-empty list of [mass_g, intercept] pairs");
  for (std::size_t i = 0; i < intercepts.size(); ++i) {
    const std::vector<double> v = yaml::numbers(intercepts[i], yaml::item("pile_alone.intercepts", i), 2);
    m.pile_curves.push_back({v[0], v[1]});
  }

  const YAML::Node sup = map(root, "", "supported");
  yaml::onlyKeys(sup, "supported", {"min_cardinality", "by_mass"});
  m.min_supported_cardinality =
      static_cast<int>(yaml::integer(yaml::required(sup, "supported", "min_cardinality"), "supported.min_cardinality"));
  const YAML::Node by_mass = yaml::required(sup, "supported", "by_mass");
  if (!by_mass.IsSequence() || by_mass.size() == 0)
    yaml::fail("supported.by_mass", "expected a non-empty list of {mass_g, by_angle}");
  for (std::size_t i = 0; i < by_mass.size(); ++i) {
    const std::string where = yaml::item("supported.by_mass", i);
    if (!by_mass[i].IsMap()) yaml::fail(where, "expected a map");
    yaml::onlyKeys(by_mass[i], where, {"mass_g", "by_angle"});
    m.support_curves.push_back({number(by_mass[i], where, "mass_g"), breakpoints(by_mass[i], where, "by_angle")});
  }

  m.shape_factor = perShape(root, "", "shape_factor");

  const YAML::Node orient = map(root, "", "orientation");
  yaml::onlyKeys(orient, "orientation",
                 {"full_alpha_deg", "full_beta_deg", "max_alpha_deg", "max_beta_deg", "off_axis_factor"});
  m.orientation.full_alpha_deg = number(orient, "orientation", "full_alpha_deg");
  m.orientation.full_beta_deg = number(orient, "orientation", "full_beta_deg");
  m.orientation.max_alpha_deg = number(orient, "orientation", "max_alpha_deg");
  m.orientation.max_beta_deg = number(orient, "orientation", "max_beta_deg");
  m.orientation.off_axis_factor = perShape(orient, "orientation", "off_axis_factor");

  const YAML::Node single = map(root, "", "single_object");
  yaml::onlyKeys(single, "single_object", {"surface", "edge"});
  m.single_surface = number(single, "single_object", "surface");
  m.single_edge = number(single, "single_object", "edge");
  m.heavy_mass_g = number(root, "", "heavy_mass_g");
  m.probability_tolerance = number(root, "", "probability_tolerance");
  for (const auto& kv : map(root, "", "object_types")) {
    const std::string name = yaml::text(kv.first, "object_types");
    m.object_types[name] = objectType(name, kv.second, yaml::child("object_types", name));
  }
  for (const auto& kv : map(root, "", "end_effectors")) {
    const std::string name = yaml::text(kv.first, "end_effectors");
    m.end_effectors[name] = endEffector(name, kv.second, yaml::child("end_effectors", name));
  }
  return m;
}

}  // namespace

const char* toString(ObjectShape shape) {
  for (const auto& [s, name] : kShapes) {
    if (s == shape) return name;
  }
  return "unknown";
}

std::optional<ObjectShape> objectShapeFromString(const std::string& name) {
  for (const auto& [s, n] : kShapes) {
    if (name == n) return s;
  }
  return std::nullopt;
}

double PiecewiseLinear::operator()(double x) const {
  if (points.empty()) return 0.0;
  if (x <= points.front().first) return points.front().second;
  if (x >= points.back().first) return points.back().second;
  const auto hi = std::upper_bound(points.begin(), points.end(), x,
                                   [](double v, const std::pair<double, double>& p) { return v < p.first; });
  const auto lo = hi - 1;
  const double t = (x - lo->first) / (hi->first - lo->first);
  return lo->second + t * (hi->second - lo->second);
}

const ObjectType* GraspModel::objectType(const std::string& name) const {
  const auto it = object_types.find(name);
  return it == object_types.end() ? nullptr : &it->second;
}

const EndEffector* GraspModel::endEffector(const std::string& name) const {
  const auto it = end_effectors.find(name);
  return it == end_effectors.end() ? nullptr : &it->second;
}

double GraspModel::pileAlone(const ObjectType& type, int cardinality) const {
  if (cardinality < 1) return 0.0;
  const double ln_n = std::log(static_cast<double>(cardinality));
  return std::clamp(byMass(pile_curves, type.mass_g,
                           [&](const PileCurve& c) { return sigmoid(c.intercept + log_cardinality * ln_n); }),
                    0.0, 1.0);
}

double GraspModel::supported(const ObjectType& type, double corner_angle_deg, int cardinality) const {
  const double alone = pileAlone(type, cardinality);
  // Below the smallest pile the thesis grasped beside walls there is no evidence that the
  // wall helps: the pile counts as alone.
  if (cardinality < min_supported_cardinality) return alone;
  const double g =
      byMass(support_curves, type.mass_g, [&](const SupportCurve& c) { return c.by_angle(corner_angle_deg); });
  // Constraining the pile's expansion never hurts (Hypothesis 3, Fig. 6.9).
  return std::clamp(std::max(g, alone), 0.0, 1.0);
}

double GraspModel::shapeFactor(ObjectShape shape) const {
  const auto it = shape_factor.find(shape);
  return it == shape_factor.end() ? 0.0 : it->second;
}

double GraspModel::orientationFactor(ObjectShape shape, double alpha_deg, double beta_deg) const {
  const OrientationEffect& o = orientation;
  const double a = std::abs(alpha_deg);
  const double b = std::abs(beta_deg);
  if (!std::isfinite(a) || !std::isfinite(b)) return 0.0;
  // Outside the parametrizations Fig. 6.11 tried there is no evidence at all.
  constexpr double kSlack = 1e-9;
  if (a > o.max_alpha_deg + kSlack || b > o.max_beta_deg + kSlack) return 0.0;
  const auto it = o.off_axis_factor.find(shape);
  const double off = it == o.off_axis_factor.end() ? 0.0 : it->second;
  const double d = std::min(1.0, std::max(a / o.full_alpha_deg, b / o.full_beta_deg));
  return std::clamp(1.0 - (1.0 - off) * d, 0.0, 1.0);
}

double GraspModel::sizeFactor(const EndEffector& ee, const ObjectType& type) const {
  return std::clamp(ee.size_ratio(type.size_mm / (1000.0 * ee.hand_width_m)), 0.0, 1.0);
}

double GraspModel::endEffectorFactor(const EndEffector& ee, const ObjectType& type) const {
  const auto it = ee.object_factor.find(type.name);
  // An end-effector without a factor for a type has no evidence of grasping it at all.
  return it == ee.object_factor.end() ? 0.0 : it->second;
}

bool GraspModel::canGrasp(const EndEffector& ee, const ObjectType& type) const {
  return endEffectorFactor(ee, type) > 0.0 && sizeFactor(ee, type) > 0.0;
}

double GraspModel::probability(const EndEffector& ee, const ObjectType& type, const GraspSituation& s) const {
  const double f = endEffectorFactor(ee, type) * sizeFactor(ee, type);
  double p = 0.0;
  switch (s.ec) {
    case GraspEc::kPileAlone:
    case GraspEc::kSupported: {
      const double base = s.ec == GraspEc::kPileAlone ? pileAlone(type, s.cardinality)
                                                      : supported(type, s.corner_angle_deg, s.cardinality);
      const double alpha = s.ec == GraspEc::kSupported ? s.alpha_deg : 0.0;
      p = base * shapeFactor(type.shape) * orientationFactor(type.shape, alpha, s.beta_deg) * f;
      break;
    }
    // Sec. 6.1's shape, mass and orientation findings are about piles; single-object grasps
    // keep only what says whether the end-effector can hold the object at all.
    case GraspEc::kSurface: p = single_surface * f; break;
    case GraspEc::kEdge: p = single_edge * f; break;
  }
  return std::clamp(p, 0.0, 1.0);
}

Status validate(const GraspModel& model) {
  if (!std::isfinite(model.log_cardinality) || model.log_cardinality < 0.0)
    return Status::fail("pile_alone.log_cardinality must be >= 0 (Hypothesis 1: success grows with the pile)");
  if (auto e = checkMasses(model.pile_curves, "pile_alone.intercepts"); !e.empty()) return Status::fail(e);
  for (std::size_t i = 0; i < model.pile_curves.size(); ++i) {
    if (!std::isfinite(model.pile_curves[i].intercept))
      return Status::fail("pile_alone.intercepts[" + std::to_string(i) + "] intercept is not finite");
  }
  if (model.min_supported_cardinality < 1) return Status::fail("supported.min_cardinality must be >= 1");
  if (auto e = checkMasses(model.support_curves, "supported.by_mass"); !e.empty()) return Status::fail(e);
  for (std::size_t i = 0; i < model.support_curves.size(); ++i) {
    const std::string key = "supported.by_mass[" + std::to_string(i) + "].by_angle";
    if (auto e = checkCurve(model.support_curves[i].by_angle, key); !e.empty()) return Status::fail(e);
  }
  for (const auto& [shape, name] : kShapes) {
    const auto s = model.shape_factor.find(shape);
    if (s == model.shape_factor.end() || !inUnit(s->second))
      return Status::fail(std::string("shape_factor.") + name + " must be in [0, 1]");
    const auto o = model.orientation.off_axis_factor.find(shape);
    if (o == model.orientation.off_axis_factor.end() || !inUnit(o->second))
      return Status::fail(std::string("orientation.off_axis_factor.") + name + " must be in [0, 1]");
  }
  const OrientationEffect& o = model.orientation;
  if (!std::isfinite(o.full_alpha_deg) || o.full_alpha_deg <= 0.0)
    return Status::fail("orientation.full_alpha_deg must be > 0");
  if (!std::isfinite(o.full_beta_deg) || o.full_beta_deg <= 0.0)
    return Status::fail("orientation.full_beta_deg must be > 0");
  if (!std::isfinite(o.max_alpha_deg) || o.max_alpha_deg < o.full_alpha_deg)
    return Status::fail("orientation.max_alpha_deg must be >= orientation.full_alpha_deg");
  if (!std::isfinite(o.max_beta_deg) || o.max_beta_deg < o.full_beta_deg)
    return Status::fail("orientation.max_beta_deg must be >= orientation.full_beta_deg");
  if (!inUnit(model.single_surface)) return Status::fail("single_object.surface must be in [0, 1]");
  if (!inUnit(model.single_edge)) return Status::fail("single_object.edge must be in [0, 1]");
  if (!std::isfinite(model.heavy_mass_g) || model.heavy_mass_g <= 0.0) return Status::fail("heavy_mass_g must be > 0");
  if (!std::isfinite(model.probability_tolerance) || model.probability_tolerance < 0.0 ||
      model.probability_tolerance >= 1.0)
    return Status::fail("probability_tolerance must be in [0, 1)");
  if (model.object_types.empty()) return Status::fail("object_types is empty");
  for (const auto& [name, t] : model.object_types) {
    if (!std::isfinite(t.mass_g) || t.mass_g <= 0.0)
      return Status::fail("object_types." + name + ".mass_g must be > 0");
    if (!std::isfinite(t.size_mm) || t.size_mm <= 0.0)
      return Status::fail("object_types." + name + ".size_mm must be > 0");
  }
  if (model.end_effectors.empty()) return Status::fail("end_effectors is empty");
  for (const auto& [name, ee] : model.end_effectors) {
    const std::string key = "end_effectors." + name;
    if (!std::isfinite(ee.hand_width_m) || ee.hand_width_m <= 0.0)
      return Status::fail(key + ".hand_width_m must be > 0");
    if (!std::isfinite(ee.finger_length_m) || ee.finger_length_m <= 0.0) {
      return Status::fail(key + ".finger_length_m must be > 0");
    }
    if (!inUnit(ee.multi_object_rate)) return Status::fail(key + ".multi_object_rate must be in [0, 1]");
    if (auto e = checkCurve(ee.size_ratio, key + ".size_ratio"); !e.empty()) return Status::fail(e);
    for (const auto& [type, f] : ee.object_factor) {
      if (!model.object_types.count(type))
        return Status::fail(key + ".object_factor." + type + " names an unknown object type");
      if (!inUnit(f)) return Status::fail(key + ".object_factor." + type + " must be in [0, 1]");
    }
  }
  return Status::ok();
}

Result<GraspModel> parseGraspModel(const std::string& yaml_text, const std::string& source_name) {
  using R = Result<GraspModel>;
  YAML::Node root;
  try {
    root = yaml::load(yaml_text, source_name + ": YAML syntax error");
  } catch (const Error& e) {
    return R::fail(e.what());
  }
  if (!root.IsMap()) return R::fail(source_name + ": top level must be a map");
  GraspModel m;
  try {
    m = parse(root);
  } catch (const Error& e) {
    return R::fail(source_name + ": " + e.what());
  } catch (const YAML::Exception& e) {
    return R::fail(source_name + ": (document) has an unexpected structure: " + e.what());
  }
  if (Status v = validate(m); !v) return R::fail(source_name + ": " + v.error());
  return R::ok(std::move(m));
}

Result<GraspModel> loadGraspModel(const std::string& path) {
  const Result<std::string> text = readFile(path);
  if (!text) return Result<GraspModel>::fail(text.error());
  return parseGraspModel(*text, path);
}

}  // namespace ece::grasp
