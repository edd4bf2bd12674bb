#pragma once
// A map of the track's gates and the drone's pose, in PX4's local NED frame (x north, y east,
// z down; yaw from north, clockwise), for the map-aided planner (beyond the paper, whose planner
// is purely reactive). Racing drones are given the gate map of their track; a VIO or PX4's EKF
// gives the pose. The map says where to look, which of the boxes in view is the next gate, and
// when the drone has gone through it; the image still steers (the map is a prior, it may be off
// by a metre: the bench adds noise to it).
// File format (YAML): gates in race order, each a centre [m] NED, the yaw of its normal (the
// direction the drone flies through it) [deg] and the side of its opening [m]:
//   gates:
//     - {north: 3.0, east: 1.5, down: -1.5, yaw_deg: 90.0, inner_m: 1.5}

#include <cstdint>
#include <string>
#include <vector>

namespace evrace::planner {

struct MappedGate {
  double north = 0, east = 0, down = 0;  // [m] centre of the opening
  double yaw = 0;                        // [rad] heading of the normal (direction of passage)
  double inner_m = 1.5;                  // [m] side of the square opening
};

struct GateMap {
  std::vector<MappedGate> gates;  // race order
};

// Throws std::runtime_error naming the file, the gate index, the key and the bad value.
GateMap load_gate_map(const std::string& path);
std::string gate_map_yaml(const GateMap& map);  // what load_gate_map reads
// Throws std::invalid_argument naming the gate and field (non-finite, inner_m <= 0, empty map).
void validate(const GateMap& map);

struct MapPose {
  double north = 0, east = 0, down = 0;  // [m]
  double yaw = 0;                        // [rad] heading, NED
};

double wrap_angle(double rad);  // to (-pi, pi]
// Horizontal angle from the drone's heading to the gate's centre [rad], positive to the right.
double bearing_to(const MappedGate& gate, const MapPose& pose);
// Horizontal angle from the optical axis to a box centre [rad], positive to the right, for a
// forward-looking pinhole camera of hfov_rad over width_px.
double box_bearing(double centre_x_px, double width_px, double hfov_rad);
// A horizontal point in the gate's own frame [m]: along its normal (> 0 once through it) and
// across it (along its bars, to the right of the direction of passage).
double along_normal(const MappedGate& gate, double north, double east);
double across_normal(const MappedGate& gate, double north, double east);
// The straight path from -> to crosses the gate's plane in the direction of passage, within
// inner_m / 2 + margin_m of its centre (both axes).
bool crossed(const MappedGate& gate, const MapPose& from, const MapPose& to, double margin_m);

}  // namespace evrace::planner
