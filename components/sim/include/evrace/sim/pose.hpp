#pragma once
// Frames and poses.
//   World: metres, z up; the room floor is z = 0. Yaw is about world z, 0 = looking along +x.
//   Body (drone): x forward, y left, z up (FLU); pose = body position and orientation in world.
//   Camera: x right, y down, z forward (optical axis), mounted at the body origin looking along
//   body x (optionally tilted up by camera_pitch, like a racing drone's uptilted camera).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace evrace::sim {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // body origin in world [m]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R_world_body (body axes in world)
};

// R = Rz(yaw) * Ry(pitch) * Rx(roll), angles in radians; positive pitch noses DOWN (FLU, y left).
Eigen::Matrix3d rotation_from_ypr(double yaw, double pitch, double roll);
Pose pose_from_ypr(const Eigen::Vector3d& position, double yaw, double pitch, double roll);

// R_body_camera: camera axes expressed in the body frame. uptilt_rad > 0 tilts the optical axis up.
Eigen::Matrix3d body_to_camera_rotation(double uptilt_rad);

// Camera pose in world (R_world_camera, camera centre) for a body pose.
struct CameraPose {
  Eigen::Matrix3d rotation;  // R_world_camera
  Eigen::Vector3d centre;    // [m]
  // World point -> camera frame.
  Eigen::Vector3d to_camera(const Eigen::Vector3d& p_world) const {
    return rotation.transpose() * (p_world - centre);
  }
};
CameraPose camera_pose(const Pose& body, double uptilt_rad);

}  // namespace evrace::sim
