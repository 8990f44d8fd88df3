#pragma once
// Roll-pitch-yaw, as URDF and the scene files write orientations: R = Rz(yaw) Ry(pitch) Rx(roll)
// (fixed axes x, y, z), angles in radians.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ece {

inline Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// An inverse of rotationFromRpy: (roll, pitch, yaw) with rotationFromRpy(rpy) == R (Eigen eulerAngles ranges).
inline Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);
  return Eigen::Vector3d(ypr[2], ypr[1], ypr[0]);
}

}  // namespace ece
