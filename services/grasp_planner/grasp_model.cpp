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

// A map-valued key, e.g. object_types; ece::Error naming it otherwise.
YAML::Node map(const YAML::Node& parent, const std::string& where, const char* key) {
  const YAML::Node n = yaml::required(parent, where, key);
  if (!n.IsMap()) yaml::fail(yaml::child(where, key), "expected a map");
  return n;
}

double number(const YAML::Node& parent, const std::string& where, const char* key) {
  return yaml::number(yaml::required(parent, where, key), yaml::child(where, key));
}

PiecewiseLinear breakpoints(const YAML::Node& root, const char* key) {
  const YAML::Node n = yaml::required(root, "", key);
  if (!n.IsSequence() || n.size() == 0) yaml::fail(key, "expected a non-empty list of [x, probability] pairs");
  PiecewiseLinear f;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::vector<double> xy = yaml::numbers(n[i], yaml::item(key, i), 2);
    f.points.emplace_back(xy[0], xy[1]);
  }
  return f;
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
  EndEffector ee;
  ee.name = name;
  ee.hand_width_m = number(node, where, "hand_width_m");
  ee.finger_length_m = number(node, where, "finger_length_m");
  yaml::read(node, where, "max_object_size_mm", &ee.max_object_size_mm);
  yaml::read(node, where, "multi_object_rate", &ee.multi_object_rate);
  const std::string factors_key = yaml::child(where, "object_factor");
  for (const auto& f : map(node, where, "object_factor")) {
    const std::string type = yaml::text(f.first, factors_key);
    ee.object_factor[type] = yaml::number(f.second, yaml::child(factors_key, type));
  }
  return ee;
}

GraspModel parse(const YAML::Node& root) {
  GraspModel m;
  m.pile_alone = breakpoints(root, "pile_alone");
  m.supported_by_angle = breakpoints(root, "supported_by_angle");
  const YAML::Node single = map(root, "", "single_object");
  m.single_surface = number(single, "single_object", "surface");
  m.single_edge = number(single, "single_object", "edge");
  m.heavy_mass_g = number(root, "", "heavy_mass_g");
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

double GraspModel::objectFactor(const EndEffector& ee, const ObjectType& type) const {
  if (ee.max_object_size_mm > 0.0 && type.size_mm > ee.max_object_size_mm) return 0.0;
  const auto it = ee.object_factor.find(type.name);
  // An end-effector without a factor for a type has no evidence of grasping it at all.
  return it == ee.object_factor.end() ? 0.0 : it->second;
}

double GraspModel::pileAlone(int cardinality) const { return std::clamp(pile_alone(cardinality), 0.0, 1.0); }

double GraspModel::supported(double corner_angle_deg, int cardinality) const {
  // Constraining the pile's expansion never hurts (Hypothesis 3, Fig. 6.9).
  return std::clamp(std::max(supported_by_angle(corner_angle_deg), pileAlone(cardinality)), 0.0, 1.0);
}

Status validate(const GraspModel& model) {
  if (auto e = checkCurve(model.pile_alone, "pile_alone"); !e.empty()) return Status::fail(e);
  if (auto e = checkCurve(model.supported_by_angle, "supported_by_angle"); !e.empty()) return Status::fail(e);
  if (!inUnit(model.single_surface)) return Status::fail("single_object.surface must be in [0, 1]");
  if (!inUnit(model.single_edge)) return Status::fail("single_object.edge must be in [0, 1]");
  if (!std::isfinite(model.heavy_mass_g) || model.heavy_mass_g <= 0.0) return Status::fail("heavy_mass_g must be > 0");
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
    if (!std::isfinite(ee.max_object_size_mm) || ee.max_object_size_mm < 0.0) {
      return Status::fail(key + ".max_object_size_mm must be >= 0");
    }
    if (!inUnit(ee.multi_object_rate)) return Status::fail(key + ".multi_object_rate must be in [0, 1]");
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
