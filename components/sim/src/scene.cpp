#include "evrace/sim/scene.hpp"

#include <fmt/core.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "evrace/sim/random.hpp"

namespace evrace::sim {

namespace {

enum TextureId { kFloor = 0, kWall = 1, kCeiling = 2, kGateFrame = 3, kGateLeg = 4 };

std::vector<Texture> default_textures() {
  std::vector<Texture> t(5);
  t[kFloor] = Texture{0.6, 0.22, 0.42, 0.0, 4.0};       // tiled floor
  t[kWall] = Texture{1.2, 0.50, 0.62, 0.0, 2.5};        // panelled walls
  t[kCeiling] = Texture{1.0, 0.55, 0.66, 0.0, 1.0};     // ceiling tiles
  t[kGateFrame] = Texture{0.1, 0.06, 0.90, 0.0, 1.0};   // black/white checker of the frame
  t[kGateLeg] = Texture{1.0, 0.15, 0.15, 0.0, 1.0};     // plain dark stands
  return t;
}

void add_quad(Scene& s, Eigen::Vector3d corner, Eigen::Vector3d eu, Eigen::Vector3d ev, int tex,
              float shade, int gate) {
  s.quads.push_back(Quad{corner, eu, ev, tex, shade, gate});
}

bool inside_margins(const Eigen::Vector3d& c, const Room& room, double margin) {
  return c.x() >= margin && c.x() <= room.length_m - margin && c.y() >= margin &&
         c.y() <= room.width_m - margin;
}

bool spaced(const std::vector<Gate>& gates, size_t upto, const Eigen::Vector3d& c, double d) {
  for (size_t j = 0; j < upto; ++j) {
    if ((gates[j].centre.head<2>() - c.head<2>()).norm() < d) return false;
  }
  return true;
}

}  // namespace

Eigen::Vector3d Gate::lateral() const { return {-std::sin(yaw), std::cos(yaw), 0.0}; }

std::vector<Eigen::Vector3d> Gate::outer_corners() const {
  const Eigen::Vector3d l = lateral() * (0.5 * outer_m());
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ() * (0.5 * outer_m());
  return {centre - l - z, centre + l - z, centre + l + z, centre - l + z};
}

double Lights::factor(double t_s) const {
  double f = level;
  if (flicker_hz > 0 && flicker_depth > 0) {
    f *= 1.0 + flicker_depth * std::sin(2.0 * std::numbers::pi * flicker_hz * t_s);
  }
  return f;
}

Scene make_scene(const Room& room, const Lights& lights, const std::vector<Gate>& gates) {
  if (!(room.length_m > 1 && room.width_m > 1 && room.height_m > 1)) {
    throw std::invalid_argument(fmt::format("room {} x {} x {} m: every side must exceed 1 m",
                                            room.length_m, room.width_m, room.height_m));
  }
  Scene s;
  s.room = room;
  s.lights = lights;
  s.textures = default_textures();
  s.gates = gates;
  const double L = room.length_m, W = room.width_m, H = room.height_m;
  const Eigen::Vector3d ex(L, 0, 0), ey(0, W, 0), ez(0, 0, H);
  add_quad(s, {0, 0, 0}, ex, ey, kFloor, 0.9f, -1);
  add_quad(s, {0, 0, H}, ex, ey, kCeiling, 0.45f, -1);
  add_quad(s, {0, 0, 0}, ey, ez, kWall, 0.7f, -1);
  add_quad(s, {L, 0, 0}, ey, ez, kWall, 0.75f, -1);
  add_quad(s, {0, 0, 0}, ex, ez, kWall, 0.6f, -1);
  add_quad(s, {0, W, 0}, ex, ez, kWall, 0.65f, -1);

  for (size_t g = 0; g < gates.size(); ++g) {
    const Gate& gate = gates[g];
    const double o = 0.5 * gate.outer_m();
    const double i = 0.5 * gate.inner_m;
    const double f = gate.frame_m;
    if (!(gate.inner_m > 0 && f > 0)) {
      throw std::invalid_argument(
          fmt::format("gate {}: inner_m {} and frame_m {} must be positive", g, gate.inner_m, f));
    }
    const Eigen::Vector3d& c = gate.centre;
    if (c.x() - o < 0 || c.x() + o > L || c.y() - o < 0 || c.y() + o > W || c.z() + o > H ||
        c.z() - o < 0) {
      throw std::invalid_argument(fmt::format("gate {} at ({:.2f}, {:.2f}, {:.2f}) m does not fit "
                                              "in the room {} x {} x {} m",
                                              g, c.x(), c.y(), c.z(), L, W, H));
    }
    const Eigen::Vector3d l = gate.lateral();
    const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    const int id = static_cast<int>(g);
    add_quad(s, c - o * l + i * z, 2 * o * l, f * z, kGateFrame, 1.0f, id);   // top bar
    add_quad(s, c - o * l - o * z, 2 * o * l, f * z, kGateFrame, 1.0f, id);   // bottom bar
    add_quad(s, c - o * l - i * z, f * l, 2 * i * z, kGateFrame, 1.0f, id);   // left post
    add_quad(s, c + i * l - i * z, f * l, 2 * i * z, kGateFrame, 1.0f, id);   // right post
    const double leg_h = c.z() - o;
    if (leg_h > 1e-3) {  // stands: not part of the labelled frame
      const Eigen::Vector3d down(0, 0, -leg_h);
      add_quad(s, c - o * l - o * z + down, 0.1 * l, -down, kGateLeg, 0.8f, -1);
      add_quad(s, c + (o - 0.1) * l - o * z + down, 0.1 * l, -down, kGateLeg, 0.8f, -1);
    }
  }
  return s;
}

std::vector<Gate> random_gate_layout(const Room& room, const GateLayoutConfig& cfg,
                                     uint64_t seed) {
  if (cfg.count < 0 || cfg.count > 32) {
    throw std::invalid_argument(fmt::format("gate count {} is not in 0..32", cfg.count));
  }
  const double rx = 0.5 * room.length_m - cfg.wall_margin_m;
  const double ry = 0.5 * room.width_m - cfg.wall_margin_m;
  if (cfg.count > 0 && (rx <= 0 || ry <= 0)) {
    throw std::invalid_argument(fmt::format(
        "room {} x {} m leaves no space inside wall_margin_m {}", room.length_m, room.width_m,
        cfg.wall_margin_m));
  }
  Rng rng(seed);
  std::vector<Gate> gates(static_cast<size_t>(cfg.count));
  const double step = 2.0 * std::numbers::pi / std::max(cfg.count, 1);
  const double phase = rng.uniform(0, 2.0 * std::numbers::pi);
  for (size_t g = 0; g < gates.size(); ++g) {
    bool placed = false;
    for (int attempt = 0; attempt < 200 && !placed; ++attempt) {
      // Around an ellipse (a loop course), jittered in angle and radius.
      const double a = phase + step * static_cast<double>(g) + rng.uniform(-0.3, 0.3) * step;
      const double k = rng.uniform(0.6, 1.0);
      Gate gate;
      gate.centre = {0.5 * room.length_m + k * rx * std::cos(a),
                     0.5 * room.width_m + k * ry * std::sin(a),
                     rng.uniform(cfg.centre_height_min_m, cfg.centre_height_max_m)};
      // Course direction: tangent of the ellipse, so the race line passes through the opening.
      const double tangent = std::atan2(ry * std::cos(a), -rx * std::sin(a));
      gate.yaw = tangent + rng.uniform(-cfg.yaw_jitter_rad, cfg.yaw_jitter_rad);
      if (inside_margins(gate.centre, room, cfg.wall_margin_m) &&
          spaced(gates, g, gate.centre, cfg.min_spacing_m)) {
        gates[g] = gate;
        placed = true;
      }
    }
    if (!placed) {
      throw std::invalid_argument(fmt::format(
          "cannot place {} gates {} m apart in a {} x {} m room (wall margin {} m)", cfg.count,
          cfg.min_spacing_m, room.length_m, room.width_m, cfg.wall_margin_m));
    }
  }
  return gates;
}

std::vector<Gate> move_gates(const std::vector<Gate>& gates, const Room& room,
                             const GateLayoutConfig& cfg, double max_shift_m, double max_yaw_rad,
                             uint64_t seed) {
  Rng rng(seed);
  std::vector<Gate> moved = gates;
  for (Gate& g : moved) {
    const double r = max_shift_m * std::sqrt(rng.uniform());
    const double a = rng.uniform(0, 2.0 * std::numbers::pi);
    g.centre.x() = std::clamp(g.centre.x() + r * std::cos(a), cfg.wall_margin_m,
                              room.length_m - cfg.wall_margin_m);
    g.centre.y() = std::clamp(g.centre.y() + r * std::sin(a), cfg.wall_margin_m,
                              room.width_m - cfg.wall_margin_m);
    g.yaw += rng.uniform(-max_yaw_rad, max_yaw_rad);
  }
  return moved;
}

}  // namespace evrace::sim
