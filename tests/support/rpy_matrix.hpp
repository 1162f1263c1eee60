// The rotation of a URDF origin's rpy, Rz(yaw) Ry(pitch) Rx(roll), written out from the three
// elementary rotations: the tests' own version, independent of ssch's originPose.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace ssch::test {

/// `rpy` = (roll, pitch, yaw) [rad].
inline Eigen::Matrix3d rpyMatrix(const Eigen::Vector3d& rpy) {
  const double cr = std::cos(rpy.x()), sr = std::sin(rpy.x());
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return rz * ry * rx;
}

}  // namespace ssch::test
