#include "common/robot/robot_model.hpp"

#include "common/core/file.hpp"
#include "common/core/format.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>

namespace ece::robot {
namespace {

// Beyond this (m or rad) a length or limit is nonsense, and forward kinematics would
// overflow or lose every digit that matters.
constexpr double kMaxMagnitude = 1e6;

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return X;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string formatVector(std::initializer_list<double> v) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : " ") + formatNumber(x);
  return out;
}

// ---- before urdfdom: sizes and numbers, on the XML ------------------------------------

// The numeric attributes of the elements inside <link> and <joint>.
const std::map<std::string, std::vector<const char*>>& numericAttributes() {
  static const std::map<std::string, std::vector<const char*>> attributes = {
      {"origin", {"xyz", "rpy"}},
      {"axis", {"xyz"}},
      {"limit", {"lower", "upper", "effort", "velocity"}},
      {"dynamics", {"damping", "friction"}},
      {"safety_controller", {"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"}},
      {"calibration", {"rising", "falling", "reference_position"}},
      {"mimic", {"multiplier", "offset"}},
      {"mass", {"value"}},
      {"inertia", {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}},
      {"box", {"size"}},
      {"sphere", {"radius"}},
      {"cylinder", {"radius", "length"}},
      {"mesh", {"scale"}},
  };
  return attributes;
}

// False when a number in `text` is NaN or infinite, including overflow ("1e999"): urdfdom
// drops the enclosing <collision> or <inertial> for some of these and loads the rest.
// Tokens that are not numbers are left to urdfdom, which rejects them.
bool numbersFinite(const char* text) {
  for (const char* p = text; *p != '\0';) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) {
      ++p;
      continue;
    }
    if (!std::isfinite(v)) return false;
    p = end;
  }
  return true;
}

void checkNumbers(const tinyxml2::XMLElement& parent, const std::string& where) {
  for (const tinyxml2::XMLElement* e = parent.FirstChildElement(); e; e = e->NextSiblingElement()) {
    const auto it = numericAttributes().find(e->Name());
    if (it != numericAttributes().end()) {
      for (const char* attribute : it->second) {
        const char* text = e->Attribute(attribute);
        if (text && !numbersFinite(text)) {
          throw Error(where + ": " + e->Name() + " " + attribute + " is not finite (" + text + ")");
        }
      }
    }
    checkNumbers(*e, where);
  }
}

std::string nameOf(const tinyxml2::XMLElement& e) {
  const char* name = e.Attribute("name");
  return name ? name : "";
}

// Element counts (before urdfdom builds anything) and every number of every link and joint.
void prescan(const std::string& urdf_xml, const UrdfOptions& limits) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(urdf_xml.c_str(), urdf_xml.size()) != tinyxml2::XML_SUCCESS) {
    throw Error(std::string("URDF does not parse: ") + (doc.ErrorStr() ? doc.ErrorStr() : "not XML"));
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw Error("URDF has no <robot> element");
  int links = 0, joints = 0;
  for (const auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) ++links;
  for (const auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) ++joints;
  if (limits.max_joints > 0 && joints > limits.max_joints) {
    throw Error("robot has " + std::to_string(joints) +
                " joints, more than max_joints = " + std::to_string(limits.max_joints));
  }
  if (limits.max_links > 0 && links > limits.max_links) {
    throw Error("robot has " + std::to_string(links) +
                " links, more than max_links = " + std::to_string(limits.max_links));
  }
  for (const auto* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
    const std::string where = "link '" + nameOf(*link) + "'";
    std::map<std::string, int> count;  // collision 0, collision 1, ... as in the error messages below
    for (const auto* e = link->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string kind = e->Name();
      if (kind == "collision" || kind == "visual") {
        checkNumbers(*e, where + " " + kind + " " + std::to_string(count[kind]++));
      } else {
        checkNumbers(*e, where + " " + kind);
      }
    }
  }
  for (const auto* joint = robot->FirstChildElement("joint"); joint; joint = joint->NextSiblingElement("joint")) {
    checkNumbers(*joint, "joint '" + nameOf(*joint) + "'");
  }
}

// ---- after urdfdom: what it accepts but the model must not ----------------------------

void checkPose(const urdf::Pose& pose, const std::string& where) {
  const urdf::Vector3& p = pose.position;
  if (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) > kMaxMagnitude) {
    throw Error(where + ": origin xyz " + formatVector({p.x, p.y, p.z}) + " is beyond " + formatNumber(kMaxMagnitude) +
                " m");
  }
}

// Visual geometry is only checked for what urdfdom parses (its meshes are never loaded).
void checkGeometry(const urdf::Geometry& geometry, const std::string& where, bool collision) {
  auto check = [&where](const std::string& what, std::initializer_list<double> v) {
    for (double x : v) {
      if (!(x > 0)) throw Error(where + ": " + what + " " + formatVector(v) + " is not positive");
      if (x > kMaxMagnitude) {
        throw Error(where + ": " + what + " " + formatVector(v) + " is beyond " + formatNumber(kMaxMagnitude) + " m");
      }
    }
  };
  switch (geometry.type) {
    case urdf::Geometry::SPHERE: check("sphere radius", {static_cast<const urdf::Sphere&>(geometry).radius}); break;
    case urdf::Geometry::BOX: {
      const urdf::Vector3& d = static_cast<const urdf::Box&>(geometry).dim;
      check("box size", {d.x, d.y, d.z});
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      check("cylinder radius", {c.radius});
      check("cylinder length", {c.length});
      break;
    }
    case urdf::Geometry::MESH: {
      if (!collision) break;
      const urdf::Vector3& s = static_cast<const urdf::Mesh&>(geometry).scale;
      // Negative entries mirror the mesh (left / right parts from one file): allowed.
      for (double x : {s.x, s.y, s.z}) {
        if (!(std::abs(x) > 0))
          throw Error(where + ": mesh scale " + formatVector({s.x, s.y, s.z}) + " has a zero entry");
        if (std::abs(x) > kMaxMagnitude) {
          throw Error(where + ": mesh scale " + formatVector({s.x, s.y, s.z}) + " is beyond " +
                      formatNumber(kMaxMagnitude));
        }
      }
      break;
    }
    default: break;
  }
}

void checkLink(const urdf::Link& link) {
  const std::string where = "link '" + link.name + "'";
  for (std::size_t i = 0; i < link.collision_array.size(); ++i) {
    const auto& c = link.collision_array[i];
    const std::string w = where + " collision " + std::to_string(i);
    checkPose(c->origin, w);
    if (c->geometry) checkGeometry(*c->geometry, w, true);
  }
  for (std::size_t i = 0; i < link.visual_array.size(); ++i) {
    const auto& v = link.visual_array[i];
    const std::string w = where + " visual " + std::to_string(i);
    checkPose(v->origin, w);
    if (v->geometry) checkGeometry(*v->geometry, w, false);
  }
  if (const auto& in = link.inertial) {
    const std::string w = where + " inertial";
    checkPose(in->origin, w);
    if (in->mass < 0) throw Error(w + ": mass " + formatNumber(in->mass) + " is negative");
    if (in->ixx < 0 || in->iyy < 0 || in->izz < 0) {
      throw Error(w + ": inertia diagonal " + formatVector({in->ixx, in->iyy, in->izz}) + " has a negative entry");
    }
  }
}

// Turns <collision> elements into shapes, reading each mesh file once per (file, scale).
// Sizes were checked by checkLink.
class ShapeLoader {
 public:
  explicit ShapeLoader(const UrdfOptions& options)
      : options_(options), package_paths_(packageSearchPaths(options.package_paths)) {}

  // `index` counts the link's <collision> elements, as checkLink's messages do.
  void load(const urdf::Collision* c, std::size_t index, Link* link, LinkLoadReport* report) {
    const std::string where = "link '" + link->name + "' collision " + std::to_string(index);
    if (!c || !c->geometry) {
      report->dropped.push_back("collision " + std::to_string(index) + ": no geometry");
      return;
    }
    CollisionShape out;
    out.X_LS = toIsometry(c->origin);
    switch (c->geometry->type) {
      case urdf::Geometry::SPHERE: {
        const auto& g = static_cast<const urdf::Sphere&>(*c->geometry);
        out.kind = CollisionShape::Kind::kSphere;
        out.size = Eigen::Vector3d(g.radius, 0, 0);
        ++report->spheres;
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& g = static_cast<const urdf::Box&>(*c->geometry);
        out.kind = CollisionShape::Kind::kBox;
        out.size = Eigen::Vector3d(g.dim.x, g.dim.y, g.dim.z);
        ++report->boxes;
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& g = static_cast<const urdf::Cylinder&>(*c->geometry);
        out.kind = endsWith(c->name, "capsule") ? CollisionShape::Kind::kCapsule : CollisionShape::Kind::kCylinder;
        out.size = Eigen::Vector3d(g.radius, g.length, 0);
        ++(out.kind == CollisionShape::Kind::kCapsule ? report->capsules : report->cylinders);
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& g = static_cast<const urdf::Mesh&>(*c->geometry);
        out.kind = CollisionShape::Kind::kMesh;
        out.size = Eigen::Vector3d(g.scale.x, g.scale.y, g.scale.z);
        out.mesh_filename = g.filename;
        out.mesh = mesh(g.filename, out.size, where);
        ++report->meshes;
        report->triangles += out.mesh->triangles.size();
        report->degenerate_triangles += out.mesh->degenerate_triangles;
        report->mesh_files.push_back(g.filename);
        break;
      }
      default:  // urdfdom knows no other geometry
        report->dropped.push_back("collision " + std::to_string(index) + ": unknown geometry type");
        return;
    }
    link->collision.push_back(std::move(out));
  }

 private:
  std::shared_ptr<const TriangleMesh> mesh(const std::string& filename, const Eigen::Vector3d& scale,
                                           const std::string& where) {
    const std::string prefix = where + ": mesh '" + filename + "': ";
    if (Status s = checkMeshFormat(filename); !s) throw Error(prefix + s.error());
    const Result<std::string> path = resolveMeshPath(filename, options_.base_dir, package_paths_);
    if (!path) throw Error(prefix + path.error());
    auto& cached = cache_[{*path, {scale.x(), scale.y(), scale.z()}}];
    if (!cached) {
      Result<TriangleMesh> m = loadMesh(*path, scale, options_.max_mesh_bytes);
      if (!m) throw Error(prefix + m.error());
      cached = std::make_shared<const TriangleMesh>(std::move(m).value());
    }
    return cached;
  }

  const UrdfOptions& options_;
  std::vector<std::string> package_paths_;
  std::map<std::pair<std::string, std::array<double, 3>>, std::shared_ptr<const TriangleMesh>> cache_;
};

std::string plural(std::size_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// "2 spheres, 1 mesh (300 triangles)" for the kinds present; `files` adds the mesh files.
std::string shapeCounts(const LinkLoadReport& r, bool files) {
  std::string out;
  auto add = [&out](std::size_t n, const std::string& one, const std::string& many) {
    if (n > 0) out += (out.empty() ? "" : ", ") + plural(n, one, many);
  };
  add(static_cast<std::size_t>(r.spheres), "sphere", "spheres");
  add(static_cast<std::size_t>(r.boxes), "box", "boxes");
  add(static_cast<std::size_t>(r.cylinders), "cylinder", "cylinders");
  add(static_cast<std::size_t>(r.capsules), "capsule", "capsules");
  if (r.meshes > 0) {
    add(static_cast<std::size_t>(r.meshes), "mesh", "meshes");
    out += " (" + plural(r.triangles, "triangle", "triangles");
    if (r.degenerate_triangles > 0) out += ", " + std::to_string(r.degenerate_triangles) + " of zero area skipped";
    if (files) {
      out += ":";
      for (std::size_t i = 0; i < r.mesh_files.size(); ++i) out += (i ? ", " : " ") + r.mesh_files[i];
    }
    out += ")";
  }
  return out;
}

// urdfdom reports why a document is rejected only through console_bridge, and it loads a
// link whose <collision>, <visual> or <inertial> it could not parse without them, saying so
// only there: capture the errors, and treat any as a failure.
class CaptureErrors : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && errors.size() < 3) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

urdf::ModelInterfaceSharedPtr parseCapturingErrors(const std::string& xml, std::string* error) {
  static std::mutex mutex;  // console_bridge's handler is process-global
  std::lock_guard<std::mutex> lock(mutex);
  CaptureErrors capture;
  console_bridge::useOutputHandler(&capture);
  auto model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  error->clear();
  for (const std::string& e : capture.errors) *error += (error->empty() ? "" : "; ") + e;
  return model;
}

}  // namespace

RobotModel RobotModel::fromUrdfFile(const std::string& path, const UrdfOptions& options) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && options.max_urdf_bytes > 0 && bytes > options.max_urdf_bytes) {
    throw Error("URDF file '" + path + "' is " + std::to_string(bytes) +
                " bytes, more than max_urdf_bytes = " + std::to_string(options.max_urdf_bytes));
  }
  auto text = readFile(path);
  if (!text) throw Error("cannot read URDF file '" + path + "': " + text.error());
  if (!options.base_dir.empty()) return fromUrdfString(*text, options);
  UrdfOptions with_dir = options;
  with_dir.base_dir = realDirectoryOf(path);
  return fromUrdfString(*text, with_dir);
}

RobotModel RobotModel::fromUrdfString(const std::string& urdf_xml, const UrdfOptions& options) {
  if (options.max_urdf_bytes > 0 && urdf_xml.size() > options.max_urdf_bytes) {
    throw Error("URDF is " + std::to_string(urdf_xml.size()) +
                " bytes, more than max_urdf_bytes = " + std::to_string(options.max_urdf_bytes));
  }
  if (urdf_xml.find("<robot") == std::string::npos) throw ece::Error("URDF has no <robot> element");
  prescan(urdf_xml, options);
  std::string parse_error;
  urdf::ModelInterfaceSharedPtr urdf_model = parseCapturingErrors(urdf_xml, &parse_error);
  if (!urdf_model || !parse_error.empty()) {
    throw ece::Error("URDF does not parse: " +
                     (parse_error.empty() ? std::string("urdfdom rejected it") : parse_error));
  }
  if (!urdf_model->getRoot()) throw ece::Error("URDF has no root link");

  RobotModel m;
  m.name_ = urdf_model->getName();
  ShapeLoader shapes(options);
  std::map<std::string, int> dof_of_joint;
  std::vector<std::pair<int, urdf::JointMimicSharedPtr>> mimics;

  // Depth-first traversal gives parents-before-children order and the q order.
  std::function<void(const urdf::LinkConstSharedPtr&, int)> visit = [&](const urdf::LinkConstSharedPtr& ul,
                                                                        int parent_joint) {
    checkLink(*ul);  // in traversal order, so the first bad element of the tree is named
    Link link;
    link.name = ul->name;
    link.parent_joint = parent_joint;
    LinkLoadReport report;
    report.link = ul->name;
    for (std::size_t i = 0; i < ul->collision_array.size(); ++i)
      shapes.load(ul->collision_array[i].get(), i, &link, &report);
    if (ul->collision_array.empty() && ul->collision) shapes.load(ul->collision.get(), 0, &link, &report);
    const int link_index = static_cast<int>(m.links_.size());
    m.links_.push_back(link);
    m.report_.links.push_back(std::move(report));
    if (parent_joint >= 0) m.joints_[static_cast<size_t>(parent_joint)].child_link = link_index;
    for (const auto& uj : ul->child_joints) {
      Joint j;
      j.name = uj->name;
      j.parent_link = link_index;
      j.X_PJ = toIsometry(uj->parent_to_joint_origin_transform);
      checkPose(uj->parent_to_joint_origin_transform, "joint '" + uj->name + "'");
      Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
      switch (uj->type) {
        case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
        case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
        default:
          throw ece::Error("joint '" + uj->name + "': type " +
                           (uj->type == urdf::Joint::FLOATING ? std::string("floating")
                            : uj->type == urdf::Joint::PLANAR ? std::string("planar")
                                                              : std::string("unknown")) +
                           " is not supported (only revolute, continuous, prismatic, fixed): the planners move a "
                           "robot whose base is fixed; fix the base to the world with a fixed joint");
      }
      if (j.type != JointType::kFixed) {
        // Scaled first: a finite axis of 1e308 has an infinite norm.
        const double scale = axis.cwiseAbs().maxCoeff();
        if (!(scale > 0) || (axis / scale).norm() < 1e-12) {
          throw ece::Error("joint '" + uj->name + "': axis " + formatVector({axis.x(), axis.y(), axis.z()}) +
                           " is zero");
        }
        j.axis = (axis / scale).normalized();
      }
      if ((j.type == JointType::kRevolute || j.type == JointType::kPrismatic) && uj->limits) {
        const double lo = uj->limits->lower, hi = uj->limits->upper;
        if (lo > hi) {
          throw ece::Error("joint '" + uj->name + "': limit lower " + formatNumber(lo) + " is greater than upper " +
                           formatNumber(hi));
        }
        if (std::max(std::abs(lo), std::abs(hi)) > kMaxMagnitude) {
          throw ece::Error("joint '" + uj->name + "': limit " + formatVector({lo, hi}) + " is beyond " +
                           formatNumber(kMaxMagnitude));
        }
      }
      const int joint_index = static_cast<int>(m.joints_.size());
      if (j.type != JointType::kFixed && uj->mimic) {
        mimics.emplace_back(joint_index, uj->mimic);
      } else if (j.type != JointType::kFixed) {
        j.dof = static_cast<int>(m.dof_joints_.size());
        m.dof_joints_.push_back(joint_index);
        dof_of_joint[j.name] = j.dof;
        double lo = -M_PI, hi = M_PI;
        if (j.type != JointType::kContinuous) {
          if (!uj->limits) throw ece::Error("joint '" + uj->name + "': missing <limit>");
          lo = uj->limits->lower;  // finite and ordered (checked above)
          hi = uj->limits->upper;
        }
        m.continuous_.push_back(j.type == JointType::kContinuous);
        const auto n = m.lower_.size();
        m.lower_.conservativeResize(n + 1);
        m.upper_.conservativeResize(n + 1);
        m.lower_[n] = lo;
        m.upper_[n] = hi;
      }
      m.joints_.push_back(j);
      const auto child = urdf_model->getLink(uj->child_link_name);
      if (!child) throw ece::Error("joint '" + uj->name + "': child link missing");
      visit(child, joint_index);
    }
  };
  visit(urdf_model->getRoot(), -1);

  for (const auto& [joint_index, mimic] : mimics) {
    auto it = dof_of_joint.find(mimic->joint_name);
    if (it == dof_of_joint.end())
      throw ece::Error("joint '" + m.joints_[static_cast<size_t>(joint_index)].name +
                       "': mimics unknown or passive joint '" + mimic->joint_name + "'");
    auto& j = m.joints_[static_cast<size_t>(joint_index)];
    j.mimic_dof = it->second;
    j.mimic_multiplier = mimic->multiplier;
    j.mimic_offset = mimic->offset;
  }
  return m;
}

std::vector<std::string> LoadReport::lines() const {
  std::vector<std::string> out;
  for (const LinkLoadReport& r : links) {
    std::string line = shapeCounts(r, true);
    if (line.empty()) line = "no collision geometry";
    for (const std::string& d : r.dropped) line += "; dropped " + d;
    out.push_back(r.link + ": " + line);
  }
  return out;
}

std::string RobotModel::loadSummary() const {
  LinkLoadReport total;
  int with_geometry = 0;
  std::size_t dropped = 0;
  for (const LinkLoadReport& r : report_.links) {
    with_geometry += r.spheres + r.boxes + r.cylinders + r.capsules + r.meshes > 0;
    total.spheres += r.spheres;
    total.boxes += r.boxes;
    total.cylinders += r.cylinders;
    total.capsules += r.capsules;
    total.meshes += r.meshes;
    total.triangles += r.triangles;
    total.degenerate_triangles += r.degenerate_triangles;
    dropped += r.dropped.size();
  }
  const std::string shapes = shapeCounts(total, false);
  return name_ + ": " + plural(static_cast<std::size_t>(with_geometry), "link", "links") +
         " with collision geometry, " + (shapes.empty() ? "no shapes" : shapes) + ", " + std::to_string(dropped) +
         " dropped";
}

std::vector<std::string> RobotModel::jointNames() const {
  std::vector<std::string> names;
  for (int j : dof_joints_) names.push_back(joints_[static_cast<size_t>(j)].name);
  return names;
}

int RobotModel::linkIndex(const std::string& link_name) const {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == link_name) return static_cast<int>(i);
  return -1;
}

bool RobotModel::withinLimits(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i) {
    if (!std::isfinite(q[i])) return false;
    if (continuous_[static_cast<size_t>(i)]) continue;
    if (q[i] < lower_[i] - tolerance || q[i] > upper_[i] + tolerance) return false;
  }
  return true;
}

void RobotModel::checkConfiguration(const Eigen::VectorXd& q) const {
  if (q.size() != dof())
    throw std::invalid_argument("configuration has " + std::to_string(q.size()) + " values, robot has " +
                                std::to_string(dof()) + " dof");
}

double RobotModel::jointValue(const Joint& j, const Eigen::VectorXd& q) const {
  if (j.dof >= 0) return q[j.dof];
  if (j.mimic_dof >= 0) return j.mimic_multiplier * q[j.mimic_dof] + j.mimic_offset;
  return 0.0;
}

Eigen::Isometry3d RobotModel::jointMotion(const Joint& j, double value) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (j.type == JointType::kRevolute || j.type == JointType::kContinuous)
    X.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
  else if (j.type == JointType::kPrismatic)
    X.translation() = value * j.axis;
  return X;
}

std::vector<Eigen::Isometry3d> RobotModel::forwardKinematics(const Eigen::VectorXd& q) const {
  checkConfiguration(q);
  std::vector<Eigen::Isometry3d> X_WL(links_.size(), Eigen::Isometry3d::Identity());
  for (size_t i = 1; i < links_.size(); ++i) {
    const Joint& j = joints_[static_cast<size_t>(links_[i].parent_joint)];
    X_WL[i] = X_WL[static_cast<size_t>(j.parent_link)] * j.X_PJ * jointMotion(j, jointValue(j, q));
  }
  return X_WL;
}

Eigen::Isometry3d RobotModel::linkPose(const Eigen::VectorXd& q, int link) const {
  if (link < 0 || link >= static_cast<int>(links_.size())) throw std::out_of_range("link index out of range");
  return forwardKinematics(q)[static_cast<size_t>(link)];
}

Eigen::MatrixXd RobotModel::jacobianAtPoint(const Eigen::VectorXd& q, int link, const Eigen::Vector3d& p_W) const {
  if (link < 0 || link >= static_cast<int>(links_.size())) throw std::out_of_range("link index out of range");
  const auto X_WL = forwardKinematics(q);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, dof());
  // Walk from the link to the root; each moving joint contributes to its (master) dof column.
  for (int l = link; links_[static_cast<size_t>(l)].parent_joint >= 0;) {
    const Joint& j = joints_[static_cast<size_t>(links_[static_cast<size_t>(l)].parent_joint)];
    const int col = j.dof >= 0 ? j.dof : j.mimic_dof;
    if (col >= 0) {
      const double scale = j.dof >= 0 ? 1.0 : j.mimic_multiplier;
      // The joint frame coincides with the child frame at zero motion; its axis in W:
      const Eigen::Isometry3d X_WJ = X_WL[static_cast<size_t>(j.parent_link)] * j.X_PJ;
      const Eigen::Vector3d a_W = X_WJ.linear() * j.axis;
      if (j.type == JointType::kPrismatic) {
        J.block<3, 1>(0, col) += scale * a_W;
      } else {
        J.block<3, 1>(0, col) += scale * a_W.cross(p_W - X_WJ.translation());
        J.block<3, 1>(3, col) += scale * a_W;
      }
    }
    l = j.parent_link;
  }
  return J;
}

Eigen::MatrixXd RobotModel::jacobian(const Eigen::VectorXd& q, int link) const {
  return jacobianAtPoint(q, link, linkPose(q, link).translation());
}

}  // namespace ece::robot
