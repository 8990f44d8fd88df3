#pragma once
// RobotModel: a kinematic tree loaded from URDF (urdfdom) with forward kinematics and the
// geometric Jacobian of any link frame.
//
//   auto model = ece::robot::RobotModel::fromUrdfFile(path);   // throws ece::Error
//   auto model = RobotModel::fromUrdfString(xml, {.max_urdf_bytes = 1 << 18, .max_joints = 64});
//   auto model = RobotModel::fromUrdfString(xml, {.base_dir = dir, .package_paths = {"/opt/robots"}});
//   log(model.loadSummary());   // "panda: 8 links with collision geometry, 8 meshes (...), 0 dropped"
//   std::vector<Eigen::Isometry3d> X_WL = model.forwardKinematics(q);  // one pose per link
//   Eigen::MatrixXd J = model.jacobian(q, model.linkIndex("tool0"));   // 6 x dof, [v_W; w_W]
//
// Units: metres and radians. Frames: X_AB is the pose of B in A; W is the URDF root link.
// Active joints (revolute, continuous, prismatic without <mimic>) define the configuration
// vector q in depth-first URDF order; mimic joints follow their master joint.
//
// Loading rejects (ece::Error naming the element, e.g. "link 'l3' collision 0: box size -1 -1 -1
// is not positive") every URDF that would load into something else than it says: a number
// that is not finite (NaN, inf, 1e999) anywhere in a link or joint, an element urdfdom could
// not parse (urdfdom drops such a <collision> or <inertial> and loads the rest), a geometry
// size <= 0, a length or limit beyond 1e6, a negative mass or inertia diagonal, a zero axis,
// lower > upper. The inertia triangle inequality is not checked: the planners are kinematic
// and never read inertias, and CAD-exported URDFs often violate it by rounding.
//
// Collision meshes (<collision><geometry><mesh filename=... scale=.../>) are loaded as
// triangle meshes (kMesh; STL, COLLADA, OBJ, PLY: mesh.hpp), the filename resolved as
// resolveMeshPath says against UrdfOptions::base_dir and the package search path. A
// collision mesh that cannot be loaded -- unresolvable, missing, unreadable, over
// max_mesh_bytes, another format (".3ds"), malformed -- fails the load with ece::Error
// naming link, collision index, filename and reason ("link 'l3' collision 0: mesh
// 'package://p/l3.3ds': unsupported mesh format '.3ds' (STL, COLLADA .dae, OBJ, PLY)"): a robot that loads
// without some of its collision geometry goes through walls. Visual geometry is never
// loaded, so its mesh files are not looked at. loadReport() says per link what was loaded.
#include "common/core/result.hpp"
#include "common/robot/mesh.hpp"

#include <Eigen/Geometry>

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ece::robot {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

// Collision shape in its link frame. Capsules are not URDF shapes: a <collision> whose
// name ends in "capsule" and holds a cylinder is loaded as a capsule of the same radius and
// (cylindrical) length, which lets hand-written URDFs (the WAM) use capsule links.
struct CollisionShape {
  enum class Kind { kSphere, kBox, kCylinder, kCapsule, kMesh };
  Kind kind = Kind::kSphere;
  // sphere: (r,-,-); box: full extents; cylinder/capsule: (r, length, -); mesh: the <mesh>
  // scale, already applied to its vertices
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  // kMesh: the triangles in the shape frame, immutable and shared by copies of the model
  // (and by links naming the same file and scale).
  std::shared_ptr<const TriangleMesh> mesh;
  std::string mesh_filename;  // kMesh: the URDF's filename, as written
};

struct Link {
  std::string name;
  int parent_joint = -1;  // -1 for the root
  std::vector<CollisionShape> collision;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();         // unit axis in the joint frame
  int dof = -1;                                            // index into q for active joints, -1 otherwise
  int mimic_dof = -1;                                      // master dof for mimic joints
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
};

// How a URDF is loaded. Sizes are checked before the URDF is parsed (bytes) or turned into
// a model (element counts), so that a hostile document costs bounded memory; 0 = no limit.
// The names of the first three are the motion planner's config keys. Every field has a
// default member initializer, so that positional and designated initializers that name
// only the first ones stay warning-free.
struct UrdfOptions {
  std::size_t max_urdf_bytes = 0;
  int max_joints = 0;  // <joint> elements, fixed ones included
  int max_links = 0;   // <link> elements
  // Per collision mesh file, checked before it is read; 0 = no limit.
  std::size_t max_mesh_bytes = std::size_t(64) << 20;
  // Relative mesh filenames are relative to this folder; fromUrdfFile sets it to the URDF
  // file's folder when it is empty.
  std::string base_dir = {};
  // package:// search directories, tried before $ECE_PACKAGE_PATH and $ROS_PACKAGE_PATH.
  std::vector<std::string> package_paths = {};
};

// What loading made of each link's <collision> elements (the services log it).
struct LinkLoadReport {
  std::string link;
  int spheres = 0, boxes = 0, cylinders = 0, capsules = 0, meshes = 0;
  std::size_t triangles = 0;             // of the meshes
  std::size_t degenerate_triangles = 0;  // of the mesh files, skipped for zero area
  std::vector<std::string> mesh_files;   // as the URDF names them
  std::vector<std::string> dropped;      // "collision 1: no geometry": elements not loaded, and why
};

struct LoadReport {
  std::vector<LinkLoadReport> links;  // as RobotModel::links()
  // One line per link: "panda_link1: 1 mesh (300 triangles: meshes/collision/link1.stl)",
  // "panda_link8: no collision geometry".
  std::vector<std::string> lines() const;
};

class RobotModel {
 public:
  static RobotModel fromUrdfString(const std::string& urdf_xml, const UrdfOptions& options = {});
  static RobotModel fromUrdfFile(const std::string& path, const UrdfOptions& options = {});

  const std::string& name() const { return name_; }
  int dof() const { return static_cast<int>(dof_joints_.size()); }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const LoadReport& loadReport() const { return report_; }
  // "panda: 8 links with collision geometry, 8 meshes (2100 triangles), 0 dropped".
  std::string loadSummary() const;
  // Names of the active joints, in q order.
  std::vector<std::string> jointNames() const;
  // The joint that moves q[dof_index].
  const Joint& dofJoint(int dof_index) const {
    return joints_[static_cast<size_t>(dof_joints_.at(static_cast<size_t>(dof_index)))];
  }
  int linkIndex(const std::string& link_name) const;  // -1 if absent

  // Joint limits; continuous joints report [-pi, pi] for sampling but never violate limits.
  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }
  bool isContinuous(int dof_index) const { return continuous_[static_cast<size_t>(dof_index)]; }
  bool withinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

  // X_WL for every link (index as in links()). q.size() must equal dof().
  std::vector<Eigen::Isometry3d> forwardKinematics(const Eigen::VectorXd& q) const;
  Eigen::Isometry3d linkPose(const Eigen::VectorXd& q, int link) const;
  // Geometric Jacobian (6 x dof) of the point p_W (world coordinates, attached to `link`):
  // rows 0-2 linear velocity, rows 3-5 angular velocity, both in W.
  Eigen::MatrixXd jacobianAtPoint(const Eigen::VectorXd& q, int link, const Eigen::Vector3d& p_W) const;
  // Same at the origin of the link frame.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q, int link) const;

 private:
  void checkConfiguration(const Eigen::VectorXd& q) const;
  double jointValue(const Joint& j, const Eigen::VectorXd& q) const;
  Eigen::Isometry3d jointMotion(const Joint& j, double value) const;

  std::string name_;
  std::vector<Link> links_;    // topological order: parents before children; links_[0] is the root
  std::vector<Joint> joints_;  // joints_[links_[i].parent_joint] moves link i
  std::vector<int> dof_joints_;
  Eigen::VectorXd lower_, upper_;
  std::vector<bool> continuous_;
  LoadReport report_;
};

}  // namespace ece::robot
