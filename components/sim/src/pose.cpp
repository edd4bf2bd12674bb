#include "evrace/sim/pose.hpp"

#include <cmath>

namespace evrace::sim {

Eigen::Matrix3d rotation_from_ypr(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Pose pose_from_ypr(const Eigen::Vector3d& position, double yaw, double pitch, double roll) {
  Pose p;
  p.position = position;
  p.rotation = rotation_from_ypr(yaw, pitch, roll);
  return p;
}

Eigen::Matrix3d body_to_camera_rotation(double uptilt_rad) {
  // Columns: camera x (right) = -body y, camera y (down) = -body z, camera z (forward) = body x.
  Eigen::Matrix3d r;
  r << 0, 0, 1,
      -1, 0, 0,
      0, -1, 0;
  // Uptilt: rotate about body y by -uptilt (positive pitch about y noses down in FLU).
  return Eigen::AngleAxisd(-uptilt_rad, Eigen::Vector3d::UnitY()).toRotationMatrix() * r;
}

CameraPose camera_pose(const Pose& body, double uptilt_rad) {
  return CameraPose{body.rotation * body_to_camera_rotation(uptilt_rad), body.position};
}

}  // namespace evrace::sim
