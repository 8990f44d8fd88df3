#pragma once
// Contact and force/torque sensing of the simulated hand: the robot's collision shapes (the
// URDF primitives common/robot loads) against the environment's obstacles, with FCL.
//
// A link touches a surface when one of its shapes penetrates the obstacle or is closer than
// `tolerance_m` (2 x tolerance to lose a contact already made, so a hand resting at the
// surface does not chatter). Each penetrating shape pushes back with a spring along the
// outward normal of the face it pushes on, F_n = k * depth, plus Coulomb friction against
// the sliding velocity of the contact point, F_t = -mu |F_n| v_t / max(|v_t|, v_slip)
// (viscous below v_slip, so a hand at rest feels no friction). The wrist sensor measures the
// sum over the sensed links (the hand: the TCP link and the links it carries), expressed in
// the TCP frame about the TCP.
#include "common/robot/collision.hpp"
#include "common/robot/robot_setup.hpp"

#include <Eigen/Geometry>

#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace ece::simulator {

struct ContactParams {
  double stiffness_n_per_m = 2000.0;
  double friction = 0.3;
  double tolerance_m = 0.001;
  double slip_velocity_m_s = 0.005;
};

struct SimContact {
  int link = -1;
  int obstacle = -1;
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  // outward normal of the face touched
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  double penetration_m = 0;                            // deepest shape; 0 when only within tolerance
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();   // on the robot, summed over the link's shapes
  Eigen::Vector3d torque_T = Eigen::Vector3d::Zero();  // of force about the TCP, world axes
  bool sensed = false;                                 // felt by the wrist sensor
};

struct Wrench6 {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

class ContactModel {
 public:
  // links: the links whose contacts are computed; sensed: those the wrist sensor feels.
  ContactModel(const robot::RobotSetup& setup, const robot::Environment& env, const std::vector<int>& links,
               const std::vector<int>& sensed, const ContactParams& params);
  ~ContactModel();
  ContactModel(ContactModel&&) noexcept;
  ContactModel& operator=(ContactModel&&) noexcept;

  // Contacts at q (X_WL: world poses of every link at q). X_WL_prev (the poses one step of
  // dt earlier) gives the sliding velocity; nullptr = at rest. `previous` is the set of
  // (link, obstacle) pairs in contact before, for the hysteresis.
  std::vector<SimContact> evaluate(const std::vector<Eigen::Isometry3d>& X_WL,
                                   const std::vector<Eigen::Isometry3d>* X_WL_prev, double dt,
                                   const std::set<std::pair<int, int>>& previous, const Eigen::Vector3d& p_WT) const;
  // The wrench the environment exerts on the hand, in the TCP frame about the TCP.
  static Wrench6 wrench(const std::vector<SimContact>& contacts, const Eigen::Isometry3d& X_WT);

  const ContactParams& params() const { return params_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ContactParams params_;
};

}  // namespace ece::simulator
