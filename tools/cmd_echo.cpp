// evrace echo: subscribe to an EventPacket topic, decode every packet and print rate, loss
// (sequence gaps), latency (receive time - header.stamp), transport latency (DDS reception -
// source timestamp) and decode drops once per second.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/core/clock.hpp"
#include "evrace/core/interfaces.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/driver/packet_monitor.hpp"

namespace evrace::tools {

namespace {

struct EchoOptions {
  std::string topic{core::topics::kEvents};
  std::string ns = "/";
  std::vector<std::string> remaps;
  std::string qos_file;
  bool reliable = false;
  double duration_s = 0;
  double period_s = 1.0;
};

void print_summary(const char* who, driver::PacketMonitor& monitor) {
  const int64_t now = core::monotonic_ns();
  const core::StatsSnapshot whole = monitor.take_whole(now);
  const core::StatsSnapshot transport = monitor.take_transport_whole(now);
  const driver::MonitorTotals t = monitor.totals();
  const double sent = static_cast<double>(t.packets + t.seq_gaps);
  fmt::print("{}: received {} packets ({} .. seq {}), {} events, {:.1f} MB; lost {} packets "
             "({:.3f} %), seq restarts {}; latency p50 {:.2f} p90 {:.2f} p99 {:.2f} max {:.2f} ms; "
             "transport p50 {:.3f} p99 {:.3f} ms; decode drops {}, unknown encoding {}\n",
             who, t.packets, t.encoding.empty() ? "-" : t.encoding, t.last_seq, t.events,
             static_cast<double>(t.bytes) / 1e6, t.seq_gaps,
             sent > 0 ? 100.0 * static_cast<double>(t.seq_gaps) / sent : 0.0, t.seq_restarts,
             whole.latency_p50_ms, whole.latency_p90_ms, whole.latency_p99_ms,
             whole.latency_max_ms, transport.latency_p50_ms, transport.latency_p99_ms,
             t.decode_drops, t.unknown_encoding);
}

void run_echo(const EchoOptions& o) {
  core::ShutdownSignal shutdown;
  core::ParticipantOptions participant_options;
  participant_options.node_name = "echo";
  participant_options.ns = o.ns;
  participant_options.remaps = o.remaps;
  participant_options.profiles_file = o.qos_file;
  core::Participant participant(participant_options);
  driver::PacketMonitor monitor;
  core::Subscriber<event_camera_msgs::msg::EventPacketPubSubType> subscriber(
      participant, o.topic,
      [&monitor](const event_camera_msgs::msg::EventPacket& msg, const core::SampleMeta& meta) {
        monitor.on_packet(msg, core::now_ns(), meta);
      },
      o.reliable ? core::profiles::reliable_reader : core::profiles::sensor_reader,
      o.reliable ? core::QosLookup::fallback_only : core::QosLookup::topic_then_fallback);
  fmt::print("evrace echo: listening on {} (DDS rt{}), QoS profile {}; Ctrl-C stops\n",
             subscriber.topic(), subscriber.topic(), subscriber.profile());
  std::fflush(stdout);

  const int64_t start = core::monotonic_ns();
  driver::MonitorTotals last{};
  monitor.take_window(start);
  monitor.take_transport_window(start);
  while (shutdown.wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(o.period_s)))) {
    const int64_t now = core::monotonic_ns();
    const core::StatsSnapshot w = monitor.take_window(now);
    const core::StatsSnapshot transport = monitor.take_transport_window(now);
    const driver::MonitorTotals t = monitor.totals();
    if (t.packets == 0) {
      fmt::print("[echo {:7.1f} s] waiting for packets (publishers matched: {}, incompatible QoS: {})\n",
                 static_cast<double>(now - start) * 1e-9, subscriber.matched(),
                 subscriber.incompatible_qos());
    } else {
      fmt::print("[echo {:7.1f} s] {}\n", static_cast<double>(now - start) * 1e-9,
                 driver::format_status(w, transport, t.seq_gaps - last.seq_gaps,
                                       t.decode_drops - last.decode_drops));
    }
    std::fflush(stdout);
    last = t;
    if (o.duration_s > 0 && static_cast<double>(now - start) * 1e-9 >= o.duration_s) break;
  }
  print_summary("evrace echo", monitor);
}

}  // namespace

void register_echo(CLI::App& app) {
  auto options = std::make_shared<EchoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "echo", "Subscribe to EventPacket messages and print rate, loss, latency and decode drops");
  cmd->add_option("--topic", options->topic, "ROS topic name")->capture_default_str();
  cmd->add_option("--ns", options->ns, "ROS namespace of the node");
  cmd->add_option("--remap", options->remaps, "ROS remapping from:=to (repeatable)");
  cmd->add_option("--qos-file", options->qos_file, "Fast DDS XML profiles (default params/qos/evrace_qos.xml)");
  cmd->add_flag("--reliable", options->reliable, "Use the reliable reader profile (matches only reliable writers)");
  cmd->add_option("--duration-s", options->duration_s, "Stop after this many seconds (0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--period-s", options->period_s, "Status line period [s]")
      ->check(CLI::Range(0.05, 3600.0))
      ->capture_default_str();
  cmd->callback([options] { run_echo(*options); });
}

}  // namespace evrace::tools
