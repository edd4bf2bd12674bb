#pragma once
// The scene: a lab-like box room (textured floor, walls, ceiling) with square racing gates, lit by
// a global light level with optional mains flicker. Everything is a planar textured quad.
// World frame: see pose.hpp (metres, z up, floor z = 0; the room spans [0, length] x [0, width]).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "evrace/sim/texture.hpp"

namespace evrace::sim {

// Rectangle corner + edge_u * s + edge_v * r for s, r in [0, 1]; surface coordinates (u, v) in
// metres along the two edges. Seen from both sides.
struct Quad {
  Eigen::Vector3d corner;
  Eigen::Vector3d edge_u;
  Eigen::Vector3d edge_v;
  int texture = 0;     // index into Scene::textures
  float shade = 1.0f;  // fixed lighting factor of this surface (orientation to the lights)
  int gate = -1;       // index into Scene::gates when this quad is part of a gate's frame, else -1
};

struct Gate {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // centre of the opening [m]
  double yaw = 0;           // the gate's normal points along (cos yaw, sin yaw, 0) [rad]
  double inner_m = 1.5;     // side of the square opening [m]
  double frame_m = 0.2;     // width of the frame bars [m]
  double outer_m() const { return inner_m + 2 * frame_m; }
  // Outer frame corners in world (counter-clockwise seen along the normal); the label box is
  // the projection of these four points.
  std::vector<Eigen::Vector3d> outer_corners() const;
  Eigen::Vector3d lateral() const;  // unit vector along the gate's horizontal bars
};

struct Room {
  double length_m = 16;  // along world x
  double width_m = 10;   // along world y
  double height_m = 4;   // along world z
};

// Light level and flicker: irradiance factor level * (1 + depth * sin(2 pi f t)).
struct Lights {
  double level = 1.0;          // 1 = 100 % (the paper's "100light"), 0.5 = "50light"
  double flicker_hz = 0.0;     // 0 = steady; mains-driven lamps flicker at 100 or 120 Hz
  double flicker_depth = 0.0;  // 0..1
  double factor(double t_s) const;
};

struct Scene {
  Room room;
  Lights lights;
  double white_dn = 200;  // sensor grey level of albedo 1 at level 1 (sets where lin-log starts)
  std::vector<Texture> textures;
  std::vector<Gate> gates;
  std::vector<Quad> quads;  // room first, then gates in gate order
};

struct GateLayoutConfig {
  int count = 4;                      // 0..32
  double centre_height_min_m = 1.3;   // opening centre height range [m]
  double centre_height_max_m = 2.2;
  double wall_margin_m = 1.5;         // keep gates this far from the walls [m]
  double min_spacing_m = 2.5;         // between gate centres [m]
  double yaw_jitter_rad = 0.6;        // random yaw around the course direction [rad]
};

// Builds the room quads and textures plus the given gates (with two legs each down to the floor).
// Throws std::invalid_argument if a gate lies outside the room.
Scene make_scene(const Room& room, const Lights& lights, const std::vector<Gate>& gates);

// Random gates placed around the room in a loop (a course), seeded; throws std::invalid_argument
// if the room is too small for the count and spacing.
std::vector<Gate> random_gate_layout(const Room& room, const GateLayoutConfig& cfg, uint64_t seed);

// "Gate moved" variant: every gate shifted by up to max_shift_m horizontally and turned by up to
// max_yaw_rad, staying inside the room margins; seeded.
std::vector<Gate> move_gates(const std::vector<Gate>& gates, const Room& room,
                             const GateLayoutConfig& cfg, double max_shift_m, double max_yaw_rad,
                             uint64_t seed);

}  // namespace evrace::sim
