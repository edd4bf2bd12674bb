#pragma once
// Camera (body) trajectories: pose at any time t (seconds from the start of the recording).

#include <mutex>
#include <vector>

#include "evrace/sim/pose.hpp"
#include "evrace/sim/scene.hpp"

namespace evrace::sim {

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual Pose pose_at(double t_s) const = 0;
};

// Hovering at `position` and turning at a constant yaw rate (the paper's spin test, 0.5-3 rad/s).
class SpinInPlace : public Trajectory {
 public:
  SpinInPlace(const Eigen::Vector3d& position, double yaw0_rad, double yaw_rate_radps);
  Pose pose_at(double t_s) const override;

 private:
  Eigen::Vector3d position_;
  double yaw0_;
  double rate_;
};

// Pose set from outside (closed-loop flight): pose_at returns the latest pose set, whatever t.
// set() may be called from another thread.
class ExternalPose : public Trajectory {
 public:
  explicit ExternalPose(const Pose& initial);
  void set(const Pose& pose);
  Pose pose_at(double t_s) const override;

 private:
  mutable std::mutex mutex_;
  Pose pose_;
};

struct Keyframe {
  double t_s = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0, pitch = 0, roll = 0;  // [rad], yaw unwrapped (continuous)
};

// C1 cubic Hermite spline through keyframes (tangents by finite differences). Periodic: the path
// repeats with the last keyframe's pose equal to the first one's (yaw may differ by 2 pi k);
// otherwise it holds the end poses outside [t_first, t_last].
class KeyframePath : public Trajectory {
 public:
  KeyframePath(std::vector<Keyframe> keyframes, bool periodic);
  Pose pose_at(double t_s) const override;
  double duration_s() const { return keys_.back().t_s - keys_.front().t_s; }
  const std::vector<Keyframe>& keyframes() const { return keys_; }

 private:
  std::vector<Keyframe> keys_;
  bool periodic_;
};

struct RandomPathConfig {
  double duration_s = 60;        // [s] 0.1..1e5
  double speed_min_mps = 0.5;    // linear speed range between waypoints [m/s]
  double speed_max_mps = 4.0;
  double yaw_rate_max_radps = 2.0;  // largest yaw rate between waypoints [rad/s]
  double tilt_max_rad = 0.25;    // roll and pitch range [rad]
  double height_min_m = 0.6;     // [m]
  double height_max_m = 3.0;
  double wall_margin_m = 0.8;    // waypoints stay this far from the walls [m]
};

// Random smooth path through uniformly drawn waypoints in the room, seeded.
KeyframePath random_path(const Room& room, const RandomPathConfig& cfg, uint64_t seed);

// Closed race line through every gate (approach 1.5 m before, the centre, 1.5 m after), flown at
// `speed_mps` and looking along the direction of flight; repeats lap after lap.
KeyframePath race_line(const std::vector<Gate>& gates, double speed_mps);

}  // namespace evrace::sim
