#include "services/grasp_planner/grasp_model.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

namespace ece::grasp {

namespace {

constexpr std::array<std::pair<ObjectShape, const char*>, 5> kShapes = {{
    {ObjectShape::Sphere, "sphere"},
    {ObjectShape::Cylinder, "cylinder"},
    {ObjectShape::Cube, "cube"},
    {ObjectShape::Irregular, "irregular"},
    {ObjectShape::Flat, "flat"},
}};

// YAML access that reports the dotted key path of the first problem.
struct Reader {
  std::string source;
  std::string error;

  bool fail(const std::string& key, const std::string& what) {
    if (error.empty()) error = source + ": " + key + " " + what;
    return false;
  }
  bool number(const YAML::Node& parent, const char* name, const std::string& path, double& out, bool required = true) {
    const YAML::Node n = parent[name];
    const std::string key = path.empty() ? name : path + "." + name;
    if (!n) return required ? fail(key, "is missing") : true;
    try {
      out = n.as<double>();
    } catch (const YAML::Exception&) {
      return fail(key, "is not a number");
    }
    if (!std::isfinite(out)) return fail(key, "is not finite");
    return true;
  }
  bool breakpoints(const YAML::Node& parent, const char* name, PiecewiseLinear& out) {
    const YAML::Node n = parent[name];
    if (!n) return fail(name, "is missing");
    if (!n.IsSequence() || n.size() == 0) return fail(name, "must be a non-empty list of [x, probability] pairs");
    out.points.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string key = std::string(name) + "[" + std::to_string(i) + "]";
      if (!n[i].IsSequence() || n[i].size() != 2) return fail(key, "must be a [x, probability] pair");
      try {
        out.points.emplace_back(n[i][0].as<double>(), n[i][1].as<double>());
      } catch (const YAML::Exception&) {
        return fail(key, "is not a pair of numbers");
      }
    }
    return true;
  }
};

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

std::string validate(const GraspModel& model) {
  if (auto e = checkCurve(model.pile_alone, "pile_alone"); !e.empty()) return e;
  if (auto e = checkCurve(model.supported_by_angle, "supported_by_angle"); !e.empty()) return e;
  if (!inUnit(model.single_surface)) return "single_object.surface must be in [0, 1]";
  if (!inUnit(model.single_edge)) return "single_object.edge must be in [0, 1]";
  if (!std::isfinite(model.heavy_mass_g) || model.heavy_mass_g <= 0.0) return "heavy_mass_g must be > 0";
  if (model.object_types.empty()) return "object_types is empty";
  for (const auto& [name, t] : model.object_types) {
    if (!std::isfinite(t.mass_g) || t.mass_g <= 0.0) return "object_types." + name + ".mass_g must be > 0";
    if (!std::isfinite(t.size_mm) || t.size_mm <= 0.0) return "object_types." + name + ".size_mm must be > 0";
  }
  if (model.end_effectors.empty()) return "end_effectors is empty";
  for (const auto& [name, ee] : model.end_effectors) {
    const std::string key = "end_effectors." + name;
    if (!std::isfinite(ee.hand_width_m) || ee.hand_width_m <= 0.0) return key + ".hand_width_m must be > 0";
    if (!std::isfinite(ee.finger_length_m) || ee.finger_length_m <= 0.0) return key + ".finger_length_m must be > 0";
    if (!std::isfinite(ee.max_object_size_mm) || ee.max_object_size_mm < 0.0) return key + ".max_object_size_mm must be >= 0";
    if (!inUnit(ee.multi_object_rate)) return key + ".multi_object_rate must be in [0, 1]";
    for (const auto& [type, f] : ee.object_factor) {
      if (!model.object_types.count(type)) return key + ".object_factor." + type + " names an unknown object type";
      if (!inUnit(f)) return key + ".object_factor." + type + " must be in [0, 1]";
    }
  }
  return {};
}

GraspModelLoad parseGraspModel(const std::string& yaml_text, const std::string& source_name) {
  GraspModelLoad out;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    out.error = source_name + ": YAML syntax error: " + e.what();
    return out;
  }
  if (!root.IsMap()) {
    out.error = source_name + ": top level must be a map";
    return out;
  }
  Reader r{source_name, {}};
  GraspModel m;
  try {
    r.breakpoints(root, "pile_alone", m.pile_alone);
    r.breakpoints(root, "supported_by_angle", m.supported_by_angle);
    const YAML::Node single = root["single_object"];
    if (!single || !single.IsMap()) {
      r.fail("single_object", "is missing");
    } else {
      r.number(single, "surface", "single_object", m.single_surface);
      r.number(single, "edge", "single_object", m.single_edge);
    }
    r.number(root, "heavy_mass_g", "", m.heavy_mass_g);
    const YAML::Node types = root["object_types"];
    if (!types || !types.IsMap()) {
      r.fail("object_types", "is missing or not a map");
    } else {
      for (const auto& kv : types) {
        ObjectType t;
        t.name = kv.first.as<std::string>();
        const std::string path = "object_types." + t.name;
        r.number(kv.second, "mass_g", path, t.mass_g);
        r.number(kv.second, "size_mm", path, t.size_mm);
        const YAML::Node shape = kv.second["shape"];
        if (!shape) {
          r.fail(path + ".shape", "is missing");
        } else if (auto s = objectShapeFromString(shape.as<std::string>())) {
          t.shape = *s;
        } else {
          r.fail(path + ".shape", "\"" + shape.as<std::string>() + "\" is not one of sphere, cylinder, cube, irregular, flat");
        }
        m.object_types[t.name] = t;
      }
    }
    const YAML::Node ees = root["end_effectors"];
    if (!ees || !ees.IsMap()) {
      r.fail("end_effectors", "is missing or not a map");
    } else {
      for (const auto& kv : ees) {
        EndEffector ee;
        ee.name = kv.first.as<std::string>();
        const std::string path = "end_effectors." + ee.name;
        r.number(kv.second, "hand_width_m", path, ee.hand_width_m);
        r.number(kv.second, "finger_length_m", path, ee.finger_length_m);
        r.number(kv.second, "max_object_size_mm", path, ee.max_object_size_mm, false);
        r.number(kv.second, "multi_object_rate", path, ee.multi_object_rate, false);
        const YAML::Node factors = kv.second["object_factor"];
        if (!factors || !factors.IsMap()) {
          r.fail(path + ".object_factor", "is missing or not a map");
        } else {
          for (const auto& f : factors) {
            const std::string type = f.first.as<std::string>();
            double v = 0.0;
            r.number(factors, type.c_str(), path + ".object_factor", v);
            ee.object_factor[type] = v;
          }
        }
        m.end_effectors[ee.name] = ee;
      }
    }
  } catch (const YAML::Exception& e) {
    r.fail("(document)", std::string("has an unexpected structure: ") + e.what());
  }
  if (!r.error.empty()) {
    out.error = r.error;
    return out;
  }
  if (auto e = validate(m); !e.empty()) {
    out.error = source_name + ": " + e;
    return out;
  }
  out.model = std::move(m);
  return out;
}

GraspModelLoad loadGraspModel(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    GraspModelLoad out;
    out.error = path + ": cannot open file";
    return out;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parseGraspModel(ss.str(), path);
}

}  // namespace ece::grasp
