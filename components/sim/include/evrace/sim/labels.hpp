#pragma once
// Ground-truth boxes, one per visible gate, from the projection of its OUTER frame:
//   - the frame's outline is clipped against the near plane (a gate partly behind the camera
//     keeps its visible part; wholly behind: no box), projected, and its bounding box is clipped
//     to the image [0, width] x [0, height];
//   - boxes narrower or lower than min_box_px are dropped;
//   - occlusion: with a rendered Frame, visible fraction = gate_visible / gate_drawn (pixel centres
//     where the frame is nearest / where the frame is at all); below min_visible_fraction, or a
//     frame that covers no pixel centre, the box is dropped.

#include <cstdint>
#include <optional>
#include <vector>

#include "evrace/events/boxes.hpp"
#include "evrace/sim/camera.hpp"
#include "evrace/sim/pose.hpp"
#include "evrace/sim/renderer.hpp"
#include "evrace/sim/scene.hpp"

namespace evrace::sim {

struct LabelConfig {
  double min_box_px = 4.0;             // [px] 0..240
  double min_visible_fraction = 0.3;   // 0..1
};

struct PixelBox {
  double x0, y0, x1, y1;  // [px], x0 < x1, y0 < y1
};

// Bounding box of a world polygon seen by the camera, clipped to the near plane and the image;
// nullopt when nothing of it is in front of the camera or inside the image.
std::optional<PixelBox> project_polygon_box(const std::vector<Eigen::Vector3d>& world_polygon,
                                            const PinholeCamera& camera, const CameraPose& cam);

// Boxes (class 0, confidence 1, track_id = gate index) at time t_us. `frame` (may be null: no
// occlusion test) must be the render of the same scene and pose.
std::vector<events::Box> label_gates(const Scene& scene, const PinholeCamera& camera,
                                     const CameraPose& cam, const Frame* frame, uint64_t t_us,
                                     const LabelConfig& config);

}  // namespace evrace::sim
