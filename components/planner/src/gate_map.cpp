#include "evrace/planner/gate_map.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

namespace evrace::planner {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double number(const YAML::Node& gate, const std::string& key, const std::string& where) {
  const YAML::Node v = gate[key];
  if (!v) throw std::runtime_error(fmt::format("{}: missing key '{}'", where, key));
  try {
    return v.as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(fmt::format("{}: {} = '{}' is not a number", where, key, v.Scalar()));
  }
}

}  // namespace

void validate(const GateMap& map) {
  if (map.gates.empty()) throw std::invalid_argument("gate map: no gates");
  for (size_t i = 0; i < map.gates.size(); ++i) {
    const MappedGate& g = map.gates[i];
    for (auto [name, v] : {std::pair{"north", g.north}, {"east", g.east}, {"down", g.down},
                           {"yaw", g.yaw}, {"inner_m", g.inner_m}}) {
      if (!std::isfinite(v)) throw std::invalid_argument(fmt::format("gate map: gate {} {} = {}", i, name, v));
    }
    if (!(g.inner_m > 0 && g.inner_m <= 100)) {
      throw std::invalid_argument(fmt::format("gate map: gate {} inner_m = {} is out of range (0, 100]", i, g.inner_m));
    }
  }
}

GateMap load_gate_map(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(fmt::format("{}: cannot read the gate map", path));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(fmt::format("{}: not YAML: {}", path, e.what()));
  }
  const YAML::Node gates = root.IsMap() ? root["gates"] : YAML::Node();
  if (!gates || !gates.IsSequence()) throw std::runtime_error(fmt::format("{}: no 'gates' list", path));
  GateMap map;
  static const std::set<std::string> kKeys = {"north", "east", "down", "yaw_deg", "inner_m"};
  for (size_t i = 0; i < gates.size(); ++i) {
    const std::string where = fmt::format("{}: gate {}", path, i);
    const YAML::Node g = gates[i];
    if (!g.IsMap()) throw std::runtime_error(where + ": not a map");
    for (const auto& kv : g) {
      const std::string key = kv.first.as<std::string>();
      if (!kKeys.count(key)) throw std::runtime_error(fmt::format("{}: unknown key '{}'", where, key));
    }
    MappedGate m;
    m.north = number(g, "north", where);
    m.east = number(g, "east", where);
    m.down = number(g, "down", where);
    m.yaw = number(g, "yaw_deg", where) * kDeg;
    m.inner_m = g["inner_m"] ? number(g, "inner_m", where) : m.inner_m;
    map.gates.push_back(m);
  }
  try {
    validate(map);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
  }
  return map;
}

std::string gate_map_yaml(const GateMap& map) {
  std::string out =
      "# Gate map (components/planner/include/evrace/planner/gate_map.hpp): PX4 local NED [m],\n"
      "# yaw of each gate's normal (the direction of passage) [deg from north, clockwise].\n"
      "gates:\n";
  for (const MappedGate& g : map.gates) {
    out += fmt::format("  - {{north: {:.3f}, east: {:.3f}, down: {:.3f}, yaw_deg: {:.2f}, inner_m: {:.3f}}}\n",
                       g.north, g.east, g.down, g.yaw / kDeg, g.inner_m);
  }
  return out;
}

double wrap_angle(double rad) {
  double a = std::remainder(rad, 2 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

double bearing_to(const MappedGate& gate, const MapPose& pose) {
  return wrap_angle(std::atan2(gate.east - pose.east, gate.north - pose.north) - pose.yaw);
}

double box_bearing(double centre_x_px, double width_px, double hfov_rad) {
  const double f = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  return std::atan((centre_x_px - 0.5 * width_px) / f);
}

double along_normal(const MappedGate& gate, double north, double east) {
  return (north - gate.north) * std::cos(gate.yaw) + (east - gate.east) * std::sin(gate.yaw);
}

double across_normal(const MappedGate& gate, double north, double east) {
  return -(north - gate.north) * std::sin(gate.yaw) + (east - gate.east) * std::cos(gate.yaw);
}

bool crossed(const MappedGate& gate, const MapPose& from, const MapPose& to, double margin_m) {
  const double s0 = along_normal(gate, from.north, from.east);
  const double s1 = along_normal(gate, to.north, to.east);
  if (!(s0 < 0 && s1 >= 0)) return false;
  const double t = -s0 / (s1 - s0);
  const double lateral = across_normal(gate, from.north + t * (to.north - from.north),
                                       from.east + t * (to.east - from.east));
  const double d = from.down + t * (to.down - from.down) - gate.down;
  const double half = 0.5 * gate.inner_m + margin_m;
  return std::abs(lateral) <= half && std::abs(d) <= half;
}

}  // namespace evrace::planner
