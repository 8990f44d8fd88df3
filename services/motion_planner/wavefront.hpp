#pragma once
// Sphere-based wavefront expansion in the workspace (Brock & Kavraki 2001, as used by EET
// and CEET, thesis Sec. 3.2.1): a tree of free-space spheres grown best-first from the
// start tool position until a sphere contains the goal tool position; the root-to-goal
// sequence approximates the task-relevant free space, and each sphere's surfaces within
// robot_radius + epsilon_ec (with normals) approximate the task-relevant contact space.
#include "common/belief/belief.hpp"
#include "common/robot/collision.hpp"
#include "services/motion_planner/planner.hpp"  // PlanningProblem (computeSpheres)

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace ece::motion_planner {

struct SphereEc {
  int surface = -1;                                   // Environment surface id
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   // outward
  Eigen::Vector3d closest = Eigen::Vector3d::Zero();  // closest point of the face to the centre
};

struct WorkspaceSphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
  std::vector<SphereEc> ecs;
  bool contains(const Eigen::Vector3d& p) const { return (center - p).norm() <= radius; }
};

struct WavefrontParams {
  Eigen::Vector3d workspace_min, workspace_max;  // axes with min == max are not expanded
  double min_radius = 0.05;
  // Clearance kept around the tool point for the robot body (a sphere of this radius must be
  // free): spheres then describe where the tool frame can go, not a point robot's free space.
  double robot_radius = 0.0;
  double epsilon_ec = 0.05;
  int samples = 24;
  int max_spheres = 4000;
};

struct SphereSequence {
  std::vector<WorkspaceSphere> spheres;  // start ... goal
  bool reaches_goal = false;
  int tree_size = 0;
  // Index of the last sphere after `after` containing p, -1 if none.
  int containing(const Eigen::Vector3d& p, int after = -1) const;
  bool contains(const Eigen::Vector3d& p) const { return containing(p) >= 0; }
};

// Distance from p to the nearest obstacle (0 inside one).
double obstacleClearance(const robot::Environment& env, const Eigen::Vector3d& p);
// Closest point of surface `surface_id` (a box face or plane rectangle) to p.
Eigen::Vector3d closestPointOnSurface(const robot::Environment& env, int surface_id, const Eigen::Vector3d& p);

SphereSequence computeWavefront(const robot::Environment& env, const Eigen::Vector3d& p_start,
                                const Eigen::Vector3d& p_goal, const WavefrontParams& params, belief::Rng& rng);

// The wavefront sphere sequence of a problem: from the tool position at q_start to the one at
// q_goal, with the problem's workspace box and sphere parameters (CET and CEET).
SphereSequence computeSpheres(const PlanningProblem& problem, belief::Rng& rng);

// CET / ConCET sampling: rejection sampling of `uniform` into the spheres by the tool position;
// after a bounded number of tries the sample closest to a sphere, so that a thin sequence
// (high-DOF arms) cannot stall the planner.
Eigen::VectorXd sampleInSpheres(const SphereSequence& spheres, const std::function<Eigen::VectorXd()>& uniform,
                                const std::function<Eigen::Vector3d(const Eigen::VectorXd&)>& tool);

}  // namespace ece::motion_planner
