#pragma once
// The robot as the executor meets it (README "Robot interface"): set-points out, the latest
// sensor readings in. The process implements it over DDS (robot_link.hpp next to main.cpp);
// unit tests implement it with an in-process kinematic fake. No DDS here.
//
// Time is one monotonic clock in seconds, the caller's: the process uses its steady clock,
// tests a simulated one. Readings carry the time they were *received* on that clock, so
// sensor silence is judged without trusting the robot's clock.

#include "common/robot/named_contact.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace ece::executor {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct RobotCommand {
  enum class Type { kJointPosition, kCartesianPose, kHand, kStop };
  Type type = Type::kStop;
  std::vector<std::string> joint_names;                      // kJointPosition
  Eigen::VectorXd positions;                                 // kJointPosition (joint_names order); kHand: [closure]
  Eigen::Isometry3d X_W_EE = Eigen::Isometry3d::Identity();  // kCartesianPose: the TCP in world
  double max_force_n = 0.0;                                  // > 0: the robot holds while |F| exceeds it
};
const char* toString(RobotCommand::Type type);

// One (robot link, surface) contact, as contact events and policies name them.
using Contact = robot::NamedContact;
using ContactSet = robot::NamedContacts;

// Observations are compared as sets of (robot_link, surface): normals and order do not
// matter (a policy's normals come from the planner's model, the robot's from its sensing).
bool sameContacts(const ContactSet& a, const ContactSet& b);
// "free space", or "{panda_hand/floor, panda_leftfinger/wall_0}" (sorted).
std::string describe(const ContactSet& contacts);

struct RobotReadings {
  // Joint state: every active joint of the model, in model order.
  bool has_joints = false;
  double joints_received_s = 0.0;
  Eigen::VectorXd q;
  Eigen::VectorXd qdot;
  // The wrench the environment exerts on the hand, in EE (the TCP frame), about the TCP:
  // [force N; torque N m].
  bool has_wrench = false;
  double wrench_received_s = 0.0;
  Vector6d wrench_EE = Vector6d::Zero();
  // The contact set after the latest contact event (free space before any).
  ContactSet contacts;
  std::uint64_t contact_events = 0;
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  virtual void send(const RobotCommand& command) = 0;
  virtual RobotReadings readings() const = 0;
};

}  // namespace ece::executor
