#pragma once
// The drone's event camera: components/sim's simulator fed with the poses the flight model flies
// (camera mount and lens of the paper's DAVIS240 drone by default). Poses must be added ahead of
// the time events are asked for (lookahead_ns(): the simulator looks a sample interval and 1 ms
// ahead); in between, poses are interpolated (position linearly, attitude by slerp).

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "evrace/events/boxes.hpp"
#include "evrace/events/event.hpp"
#include "evrace/flightsim/track.hpp"
#include "evrace/sim/simulator.hpp"
#include "evrace/sim/trajectory.hpp"

namespace evrace::flightsim {

// Poses by time, interpolated; holds the first and last pose outside the recorded span. Keeps
// the last keep_s seconds. Not thread-safe: one thread adds poses and runs the simulator.
class PoseHistory : public sim::Trajectory {
 public:
  explicit PoseHistory(double keep_s = 2.0) : keep_s_(keep_s) {}
  void add(double t_s, const sim::Pose& pose);  // t_s increasing; throws otherwise
  sim::Pose pose_at(double t_s) const override;
  double latest_s() const { return samples_.empty() ? 0.0 : samples_.back().t_s; }

 private:
  struct Sample {
    double t_s;
    Eigen::Vector3d position;
    Eigen::Quaterniond rotation;
  };
  double keep_s_;
  std::deque<Sample> samples_;
};

// The simulator's configuration for the flight camera: defaults, the DAVIS240 sensor (60 x 50
// deg, its noise) at `threshold`, and the light level (1 = 100 %).
sim::SimConfig flight_camera_config(double light_level = 1.0, double threshold = 0.3);

class FlightCamera {
 public:
  // The scene is the track's room and gates lit by config.scene.lights; config.trajectory is
  // not used. Throws std::invalid_argument for a bad configuration.
  FlightCamera(const Track& track, const sim::SimConfig& config);

  void add_pose(double t_s, const sim::Pose& pose) { poses_->add(t_s, pose); }
  // Events (time ordered) and truth boxes (class 0, track_id = gate index) up to t_ns.
  void run_until(int64_t t_ns, std::vector<events::Event>& events,
                 std::vector<events::Box>& boxes);
  // How far the last added pose must lie beyond a run_until time.
  int64_t lookahead_ns() const;

  const sim::Simulator& simulator() const { return *simulator_; }
  events::Resolution resolution() const { return simulator_->resolution(); }

 private:
  sim::SimConfig config_;
  std::shared_ptr<PoseHistory> poses_;
  std::unique_ptr<sim::Simulator> simulator_;
};

}  // namespace evrace::flightsim
