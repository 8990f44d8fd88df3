#pragma once
// RobotModel: a kinematic tree loaded from URDF (urdfdom) with forward kinematics and the
// geometric Jacobian of any link frame.
//
//   auto model = ece::robot::RobotModel::fromUrdfFile(path);   // throws ece::Error
//   auto model = RobotModel::fromUrdfString(xml, {.max_urdf_bytes = 1 << 18, .max_joints = 64});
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
#include "common/core/result.hpp"

#include <Eigen/Geometry>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace ece::robot {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

// Collision primitive in its link frame. Capsules are not URDF shapes: a <collision> whose
// name ends in "capsule" and holds a cylinder is loaded as a capsule of the same radius and
// (cylindrical) length, which lets hand-written URDFs (the WAM) use capsule links.
struct CollisionShape {
  enum class Kind { kSphere, kBox, kCylinder, kCapsule };
  Kind kind = Kind::kSphere;
  Eigen::Vector3d size =
      Eigen::Vector3d::Zero();  // sphere: (r,-,-); box: full extents; cylinder/capsule: (r, length, -)
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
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

// Sizes checked before the URDF is parsed (bytes) or turned into a model (element counts),
// so that a hostile document costs bounded memory; 0 = no limit. The names are the motion
// planner's config keys.
struct UrdfLimits {
  std::size_t max_urdf_bytes = 0;
  int max_joints = 0;  // <joint> elements, fixed ones included
  int max_links = 0;   // <link> elements
};

class RobotModel {
 public:
  static RobotModel fromUrdfString(const std::string& urdf_xml, const UrdfLimits& limits = {});
  static RobotModel fromUrdfFile(const std::string& path, const UrdfLimits& limits = {});

  const std::string& name() const { return name_; }
  int dof() const { return static_cast<int>(dof_joints_.size()); }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  // Names of the active joints, in q order.
  std::vector<std::string> jointNames() const;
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
};

}  // namespace ece::robot
