#include "common/core/yaml.hpp"

#include <algorithm>

#include "common/core/pose.hpp"

#include <cmath>
#include <limits>

namespace ece::yaml {

namespace {
std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a map";
  return "nothing";
}
}  // namespace

void fail(const std::string& where, const std::string& what) {
  throw Error(where.empty() ? what : where + ": " + what);
}

std::string child(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }
std::string item(const std::string& where, std::size_t i) { return where + "[" + std::to_string(i) + "]"; }

void onlyKeys(const YAML::Node& node, const std::string& where, const std::vector<std::string>& known) {
  if (!node || node.IsNull()) return;
  if (!node.IsMap()) fail(where, "expected a map");
  for (const auto& kv : node) {
    const std::string key = text(kv.first, where);
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    fail(child(where, key), "unknown key (known: " + list + ")");
  }
}

YAML::Node loadFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(path + ": cannot read file");
  } catch (const YAML::Exception& e) {
    throw Error(path + ": " + e.what());
  }
}

YAML::Node load(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(source + ": " + e.what());
  }
}

double number(const YAML::Node& node, const std::string& where) {
  if (!node || !node.IsScalar()) fail(where, "expected a number, got " + shown(node));
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, "expected a number, got " + shown(node));
  }
  if (!std::isfinite(v)) fail(where, "expected a finite number, got " + shown(node));
  return v;
}

long integer(const YAML::Node& node, const std::string& where) {
  if (!node || !node.IsScalar()) fail(where, "expected an integer, got " + shown(node));
  try {
    return node.as<long>();
  } catch (const YAML::Exception&) {
    fail(where, "expected an integer, got " + shown(node));
  }
}

bool boolean(const YAML::Node& node, const std::string& where) {
  if (!node || !node.IsScalar()) fail(where, "expected true or false, got " + shown(node));
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(where, "expected true or false, got " + shown(node));
  }
}

std::string text(const YAML::Node& node, const std::string& where) {
  if (!node || !node.IsScalar()) fail(where, "expected a string, got " + shown(node));
  return node.Scalar();
}

std::vector<double> numbers(const YAML::Node& node, const std::string& where, int size) {
  if (!node || !node.IsSequence()) fail(where, "expected a list of numbers, got " + shown(node));
  if (size >= 0 && node.size() != static_cast<std::size_t>(size)) {
    fail(where, "expected " + std::to_string(size) + " numbers, got " + std::to_string(node.size()));
  }
  std::vector<double> v;
  for (std::size_t i = 0; i < node.size(); ++i) v.push_back(number(node[i], item(where, i)));
  return v;
}

Eigen::VectorXd vector(const YAML::Node& node, const std::string& where, int size) {
  const std::vector<double> v = numbers(node, where, size);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::Vector3d vector3(const YAML::Node& node, const std::string& where) { return vector(node, where, 3); }

std::vector<std::string> texts(const YAML::Node& node, const std::string& where) {
  if (!node || !node.IsSequence()) fail(where, "expected a list of strings, got " + shown(node));
  std::vector<std::string> v;
  for (std::size_t i = 0; i < node.size(); ++i) v.push_back(text(node[i], item(where, i)));
  return v;
}

bool read(const YAML::Node& parent, const std::string& where, const char* key, double* out) {
  const YAML::Node n = parent[key];
  if (!n) return false;
  *out = number(n, child(where, key));
  return true;
}

bool read(const YAML::Node& parent, const std::string& where, const char* key, int* out) {
  const YAML::Node n = parent[key];
  if (!n) return false;
  const long v = integer(n, child(where, key));
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    fail(child(where, key), "integer " + std::to_string(v) + " is out of range");
  }
  *out = static_cast<int>(v);
  return true;
}

bool read(const YAML::Node& parent, const std::string& where, const char* key, bool* out) {
  const YAML::Node n = parent[key];
  if (!n) return false;
  *out = boolean(n, child(where, key));
  return true;
}

bool read(const YAML::Node& parent, const std::string& where, const char* key, std::vector<double>* out) {
  const YAML::Node n = parent[key];
  if (!n) return false;
  *out = numbers(n, child(where, key));
  return true;
}

YAML::Node section(const YAML::Node& parent, const std::string& where, const char* key) {
  const YAML::Node n = parent[key];
  if (!n || n.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!n.IsMap()) fail(child(where, key), "expected a map");
  return n;
}

bool read(const YAML::Node& parent, const std::string& where, const char* key, std::string* out) {
  const YAML::Node n = parent[key];
  if (!n) return false;
  *out = text(n, child(where, key));
  return true;
}

YAML::Node required(const YAML::Node& parent, const std::string& where, const char* key) {
  if (!parent || !parent.IsMap()) fail(where, "expected a map, got " + shown(parent));
  YAML::Node n = parent[key];
  if (!n) fail(child(where, key), "missing");
  return n;
}

Eigen::Isometry3d pose(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap())
    fail(where, "expected {xyz: [..], rpy_deg: [..]}, {xyz: [..], quat_wxyz: [..]} or {xyz: [..], look_at: [..]}");
  constexpr double kPi = 3.14159265358979323846;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (n["xyz"]) X.translation() = vector3(n["xyz"], child(where, "xyz"));
  if (n["rpy_deg"]) {
    X.linear() = rotationFromRpy(vector3(n["rpy_deg"], child(where, "rpy_deg")) * kPi / 180);
  } else if (n["quat_wxyz"]) {
    const std::vector<double> q = numbers(n["quat_wxyz"], child(where, "quat_wxyz"), 4);
    Eigen::Quaterniond qq(q[0], q[1], q[2], q[3]);
    if (qq.norm() < 1e-9) fail(child(where, "quat_wxyz"), "zero quaternion");
    X.linear() = qq.normalized().toRotationMatrix();
  } else if (n["look_at"]) {
    const Eigen::Vector3d target = vector3(n["look_at"], child(where, "look_at"));
    if ((target - X.translation()).norm() < 1e-9) fail(child(where, "look_at"), "equals xyz: no viewing direction");
    const Eigen::Vector3d z = (target - X.translation()).normalized();
    Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
    if (x.norm() < 1e-6) x = z.cross(Eigen::Vector3d::UnitY());
    x.normalize();
    X.linear().col(0) = x;
    X.linear().col(1) = z.cross(x);
    X.linear().col(2) = z;
  }
  return X;
}

}  // namespace ece::yaml
