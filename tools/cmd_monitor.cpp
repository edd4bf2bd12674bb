// evrace monitor: the race at a glance from the ground station, one status line per second, from
// what the participants publish: the referee (/flightsim/race_status: state, gate k/N, lap), the
// true speed (/flightsim/odometry), the detector's rate (/detector/detections), the planner's
// state (/planner/target) and the controller's event -> setpoint latency (/diagnostics,
// "controller: event_to_setpoint"). A participant like any ROS 2 tool: it only subscribes.
#include <fmt/core.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "commands.hpp"
#include "node_cli.hpp"
#include "diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h"
#include "evrace/core/clock.hpp"
#include "evrace/core/interfaces.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/msgs/checked_pubsub_type.hpp"
#include "evrace_msgs/msg/RaceStatusPubSubTypes.h"
#include "evrace_msgs/msg/TargetGatePubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "vision_msgs/msg/Detection2DArrayPubSubTypes.h"

namespace evrace::tools {

namespace {

template <class T>
using Checked = msgs::CheckedPubSubType<T>;

struct MonitorOptions {
  NodeCli node;
  double duration_s = 0;
  bool exit_at_end = false;
};

const char* race_state_name(uint8_t s) {
  namespace C = evrace_msgs::msg::RaceStatus_Constants;
  switch (s) {
    case C::STATE_IDLE: return "IDLE";
    case C::STATE_ARMING: return "ARMING";
    case C::STATE_TAKEOFF: return "TAKEOFF";
    case C::STATE_RACING: return "RACING";
    case C::STATE_FINISHED: return "FINISHED";
    case C::STATE_LANDING: return "LANDING";
    case C::STATE_ABORTED: return "ABORTED";
    default: return "?";
  }
}

const char* target_state_name(uint8_t s) {
  namespace C = evrace_msgs::msg::TargetGate_Constants;
  switch (s) {
    case C::STATE_SEARCHING: return "searching";
    case C::STATE_TRACKING: return "tracking";
    case C::STATE_HOLDING: return "holding";
    case C::STATE_PASSED: return "passed";
    default: return "?";
  }
}

// What the listeners saw, taken by the main thread once a second.
struct Seen {
  std::mutex mutex;
  std::optional<evrace_msgs::msg::RaceStatus> race;
  double speed = 0;
  uint64_t detection_messages = 0, boxes = 0;
  std::optional<uint8_t> target_state;
  std::optional<double> latency_p50_ms, latency_p99_ms;
};

std::string diag_value(const diagnostic_msgs::msg::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values()) {
    if (kv.key() == key) return kv.value();
  }
  return "";
}

// A KeyValue as a number; NaN when absent or not a number (another node's /diagnostics may hold
// anything, and nothing may throw on a listener thread).
double diag_number(const diagnostic_msgs::msg::DiagnosticStatus& s, const std::string& key) {
  const std::string v = diag_value(s, key);
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  return (v.empty() || end != v.c_str() + v.size()) ? std::nan("") : d;
}

void run_monitor(const MonitorOptions& o) {
  core::ShutdownSignal shutdown;
  core::ParticipantOptions po;
  po.node_name = "monitor";
  core::Participant participant(participant_options(po, o.node));
  Seen seen;
  namespace t = core::topics;
  core::Subscriber<Checked<evrace_msgs::msg::RaceStatusPubSubType>> race_sub(
      participant, t::kSimRaceStatus, [&](evrace_msgs::msg::RaceStatus& m) {
        std::lock_guard lock(seen.mutex);
        seen.race = m;
      });
  core::Subscriber<Checked<nav_msgs::msg::OdometryPubSubType>> odometry_sub(
      participant, t::kSimOdometry,
      [&](nav_msgs::msg::Odometry& m) {
        const auto& v = m.twist().twist().linear();
        std::lock_guard lock(seen.mutex);
        seen.speed = std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z());
      },
      core::profiles::sensor_reader);
  core::Subscriber<Checked<vision_msgs::msg::Detection2DArrayPubSubType>> detections_sub(
      participant, t::kDetections, [&](vision_msgs::msg::Detection2DArray& m) {
        std::lock_guard lock(seen.mutex);
        ++seen.detection_messages;
        seen.boxes += m.detections().size();
      });
  core::Subscriber<Checked<evrace_msgs::msg::TargetGatePubSubType>> target_sub(
      participant, t::kTarget, [&](evrace_msgs::msg::TargetGate& m) {
        std::lock_guard lock(seen.mutex);
        seen.target_state = m.state();
      });
  core::Subscriber<Checked<diagnostic_msgs::msg::DiagnosticArrayPubSubType>> diag_sub(
      participant, "/diagnostics", [&](diagnostic_msgs::msg::DiagnosticArray& m) {
        for (const auto& s : m.status()) {
          if (s.name() != "controller: event_to_setpoint") continue;
          const double rate = diag_number(s, "rate_hz"), p50 = diag_number(s, "latency_p50_ms"),
                       p99 = diag_number(s, "latency_p99_ms");
          if (!(rate > 0) || std::isnan(p50) || std::isnan(p99)) continue;  // none this second
          std::lock_guard lock(seen.mutex);
          seen.latency_p50_ms = p50;
          seen.latency_p99_ms = p99;
        }
      });
  fmt::print("evrace monitor: {}, {}, {}, {} and /diagnostics; Ctrl-C stops\n", t::kSimRaceStatus,
             t::kSimOdometry, t::kDetections, t::kTarget);
  std::fflush(stdout);
  const int64_t start = core::monotonic_ns();
  uint64_t last_messages = 0, last_boxes = 0;
  while (shutdown.wait_for(std::chrono::seconds(1))) {
    const double t_s = static_cast<double>(core::monotonic_ns() - start) * 1e-9;
    std::string line;
    bool ended = false;
    {
      std::lock_guard lock(seen.mutex);
      if (!seen.race) {
        line = "waiting for the flight simulator (/flightsim/race_status)";
      } else {
        const auto& r = *seen.race;
        namespace C = evrace_msgs::msg::RaceStatus_Constants;
        ended = r.state() == C::STATE_FINISHED || r.state() == C::STATE_ABORTED;
        const uint32_t passed = r.lap() * r.gate_count() + std::min(r.gate_index(), r.gate_count());
        line = fmt::format("{:8s} gate {}/{} lap {}/{} | {:4.1f} m/s | detections {:3d}/s ({} boxes) | "
                           "target {:9s} | event->setpoint {}",
                           race_state_name(r.state()), passed, r.gate_count() * r.lap_count(),
                           std::min(r.lap() + 1, r.lap_count()), r.lap_count(), seen.speed,
                           seen.detection_messages - last_messages, seen.boxes - last_boxes,
                           seen.target_state ? target_state_name(*seen.target_state) : "-",
                           seen.latency_p50_ms ? fmt::format("p50 {:.1f} p99 {:.1f} ms", *seen.latency_p50_ms,
                                                             seen.latency_p99_ms.value_or(0))
                                               : std::string("-"));
        if (!r.message().empty() && r.state() == C::STATE_ABORTED) line += " | " + r.message();
      }
      last_messages = seen.detection_messages;
      last_boxes = seen.boxes;
    }
    fmt::print("[race {:6.1f} s] {}\n", t_s, line);
    std::fflush(stdout);
    if (ended && o.exit_at_end) break;
    if (o.duration_s > 0 && t_s >= o.duration_s) break;
  }
}

}  // namespace

void register_monitor(CLI::App& app) {
  auto o = std::make_shared<MonitorOptions>();
  CLI::App* cmd = app.add_subcommand(
      "monitor", "The race at a glance (ground station): one line per second of referee state, gate "
                 "k/N, speed, detections/s, the planner's target and event->setpoint latency");
  add_node_cli(*cmd, o->node);
  cmd->add_option("--duration-s", o->duration_s, "Stop after this many seconds (0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--exit-at-end", o->exit_at_end, "Stop once the referee reports the race finished or aborted");
  cmd->callback([o] { run_monitor(*o); });
}

}  // namespace evrace::tools
