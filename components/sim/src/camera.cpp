#include "evrace/sim/camera.hpp"

#include <fmt/core.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace evrace::sim {

PinholeCamera PinholeCamera::from_fov(uint32_t width, uint32_t height, double hfov_deg,
                                      double vfov_deg) {
  if (width == 0 || height == 0 || width > 4096 || height > 4096) {
    throw std::invalid_argument(fmt::format("camera size {}x{} is not in 1..4096", width, height));
  }
  if (!(hfov_deg > 0 && hfov_deg < 180)) {
    throw std::invalid_argument(fmt::format("camera hfov_deg {} is not in (0, 180)", hfov_deg));
  }
  if (!(vfov_deg > 0 && vfov_deg < 180)) {
    throw std::invalid_argument(fmt::format("camera vfov_deg {} is not in (0, 180)", vfov_deg));
  }
  PinholeCamera c;
  c.width = width;
  c.height = height;
  const double deg = std::numbers::pi / 180.0;
  c.fx = 0.5 * width / std::tan(0.5 * hfov_deg * deg);
  c.fy = 0.5 * height / std::tan(0.5 * vfov_deg * deg);
  c.cx = 0.5 * width;
  c.cy = 0.5 * height;
  return c;
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& p) const {
  if (!(p.z() >= near_m)) return std::nullopt;
  return Eigen::Vector2d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
}

}  // namespace evrace::sim
