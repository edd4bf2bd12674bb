// evrace drive: publish an event source (recording file, bag, or the embedded synthetic gate stream)
// as event_camera_msgs/EventPacket over Fast DDS until the source ends or Ctrl-C.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "node_cli.hpp"
#include "evrace/core/clock.hpp"
#include "evrace/core/params.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/driver/driver_node.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/recorder/bag_source.hpp"
#include "evrace/sim/sim_source.hpp"

namespace evrace::tools {

namespace {

struct DriveOptions {
  std::string params_file;
  std::vector<std::string> overrides;
  std::string file;
  std::string source;
  std::string bag_topic;
  bool bag_topic_set = false;
  double rate = 0;
  bool afap = false;
  bool loop = false;
  long period_us = -1;
  long events_per_packet = -1;
  std::string encoding;
  std::string topic;
  std::string ns = "/";
  std::vector<std::string> remaps;
  std::string qos_file;
  bool reliable = false;
  double duration_s = 0;
  double wait_subscribers_s = 0;
  bool quiet = false;
};

// CLI flags become ParamFile overrides, so they get the same checks and messages as the YAML.
std::vector<std::string> to_overrides(const DriveOptions& o) {
  std::vector<std::string> out = o.overrides;
  if (!o.source.empty()) out.push_back("source:=" + o.source);
  if (!o.file.empty()) {
    // --file alone means a recording; with --source bag it names the bag.
    if (o.source.empty()) out.push_back("source:=file");
    out.push_back("file:=" + driver::yaml_quote(o.file));
  }
  if (o.bag_topic_set) out.push_back("bag.topic:=" + driver::yaml_quote(o.bag_topic));
  if (o.rate > 0) {
    out.push_back("mode:=rate");
    out.push_back(fmt::format("rate:={}", o.rate));
  }
  if (o.afap) out.push_back("mode:=afap");
  if (o.loop) out.push_back("loop:=true");
  if (o.period_us >= 0) out.push_back(fmt::format("period_us:={}", o.period_us));
  if (o.events_per_packet >= 0) {
    out.push_back(fmt::format("events_per_packet:={}", o.events_per_packet));
    if (o.period_us < 0) out.push_back("period_us:=0");
  }
  if (!o.encoding.empty()) out.push_back("encoding:=" + o.encoding);
  if (!o.topic.empty()) out.push_back("topic:=" + driver::yaml_quote(o.topic));
  return out;
}

void run_drive(const DriveOptions& o) {
  // Before loading: the loader accepts only available sources, and reads their sections.
  recorder::register_bag_source();
  sim::register_sim_source();
  const std::string params_file = params_file_or_default(o.params_file, "driver");
  const driver::DriverParams params = driver::load_driver_params(params_file, to_overrides(o));

  driver::DriverNodeOptions node_options;
  node_options.participant.ns = o.ns;
  node_options.participant.remaps = o.remaps;
  node_options.participant.profiles_file = o.qos_file;
  if (o.reliable) {
    node_options.fallback_profile = core::profiles::reliable_writer;
    node_options.lookup = core::QosLookup::fallback_only;
  }
  core::ShutdownSignal shutdown;
  driver::DriverNode node(params, nullptr, node_options);
  fmt::print("evrace drive: {}\n", node.source().name());
  fmt::print("  topic {} (DDS rt{}), type event_camera_msgs/msg/EventPacket, QoS profile {}\n",
             node.topic(), node.topic(), node.profile());
  fmt::print("  encoding {}, packets {}, pacing {}{}{}; Ctrl-C stops\n", params.encoding,
             params.period_us > 0 ? fmt::format("every {} us", params.period_us)
                                  : fmt::format("of {} events", params.events_per_packet),
             params.mode, params.mode == "rate" ? fmt::format(" x{}", params.rate) : "",
             params.loop ? ", looping" : "");
  std::fflush(stdout);

  // Volatile topics: what is published before a subscriber matched is not delivered to it.
  if (o.wait_subscribers_s > 0) {
    node.wait_for_matched(1, std::chrono::milliseconds(static_cast<int64_t>(o.wait_subscribers_s * 1e3)));
  }
  node.start();
  const int64_t start_ns = core::monotonic_ns();
  int64_t last_ns = start_ns;
  uint64_t last_packets = 0;
  uint64_t last_events = 0;
  uint64_t last_bytes = 0;
  // Poll often so that the end of a file ends the command at once; print once per period.
  const auto poll = std::chrono::milliseconds(20);
  int64_t next_status_ns = start_ns + static_cast<int64_t>(params.diagnostics_period_s * 1e9);
  while (!node.finished() && shutdown.wait_for(poll)) {
    const int64_t now = core::monotonic_ns();
    if (o.duration_s > 0 && static_cast<double>(now - start_ns) * 1e-9 >= o.duration_s) break;
    if (now < next_status_ns) continue;
    next_status_ns += static_cast<int64_t>(params.diagnostics_period_s * 1e9);
    const auto& c = node.counters();
    const double dt = static_cast<double>(now - last_ns) * 1e-9;
    const uint64_t packets = c.packets.load();
    const uint64_t events = c.events.load();
    const uint64_t bytes = c.bytes.load();
    if (!o.quiet) {
      fmt::print("[drive {:7.1f} s] {:6.0f} packets/s {:7.3f} Mev/s {:7.2f} MB/s | subscribers {} | "
                 "late {} | dropped {} | total {:.3f} Mev\n",
                 static_cast<double>(now - start_ns) * 1e-9,
                 static_cast<double>(packets - last_packets) / dt,
                 static_cast<double>(events - last_events) / dt / 1e6,
                 static_cast<double>(bytes - last_bytes) / dt / 1e6, node.matched(),
                 c.late_packets.load(),
                 c.dropped_events.load() + node.publish_failures() + node.source().skipped_events(),
                 static_cast<double>(events) / 1e6);
      std::fflush(stdout);
    }
    last_ns = now;
    last_packets = packets;
    last_events = events;
    last_bytes = bytes;
  }
  node.stop();
  if (node.error()) std::rethrow_exception(node.error());
  // Reliable readers (a recorder) may still be missing the last packets: give them up to 5 s
  // before the writer goes, as `evrace play` does.
  if (!node.wait_for_acknowledgments(std::chrono::seconds(5))) {
    fmt::print(stderr, "evrace drive: warning: not every reliable subscriber acknowledged the last packets within 5 s\n");
  }
  const auto& c = node.counters();
  fmt::print("evrace drive: published {} packets, {} events, {:.1f} MB in {:.1f} s ({}); "
             "late packets {}, dropped events {}, skipped by the source {}, publish failures {}\n",
             c.packets.load(), c.events.load(), static_cast<double>(c.bytes.load()) / 1e6,
             static_cast<double>(core::monotonic_ns() - start_ns) * 1e-9,
             node.finished() && !shutdown.stop_requested() ? "end of source" : "stopped",
             c.late_packets.load(), c.dropped_events.load(), node.source().skipped_events(),
             node.publish_failures());
}

}  // namespace

void register_drive(CLI::App& app) {
  auto options = std::make_shared<DriveOptions>();
  CLI::App* cmd = app.add_subcommand(
      "drive", "Publish a recording or the embedded synthetic gate stream as EventPacket messages");
  cmd->add_option("--params", options->params_file,
                  "Parameter file (ROS 2 layout, node 'driver'); default params/driver.yaml if present");
  cmd->add_option("-p,--param", options->overrides, "Override a parameter: key:=value (repeatable)");
  cmd->add_option("--file", options->file,
                  "Recording to play (.dat, .raw EVT 2.0/3.0, .txt); with --source bag: the bag "
                  "(rosbag2 folder, .mcap, .db3)");
  cmd->add_option("--source", options->source,
                  "Event source (default file with --file, else synthetic); sim: the simulator, "
                  "--file = its params file (params/sim.yaml layout)")
      ->check(CLI::IsMember({"synthetic", "file", "bag", "sim"}));
  cmd->add_option("--bag-topic", options->bag_topic,
                  "With --source bag: the EventPacket topic to play (default /event_camera/events; "
                  "\"\" = the bag's first event topic)")
      ->each([options](const std::string&) { options->bag_topic_set = true; });
  auto* rate = cmd->add_option("--rate", options->rate, "Playback speed factor (1 = real time)")
                   ->check(CLI::Range(0.001, 1000.0));
  cmd->add_flag("--afap", options->afap, "As fast as possible (no pacing)")->excludes(rate);
  cmd->add_flag("--loop", options->loop, "Restart at the end of the source");
  cmd->add_option("--period-us", options->period_us, "Packet length in sensor time [us]");
  cmd->add_option("--events-per-packet", options->events_per_packet, "Cut packets by event count");
  cmd->add_option("--encoding", options->encoding, "Payload encoding")->check(CLI::IsMember({"evt3", "mono"}));
  cmd->add_option("--topic", options->topic, "ROS topic name (default /event_camera/events)");
  cmd->add_option("--ns", options->ns, "ROS namespace of the node");
  cmd->add_option("--remap", options->remaps, "ROS remapping from:=to (repeatable)");
  cmd->add_option("--qos-file", options->qos_file, "Fast DDS XML profiles (default params/qos/evrace_qos.xml)");
  cmd->add_flag("--reliable", options->reliable, "Use the reliable profile (for recording) instead of the topic's");
  cmd->add_option("--wait-for-subscribers-s", options->wait_subscribers_s,
                  "Wait up to this long for a subscriber before publishing (same as `evrace play`)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration-s", options->duration_s, "Stop after this many seconds (0 = end of source)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("-q,--quiet", options->quiet, "No per-second status lines");
  cmd->callback([options] { run_drive(*options); });
}

}  // namespace evrace::tools
