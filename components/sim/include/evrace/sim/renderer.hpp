#pragma once
// CPU renderer of linear intensity images (sensor grey levels, float) from planar textured quads.
//   1. Visibility: each quad's screen box (after near-plane clipping) is scanned; per pixel centre
//      the ray/plane hit follows from three linear forms in (x, y) (a homography), so a hit costs
//      a few multiply-adds and one division. Nearest hit wins (depth along the optical axis).
//   2. Shading (deferred, once per pixel): box-filtered texture over the pixel footprint.
//   3. Edge anti-aliasing: pixels whose quad differs from a neighbour's are re-resolved with an
//      n x n grid of sub-samples against the quads seen around them, and the quads' shades are
//      blended by coverage, so geometric edges move smoothly across pixels.
// Labels need, per gate, how many pixel centres its frame covers with and without occlusion.

#include <cstdint>
#include <vector>

#include "evrace/sim/camera.hpp"
#include "evrace/sim/pose.hpp"
#include "evrace/sim/scene.hpp"

namespace evrace::sim {

struct RenderConfig {
  int aa_grid = 3;              // sub-samples per side at geometric edges, 1..8 (1 = off)
  double camera_uptilt_rad = 0;  // optical axis tilted up from body x [rad]
  // Pixel-loop width (simd.hpp): 0 = the widest this CPU runs, or 1 (scalar), 4 (SSE2), 8 (AVX2);
  // all give bit-identical frames (tests compare them).
  int simd_lanes = 0;
};

struct Frame {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<float> intensity;    // row-major, sensor grey levels (linear irradiance)
  std::vector<int16_t> quad;       // nearest quad at each pixel centre, -1 = none
  std::vector<int32_t> gate_drawn;    // per gate: pixel centres inside its frame, ignoring occlusion
  std::vector<int32_t> gate_visible;  // per gate: pixel centres where its frame is the nearest
  float max_inverse_depth = 0;        // [1/m] of the nearest surface at any pixel centre
  std::vector<float> inverse_depth;   // [1/m] per pixel centre along the optical axis, 0 = none
};

class Renderer {
 public:
  Renderer(const PinholeCamera& camera, const RenderConfig& config);
  // Renders `scene` seen from body pose `pose` at time t_s (for the lights) into `out`.
  void render(const Scene& scene, const Pose& pose, double t_s, Frame& out);
  // Only step 1 (and the nearest depth): `out` gets the quad ids, depths and both gate counts
  // (equal to render()'s), and an all-zero intensity. Labels need no more (about a tenth of a
  // render).
  void render_visibility(const Scene& scene, const Pose& pose, double t_s, Frame& out);
  const PinholeCamera& camera() const { return camera_; }

  // Per-quad linear forms in pixel coordinates (x, y) of a pixel position (not index):
  //   w = wx x + wy y + w0; u = (ux x + uy y + u0) / w; v likewise; depth = depth_num / w,
  // signs chosen so that depth_num > 0 (then w > 0 in front of the camera). Visibility needs no
  // division: inverse depth id = w / depth_num and the inside tests 0 <= U <= u_len W are linear.
  struct QuadForms {
    float wx, wy, w0, ux, uy, u0, vx, vy, v0;
    float idx, idy, id0;    // inverse depth [1/m]
    float depth_num;        // N . C
    float u_len, v_len;     // [m]
    int x0, x1, y0, y1;     // pixel index range to scan (inclusive), empty if x0 > x1
    int corners = 0;        // projected outline after near clipping (convex, <= 5 corners)
    float corner_x[5], corner_y[5];
    // Inverse depth of the hit at pixel position (x, y), or 0 when the ray misses the quad.
    float hit(float x, float y, float max_inverse_depth) const {
      const float w = wx * x + wy * y + w0;
      const float u = ux * x + uy * y + u0;
      const float v = vx * x + vy * y + v0;
      const float id = idx * x + idy * y + id0;
      const bool in = id > 0 && id <= max_inverse_depth && u >= 0 && u <= u_len * w && v >= 0 &&
                      v <= v_len * w;
      return in ? id : 0.0f;
    }
  };

 private:
  void draw(const Scene& scene, const Pose& pose, double t_s, Frame& out, bool shaded);
  void setup_quads(const Scene& scene, const CameraPose& cam);
  float shade_at(const Scene& scene, int q, float x, float y, float footprint_scale) const;

  // Per-quad shading constants in float (checker textures without variation take a fast path).
  struct QuadShade {
    float inv_cell = 1;   // 1 / cell_m
    float dark = 0;       // albedo_a * shade * light
    float bright = 0;     // albedo_b * shade * light
    bool plain = true;    // no smooth variation term
  };

  PinholeCamera camera_;
  RenderConfig config_;
  std::vector<QuadForms> forms_;
  std::vector<QuadShade> shades_;
  std::vector<uint8_t> edge_;
  float light_ = 1;
  int lanes_ = 1;  // resolved simd_lanes
};

}  // namespace evrace::sim
