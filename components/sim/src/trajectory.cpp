#include "evrace/sim/trajectory.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "evrace/sim/random.hpp"

namespace evrace::sim {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

Vec6 state(const Keyframe& k) {
  Vec6 s;
  s << k.position, k.yaw, k.pitch, k.roll;
  return s;
}

double wrap_near(double angle, double reference) {
  return reference + std::remainder(angle - reference, 2.0 * std::numbers::pi);
}

}  // namespace

SpinInPlace::SpinInPlace(const Eigen::Vector3d& position, double yaw0_rad, double yaw_rate_radps)
    : position_(position), yaw0_(yaw0_rad), rate_(yaw_rate_radps) {}

Pose SpinInPlace::pose_at(double t_s) const {
  return pose_from_ypr(position_, yaw0_ + rate_ * t_s, 0, 0);
}

ExternalPose::ExternalPose(const Pose& initial) : pose_(initial) {}

void ExternalPose::set(const Pose& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  pose_ = pose;
}

Pose ExternalPose::pose_at(double /*t_s*/) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pose_;
}

KeyframePath::KeyframePath(std::vector<Keyframe> keyframes, bool periodic)
    : keys_(std::move(keyframes)), periodic_(periodic) {
  if (keys_.size() < 2) {
    throw std::invalid_argument(fmt::format("a path needs 2 keyframes or more, got {}", keys_.size()));
  }
  for (size_t i = 1; i < keys_.size(); ++i) {
    if (!(keys_[i].t_s > keys_[i - 1].t_s)) {
      throw std::invalid_argument(fmt::format("path keyframe {} time {} s does not follow {} s", i,
                                              keys_[i].t_s, keys_[i - 1].t_s));
    }
  }
}

Pose KeyframePath::pose_at(double t_s) const {
  const double t0 = keys_.front().t_s, t1 = keys_.back().t_s, period = t1 - t0;
  double t = t_s;
  double yaw_offset = 0;
  if (periodic_) {
    const double laps = std::floor((t - t0) / period);
    t -= laps * period;
    yaw_offset = laps * (keys_.back().yaw - keys_.front().yaw);
  } else {
    t = std::clamp(t, t0, t1);
  }
  const size_t n = keys_.size();
  size_t i = static_cast<size_t>(
      std::upper_bound(keys_.begin(), keys_.end(), t,
                       [](double v, const Keyframe& k) { return v < k.t_s; }) -
      keys_.begin());
  i = std::clamp<size_t>(i, 1, n - 1) - 1;  // segment [i, i + 1]
  // Neighbours for the tangents; periodic paths wrap (the last keyframe repeats the first).
  auto at = [&](long j, double& time) -> Vec6 {
    const long last = static_cast<long>(n) - 1;
    if (!periodic_) {
      const long c = std::clamp(j, 0L, last);
      time = keys_[static_cast<size_t>(c)].t_s;
      return state(keys_[static_cast<size_t>(c)]);
    }
    double dt = 0, dyaw = 0;
    while (j < 0) {
      j += last;
      dt -= period;
      dyaw -= keys_.back().yaw - keys_.front().yaw;
    }
    while (j > last) {
      j -= last;
      dt += period;
      dyaw += keys_.back().yaw - keys_.front().yaw;
    }
    Vec6 s = state(keys_[static_cast<size_t>(j)]);
    s(3) += dyaw;
    time = keys_[static_cast<size_t>(j)].t_s + dt;
    return s;
  };
  const long li = static_cast<long>(i);
  double ta = 0, tb = 0, tc = 0, td = 0;
  const Vec6 a = at(li - 1, ta), b = at(li, tb), c = at(li + 1, tc), d = at(li + 2, td);
  const double h = tc - tb;
  const Vec6 mb = (tc > ta) ? Vec6((c - a) / (tc - ta)) : Vec6((c - b) / h);
  const Vec6 mc = (td > tb) ? Vec6((d - b) / (td - tb)) : Vec6((c - b) / h);
  const double s = (t - tb) / h, s2 = s * s, s3 = s2 * s;
  const Vec6 p = (2 * s3 - 3 * s2 + 1) * b + (s3 - 2 * s2 + s) * h * mb + (-2 * s3 + 3 * s2) * c +
                 (s3 - s2) * h * mc;
  return pose_from_ypr(p.head<3>(), p(3) + yaw_offset, p(4), p(5));
}

KeyframePath random_path(const Room& room, const RandomPathConfig& cfg, uint64_t seed) {
  if (!(cfg.speed_min_mps > 0 && cfg.speed_max_mps >= cfg.speed_min_mps)) {
    throw std::invalid_argument(fmt::format("random path speeds {}..{} m/s are not a positive range",
                                            cfg.speed_min_mps, cfg.speed_max_mps));
  }
  const double lo_x = cfg.wall_margin_m, hi_x = room.length_m - cfg.wall_margin_m;
  const double lo_y = cfg.wall_margin_m, hi_y = room.width_m - cfg.wall_margin_m;
  const double lo_z = cfg.height_min_m, hi_z = std::min(cfg.height_max_m, room.height_m - 0.3);
  if (!(lo_x < hi_x && lo_y < hi_y && lo_z < hi_z)) {
    throw std::invalid_argument(fmt::format(
        "random path: room {} x {} x {} m leaves no space for margin {} m and heights {}..{} m",
        room.length_m, room.width_m, room.height_m, cfg.wall_margin_m, cfg.height_min_m,
        cfg.height_max_m));
  }
  Rng rng(seed);
  std::vector<Keyframe> keys;
  Keyframe k;
  k.position = {rng.uniform(lo_x, hi_x), rng.uniform(lo_y, hi_y), rng.uniform(lo_z, hi_z)};
  k.yaw = rng.uniform(-std::numbers::pi, std::numbers::pi);
  keys.push_back(k);
  while (keys.back().t_s < cfg.duration_s) {
    Keyframe next;
    // Short hops (<= 3 m) so that speed and turn rate vary often.
    Eigen::Vector3d target;
    do {
      target = {rng.uniform(lo_x, hi_x), rng.uniform(lo_y, hi_y), rng.uniform(lo_z, hi_z)};
    } while ((target - keys.back().position).norm() > 3.0 ||
             (target - keys.back().position).norm() < 0.3);
    next.position = target;
    const double speed = rng.uniform(cfg.speed_min_mps, cfg.speed_max_mps);
    const double dt = (target - keys.back().position).norm() / speed;
    next.t_s = keys.back().t_s + dt;
    next.yaw = keys.back().yaw + rng.uniform(-1, 1) * cfg.yaw_rate_max_radps * dt;
    next.pitch = rng.uniform(-cfg.tilt_max_rad, cfg.tilt_max_rad);
    next.roll = rng.uniform(-cfg.tilt_max_rad, cfg.tilt_max_rad);
    keys.push_back(next);
  }
  return KeyframePath(std::move(keys), false);
}

KeyframePath race_line(const std::vector<Gate>& gates, double speed_mps) {
  if (gates.empty()) throw std::invalid_argument("race line: the scene has no gates");
  if (!(speed_mps > 0)) {
    throw std::invalid_argument(fmt::format("race line speed {} m/s is not positive", speed_mps));
  }
  std::vector<Eigen::Vector3d> points;
  for (const Gate& g : gates) {
    const Eigen::Vector3d normal(std::cos(g.yaw), std::sin(g.yaw), 0);
    points.push_back(g.centre - 1.5 * normal);
    points.push_back(g.centre);
    points.push_back(g.centre + 1.5 * normal);
  }
  points.push_back(points.front());  // close the lap
  std::vector<Keyframe> keys;
  double t = 0, yaw = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    Keyframe k;
    k.position = points[i];
    if (i > 0) t += (points[i] - points[i - 1]).norm() / speed_mps;
    k.t_s = t;
    // Look where the path goes next (for the closing keyframe: where the first one looked).
    const Eigen::Vector3d dir = points[(i + 1) % (points.size() - 1)] - points[i];
    const double heading = std::atan2(dir.y(), dir.x());
    yaw = (i == 0) ? heading : wrap_near(heading, yaw);
    k.yaw = yaw;
    keys.push_back(k);
  }
  // The closing keyframe must be the first pose (yaw equal modulo 2 pi).
  keys.back().yaw = wrap_near(keys.front().yaw, keys[keys.size() - 2].yaw);
  return KeyframePath(std::move(keys), true);
}

}  // namespace evrace::sim
