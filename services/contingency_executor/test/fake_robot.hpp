#pragma once
// A kinematic fake robot for the executor's unit tests (not a product: the simulator process
// is the real stand-in). The TCP follows Cartesian set-points exactly (damped least-squares
// IK on the arm joints), joints follow joint set-points, CMD_STOP freezes the arm. Planes
// (a floor, a wall) push back on the TCP point with a linear stiffness; the wrench is
// reported in EE, about the TCP, and contact events whenever the set of touched planes
// changes. Faults: silence a sensor, add a wrench spike, report other contacts.

#include "services/contingency_executor/executor.hpp"

#include <Eigen/Dense>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ece::executor::test {

// q with tcpPose(q) = X_W_T, from `seed` (arm joints only).
inline Eigen::VectorXd solveIk(const robot::RobotSetup& setup, const ArmJoints& arm, const Eigen::Isometry3d& X_W_T,
                               Eigen::VectorXd q, int iterations = 30) {
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Isometry3d X = setup.tcpPose(q);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = X_W_T.translation() - X.translation();
    const Eigen::AngleAxisd aa(X_W_T.linear() * X.linear().transpose());
    e.tail<3>() = aa.angle() * aa.axis();
    if (e.norm() < 1e-10) break;
    const Eigen::MatrixXd J = setup.tcpJacobian(q);
    Eigen::MatrixXd Ja(6, arm.size());
    for (int i = 0; i < arm.size(); ++i) Ja.col(i) = J.col(arm.dofs[static_cast<std::size_t>(i)]);
    const double lambda2 = 1e-6;
    const Eigen::MatrixXd A = Ja * Ja.transpose() + lambda2 * Eigen::MatrixXd::Identity(6, 6);
    const Eigen::VectorXd dq = Ja.transpose() * A.ldlt().solve(e);
    for (int i = 0; i < arm.size(); ++i) q[arm.dofs[static_cast<std::size_t>(i)]] += dq[i];
  }
  return q;
}

class FakeRobot : public RobotInterface {
 public:
  struct Plane {
    std::string name;
    Eigen::Vector3d normal_W;  // unit, pointing out of the solid
    Eigen::Vector3d point_W;
    double stiffness_n_per_m;
  };
  struct Sent {
    double t;  // the fake's clock when the command arrived
    RobotCommand command;
  };

  FakeRobot(const robot::RobotSetup& setup, Eigen::VectorXd q0)
      : setup_(setup), arm_(armJoints(setup)), q_(std::move(q0)), qdot_(Eigen::VectorXd::Zero(q_.size())) {
    const auto names = setup.model.jointNames();
    for (std::size_t i = 0; i < names.size(); ++i) index_[names[i]] = static_cast<int>(i);
  }

  void addPlane(const std::string& name, const Eigen::Vector3d& normal_W, const Eigen::Vector3d& point_W,
                double stiffness_n_per_m = 1000.0) {
    planes_.push_back({name, normal_W.normalized(), point_W, stiffness_n_per_m});
  }

  // A joint command naming a joint this robot lacks (or with a wrong number of positions) is kept in `foreign` and not applied: the
  // service test's peer takes commands from the bus, where a stray sample must not abort it.
  void send(const RobotCommand& c) override {
    if (c.type == RobotCommand::Type::kJointPosition) {
      bool known = static_cast<std::size_t>(c.positions.size()) == c.joint_names.size();
      for (const std::string& n : c.joint_names) known = known && index_.count(n) > 0;
      if (!known) {
        foreign.push_back(c);
        return;
      }
    }
    sent.push_back({now_, c});
    switch (c.type) {
      case RobotCommand::Type::kStop:
        stopped_ = true;
        arm_target_.reset();
        break;
      case RobotCommand::Type::kHand: hand_closure = c.positions[0]; break;
      default: stopped_ = false; arm_target_ = c;
    }
  }

  RobotReadings readings() const override { return readings_; }

  // Applies the latest set-points and measures at `now_s` (the test's simulated clock).
  void step(double now_s) {
    const double dt = now_s - now_;
    now_ = now_s;
    const Eigen::VectorXd q_before = q_;
    const bool guarded =
        arm_target_ && arm_target_->max_force_n > 0 && readings_.wrench_EE.head<3>().norm() > arm_target_->max_force_n;
    if (arm_target_ && !stopped_ && !guarded) {
      if (arm_target_->type == RobotCommand::Type::kJointPosition) {
        for (std::size_t i = 0; i < arm_target_->joint_names.size(); ++i) {
          q_[index_.at(arm_target_->joint_names[i])] = arm_target_->positions[static_cast<int>(i)];  // checked in send()
        }
      } else if (arm_target_->type == RobotCommand::Type::kCartesianPose) {
        q_ = solveIk(setup_, arm_, arm_target_->X_W_EE, q_);
      }
    }
    if (dt > 0) qdot_ = (q_ - q_before) / dt;

    const Eigen::Isometry3d X = setup_.tcpPose(q_);
    Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
    ContactSet contacts;
    for (const Plane& p : planes_) {
      const double depth = -p.normal_W.dot(X.translation() - p.point_W);
      if (depth > 0) {
        f_W += p.stiffness_n_per_m * depth * p.normal_W;
        contacts.push_back({setup_.model.links()[static_cast<std::size_t>(setup_.tcp_link)].name, p.name, p.normal_W});
      }
    }
    if (reported_contacts) contacts = *reported_contacts;
    if (!sameContacts(contacts, readings_.contacts)) {
      readings_.contacts = contacts;
      ++readings_.contact_events;
    }
    if (publish_joints) {
      readings_.has_joints = true;
      readings_.joints_received_s = now_s;
      readings_.q = q_;
      readings_.qdot = qdot_;
    }
    if (publish_wrench) {
      readings_.has_wrench = true;
      readings_.wrench_received_s = now_s;
      readings_.wrench_EE.setZero();
      readings_.wrench_EE.head<3>() = X.linear().transpose() * f_W;
      readings_.wrench_EE += extra_wrench_EE;
    }
  }

  Eigen::Isometry3d tcp() const { return setup_.tcpPose(q_); }
  const Eigen::VectorXd& q() const { return q_; }
  bool stopped() const { return stopped_; }

  // Faults and observations of the test.
  bool publish_joints = true;
  bool publish_wrench = true;
  Vector6d extra_wrench_EE = Vector6d::Zero();
  std::optional<ContactSet> reported_contacts;
  double hand_closure = -1.0;  // never commanded
  std::vector<Sent> sent;
  std::vector<RobotCommand> foreign;  // joint commands for joints this robot does not have

 private:
  const robot::RobotSetup& setup_;
  ArmJoints arm_;
  std::map<std::string, int> index_;
  Eigen::VectorXd q_, qdot_;
  std::vector<Plane> planes_;
  std::optional<RobotCommand> arm_target_;
  bool stopped_ = false;
  double now_ = 0.0;
  RobotReadings readings_;
};

}  // namespace ece::executor::test
