#pragma once
// The flight simulator node's parameters (node name "flightsim", params/flightsim.yaml), loaded
// with core's ParamFile. The defaults live here and in the library structs they nest
// (VelocityLoopParams as vehicle.*, Px4EmulatorParams as px4.*); the table gives unit, range and
// description of each key.

#include <string>
#include <vector>

#include "evrace/flightsim/multicopter.hpp"
#include "evrace/flightsim/px4_emulator.hpp"

namespace evrace::core {
class ParamFile;
template <typename Config>
class ParamTable;
}  // namespace evrace::core

namespace evrace::flightsim {

struct FlightsimParams {
  std::string track = "paper";       // "paper" | "random:SEED[:GATES]" (track_by_name)
  int laps = 1;
  double light = 1.0;                // light level of the room (1 = 100 %)
  double threshold = 0.3;            // event camera contrast threshold (log intensity)
  // The camera's slowest rendering rate: events come out 1 / camera_min_rate_hz + 2 ms after
  // their time (the simulator needs the pose ahead), a lag a real sensor does not have.
  double camera_min_rate_hz = 500;
  double physics_dt_s = 0.002;       // [s] physics step
  double odometry_rate_hz = 100;     // /fmu/out/vehicle_odometry and /flightsim/odometry
  double truth_rate_hz = 50;         // /flightsim/gate_truth (the oracle's boxes); 0 = off
  double status_rate_hz = 10;        // /fmu/out/vehicle_status (and on every change)
  double race_status_rate_hz = 5;    // /flightsim/race_status (and on every change)
  double packet_period_ms = 1;       // [ms] events per EventPacket, cut by sensor time
  std::string encoding = "evt3";     // EventPacket payload: "evt3" or "mono"
  std::string frame_id = "event_camera";
  double time_limit_s = 120;         // [s] sim time since start; then the race is a timeout
  double linger_s = 1.0;             // [s] keep publishing after the race ended, then stop
  VelocityLoopParams vehicle;
  Px4EmulatorParams px4;
};

// Every flightsim key with unit, range and description: what the loader checks, and the source
// of params/flightsim.yaml and the README's table (`evrace params flightsim`).
const core::ParamTable<FlightsimParams>& flightsim_param_table();

// Reads every key, checks ranges, calls finish(), then the cross-key rules (the track name
// parses, the vehicle limits validate). Throws core::ParamError naming the source, key and value.
FlightsimParams load_flightsim_params(core::ParamFile& file);
// Convenience: path may be empty (defaults only); overrides are "key:=value" (ROS -p syntax).
FlightsimParams load_flightsim_params(const std::string& path,
                                      const std::vector<std::string>& overrides);

}  // namespace evrace::flightsim
