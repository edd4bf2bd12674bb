#include "evrace/sim/labels.hpp"

#include <algorithm>
#include <limits>

namespace evrace::sim {

std::optional<PixelBox> project_polygon_box(const std::vector<Eigen::Vector3d>& world_polygon,
                                            const PinholeCamera& camera, const CameraPose& cam) {
  std::vector<Eigen::Vector3d> poly;
  poly.reserve(world_polygon.size());
  for (const auto& p : world_polygon) poly.push_back(cam.to_camera(p));
  // Near-plane clipping (Sutherland-Hodgman, one plane).
  std::vector<Eigen::Vector3d> clipped;
  const double near = camera.near_m;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
    const bool ina = a.z() >= near, inb = b.z() >= near;
    if (ina) clipped.push_back(a);
    if (ina != inb) clipped.push_back(a + (b - a) * ((near - a.z()) / (b.z() - a.z())));
  }
  if (clipped.size() < 3) return std::nullopt;
  PixelBox box{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
               -std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
  for (const auto& p : clipped) {
    const Eigen::Vector2d px = *camera.project(p);
    box.x0 = std::min(box.x0, px.x());
    box.y0 = std::min(box.y0, px.y());
    box.x1 = std::max(box.x1, px.x());
    box.y1 = std::max(box.y1, px.y());
  }
  box.x0 = std::max(box.x0, 0.0);
  box.y0 = std::max(box.y0, 0.0);
  box.x1 = std::min(box.x1, static_cast<double>(camera.width));
  box.y1 = std::min(box.y1, static_cast<double>(camera.height));
  if (!(box.x0 < box.x1 && box.y0 < box.y1)) return std::nullopt;
  return box;
}

std::vector<events::Box> label_gates(const Scene& scene, const PinholeCamera& camera,
                                     const CameraPose& cam, const Frame* frame, uint64_t t_us,
                                     const LabelConfig& config) {
  std::vector<events::Box> boxes;
  for (size_t g = 0; g < scene.gates.size(); ++g) {
    const auto box = project_polygon_box(scene.gates[g].outer_corners(), camera, cam);
    if (!box) continue;
    const double w = box->x1 - box->x0, h = box->y1 - box->y0;
    if (w < config.min_box_px || h < config.min_box_px) continue;
    if (frame != nullptr) {
      const int32_t drawn = frame->gate_drawn.at(g);
      const int32_t visible = frame->gate_visible.at(g);
      if (drawn == 0) continue;
      if (static_cast<double>(visible) < config.min_visible_fraction * drawn) continue;
    }
    events::Box b;
    b.t_us = t_us;
    b.x = static_cast<float>(box->x0);
    b.y = static_cast<float>(box->y0);
    b.w = static_cast<float>(w);
    b.h = static_cast<float>(h);
    b.class_id = 0;
    b.confidence = 1.0f;
    b.track_id = static_cast<uint32_t>(g);
    boxes.push_back(b);
  }
  return boxes;
}

}  // namespace evrace::sim
