#pragma once
// Collision and contact of a RobotModel against an environment of named surfaces (FCL).
//
//   CollisionChecker checker(model, env, {"finger_left", "finger_right"}, 0.005);
//   StateCheck s = checker.check(q);   // s.valid, s.reason, s.contacts
//
// A configuration is valid when it is inside the joint limits, nothing penetrates the
// environment, only links that sense contact are within `contact_tolerance` of it, and no
// two links collide with each other (see self-collision below).
// The contact state is the set {(robot link, environment surface, outward normal)} of all
// (sensing) link / surface pairs closer than the tolerance. Sensing links can form bodies
// that sense as one (`bodies`: link -> body name, the contact_state sensor model's patches):
// a hand whose fingers touch a face in some particles and its palm in others is one contact,
// reported under the body's first link in `sensing_links` (bodySurfaceDistance measures the
// whole body). Thesis Sec. 3.2: a contact is (surface_robot, surface_EC, n) -- a robot
// surface may span links. Without bodies every sensing link is its own. A box obstacle contributes six
// surfaces (its faces, named "<box>/+x", "<box>/-x", ...); a plane contributes one
// ("<plane>"), modelled as a slab of thickness `kPlaneThickness` below the plane.
// Self-collision: two links of the robot whose collision shapes overlap make q invalid,
// except pairs that may always touch -- links adjacent in the kinematic tree (a link and the
// nearest ancestor that has collision geometry, so links joined through geometry-less frames
// count as adjacent) and pairs already overlapping at the reference configuration (q = 0
// clamped to the joint limits), which the model's coarse shapes cannot separate.
// Mesh shapes (CollisionShape::Kind::kMesh) are FCL bounding-volume hierarchies (OBBRSS) of
// their triangles, built by the constructor and shared by clones; they take part in all of
// the above like primitives. A mesh is a surface, not a solid: it penetrates an obstacle
// when one of its triangles intersects the obstacle, so an obstacle entirely inside a closed
// link mesh, touching no triangle, is not found (it is then as far as the nearest triangle),
// nor a link's mesh entirely inside another link's mesh. A mesh inside an obstacle box or
// below a plane is found (those are solids); environment boxes smaller than a link are the
// case to mind.
//
// Not thread-safe: FCL objects carry the current transforms. Use clone() per thread.
#include "common/robot/robot_model.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ece::robot {

struct Obstacle {
  enum class Kind { kBox, kPlane };
  std::string name;
  Kind kind = Kind::kBox;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // box centre / plane point, plane normal = +z of O
  Eigen::Vector3d size = Eigen::Vector3d::Ones();          // box full extents; plane: (extent_x, extent_y, -)
};

struct Environment {
  std::vector<Obstacle> obstacles;
  // Surface id = obstacle index * 6 + face (face: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z).
  std::string surfaceName(int surface_id) const;
  Eigen::Vector3d surfaceNormal(int surface_id) const;  // outward, world frame
  int surfaceCount() const;                             // number of distinct named surfaces
};

constexpr double kPlaneThickness = 1.0;

struct Contact {
  int link = -1;  // the sensing link it is reported under (CollisionChecker::reportingLink)
  int surface = -1;
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();   // outward surface normal
  Eigen::Vector3d p_robot_W = Eigen::Vector3d::Zero();  // closest point on the robot
  double distance = 0.0;
  int point_link = -1;  // the link p_robot_W lies on (another link of a body); -1: `link`
  int pointLink() const { return point_link >= 0 ? point_link : link; }
  bool operator<(const Contact& o) const { return link != o.link ? link < o.link : surface < o.surface; }
};

// Sorted by (link, surface); equality compares the (link, surface) pairs only, since the
// normal is a function of the surface.
struct ContactState {
  std::vector<Contact> contacts;
  bool empty() const { return contacts.empty(); }
  bool operator==(const ContactState& o) const;
  bool operator!=(const ContactState& o) const { return !(*this == o); }
  std::string toString(const RobotModel& model, const Environment& env) const;
};

enum class Validity { kValid, kNotFinite, kJointLimits, kPenetration, kNonSensingContact, kSelfCollision };
const char* toString(Validity v);

struct StateCheck {
  Validity reason = Validity::kValid;
  ContactState contact;
  bool valid() const { return reason == Validity::kValid; }
};

class CollisionChecker {
 public:
  // `bodies`: sensing link -> body name (links not named are bodies of their own); every
  // link named must be a sensing link (std::invalid_argument names it).
  CollisionChecker(std::shared_ptr<const RobotModel> model, Environment env,
                   const std::vector<std::string>& sensing_links, double contact_tolerance,
                   const std::map<std::string, std::string>& bodies = {});
  ~CollisionChecker();
  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;
  // Shares the mesh BVHs (built once) and copies the self-collision pairs.
  CollisionChecker clone() const;

  // Validity and contact state of q. A link within the contact tolerance of a box only at
  // its edge or corner (the link's closest point lies outside the box along two or more
  // axes) is not in contact: such a touch has no face normal to exploit, and which face it
  // would be labelled with flips with tolerance-sized noise (a finger sliding off a shelf's
  // edge). Penetration is still penetration.
  StateCheck check(const Eigen::VectorXd& q);
  bool isValid(const Eigen::VectorXd& q) { return check(q).valid(); }
  // Signed-free distance (clamped at 0 on penetration, then *penetrating = true) from `link`
  // to surface `surface_id`'s obstacle, with the closest points in W.
  double linkSurfaceDistance(const Eigen::VectorXd& q, int link, int surface_id, Eigen::Vector3d* p_robot_W,
                             Eigen::Vector3d* p_env_W, bool* penetrating);
  // The same for the body a contact of `link` is reported under (all its links): what a
  // contact is to keep; *point_link (if given) is the link the closest point lies on.
  double bodySurfaceDistance(const Eigen::VectorXd& q, int link, int surface_id, Eigen::Vector3d* p_robot_W,
                             Eigen::Vector3d* p_env_W, bool* penetrating, int* point_link = nullptr);

  const RobotModel& model() const { return *model_; }
  std::shared_ptr<const RobotModel> modelPtr() const { return model_; }
  const Environment& environment() const { return env_; }
  double contactTolerance() const { return tolerance_; }
  bool isSensing(int link) const { return sensing_[static_cast<size_t>(link)]; }
  // The link a contact of `link` is reported under: the first sensing link of its body.
  int reportingLink(int link) const { return reporting_[static_cast<size_t>(link)]; }
  const std::vector<std::string>& sensingLinks() const { return sensing_names_; }
  // Link pairs checked for self-collision (index pairs into model().links()).
  const std::vector<std::pair<int, int>>& selfCollisionPairs() const;
  // The first of those pairs that collides at q; (-1, -1) when none does.
  std::pair<int, int> selfCollidingLinks(const Eigen::VectorXd& q);
  // Number of configuration queries (check / linkSurfaceDistance) since construction.
  std::uint64_t queryCount() const { return queries_; }

 private:
  void initSelfCollisionPairs();
  double surfaceDistance(const Eigen::VectorXd& q, int link, bool whole_body, int surface_id,
                         Eigen::Vector3d* p_robot_W, Eigen::Vector3d* p_env_W, bool* penetrating, int* point_link);
  struct Impl;
  // `share`: the checker whose mesh geometry and self-collision pairs to reuse (clone()).
  CollisionChecker(std::shared_ptr<const RobotModel> model, Environment env,
                   const std::vector<std::string>& sensing_links, double contact_tolerance,
                   const std::map<std::string, std::string>& bodies, const Impl* share);
  std::shared_ptr<const RobotModel> model_;
  Environment env_;
  std::vector<std::string> sensing_names_;
  std::vector<bool> sensing_;
  std::map<std::string, std::string> bodies_;
  std::vector<int> reporting_;  // link -> reportingLink
  double tolerance_;
  std::uint64_t queries_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ece::robot
