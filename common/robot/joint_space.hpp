#pragma once
// Joint-space geometry with continuous joints as circles (OMPL's SO2): the displacement
// from one configuration to another goes the short way round a continuous joint, so a
// configuration and the same pose shifted by 2 pi are at distance 0, and interpolation
// never makes an extra turn. Every planner, the executor and the simulator use these.
//
//   Eigen::VectorXd dq = jointDifference(model, q_from, q_to);   // q_from + dq == q_to (mod 2 pi)
//   double d = jointDistance(model, q_from, q_to);               // |dq|
#include "common/robot/robot_model.hpp"

#include <Eigen/Core>

#include <cmath>

namespace ece::robot {

// a wrapped into [-pi, pi].
inline double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

// to - from, the continuous joints' entries wrapped into [-pi, pi].
inline Eigen::VectorXd jointDifference(const RobotModel& model, const Eigen::VectorXd& from,
                                       const Eigen::VectorXd& to) {
  Eigen::VectorXd d = to - from;
  for (int i = 0; i < d.size(); ++i)
    if (model.isContinuous(i)) d[i] = wrapAngle(d[i]);
  return d;
}

// |jointDifference|^2 without a temporary (nearest-neighbour scans).
inline double jointSquaredDistance(const RobotModel& model, const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  double s = 0.0;
  for (int i = 0; i < from.size(); ++i) {
    const double d = model.isContinuous(i) ? wrapAngle(to[i] - from[i]) : to[i] - from[i];
    s += d * d;
  }
  return s;
}

inline double jointDistance(const RobotModel& model, const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  return std::sqrt(jointSquaredDistance(model, from, to));
}

// The point a fraction t of the way from `from` to `to` (t = 1 gives `to` up to 2 pi turns).
inline Eigen::VectorXd jointInterpolate(const RobotModel& model, const Eigen::VectorXd& from, const Eigen::VectorXd& to,
                                        double t) {
  return from + t * jointDifference(model, from, to);
}

}  // namespace ece::robot
