#pragma once
// Pinhole camera without distortion. Pixel (u, v): u = column, v = row; the centre of pixel
// (col, row) is at (col + 0.5, row + 0.5), so the image spans [0, width] x [0, height].

#include <Eigen/Core>
#include <cstdint>
#include <optional>

namespace evrace::sim {

struct PinholeCamera {
  uint32_t width = 240;
  uint32_t height = 180;
  double fx = 120;  // [px]
  double fy = 120;  // [px]
  double cx = 120;  // [px]
  double cy = 90;   // [px]
  double near_m = 0.05;  // near plane [m]: geometry closer than this is clipped away

  // Focal lengths from full fields of view (degrees, each in (0, 180)); principal point at the
  // image centre. Throws std::invalid_argument naming the bad value.
  static PinholeCamera from_fov(uint32_t width, uint32_t height, double hfov_deg, double vfov_deg);

  // Camera-frame point -> pixel; nullopt when the point is not in front of the near plane.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;
};

}  // namespace evrace::sim
