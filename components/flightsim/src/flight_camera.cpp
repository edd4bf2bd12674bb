#include "evrace/flightsim/flight_camera.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <stdexcept>

#include "evrace/sim/dataset.hpp"

namespace evrace::flightsim {

void PoseHistory::add(double t_s, const sim::Pose& pose) {
  if (!samples_.empty() && !(t_s > samples_.back().t_s)) {
    throw std::invalid_argument(fmt::format("pose history: time {} s is not after {} s", t_s,
                                            samples_.back().t_s));
  }
  samples_.push_back({t_s, pose.position, Eigen::Quaterniond(pose.rotation).normalized()});
  while (samples_.size() > 2 && samples_[1].t_s < t_s - keep_s_) samples_.pop_front();
}

sim::Pose PoseHistory::pose_at(double t_s) const {
  sim::Pose p;
  if (samples_.empty()) return p;
  auto after = std::upper_bound(samples_.begin(), samples_.end(), t_s,
                                [](double t, const Sample& s) { return t < s.t_s; });
  if (after == samples_.begin() || after == samples_.end()) {
    const Sample& s = after == samples_.begin() ? samples_.front() : samples_.back();
    p.position = s.position;
    p.rotation = s.rotation.toRotationMatrix();
    return p;
  }
  const Sample& a = *(after - 1);
  const Sample& b = *after;
  const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
  p.position = (1 - w) * a.position + w * b.position;
  p.rotation = a.rotation.slerp(w, b.rotation).toRotationMatrix();
  return p;
}

sim::SimConfig flight_camera_config(double light_level, double threshold) {
  sim::SimConfig c;
  sim::apply_davis240_sensor(c, threshold);
  c.scene.lights.level = light_level;
  return c;
}

FlightCamera::FlightCamera(const Track& track, const sim::SimConfig& config)
    : config_(config), poses_(std::make_shared<PoseHistory>()) {
  sim::validate(config_);
  sim::Scene scene = sim::make_scene(track.room, config_.scene.lights, track.gates);
  scene.white_dn = config_.scene.white_dn;
  simulator_ = std::make_unique<sim::Simulator>(std::move(scene), poses_, config_);
}

void FlightCamera::run_until(int64_t t_ns, std::vector<events::Event>& events,
                             std::vector<events::Box>& boxes) {
  simulator_->run_until(t_ns, events, boxes);
}

int64_t FlightCamera::lookahead_ns() const {
  return static_cast<int64_t>(1e9 / config_.sampling.min_rate_hz) + 2'000'000;
}

}  // namespace evrace::flightsim
