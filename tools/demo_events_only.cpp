// evrace demo --events-only: driver + echo in one process (see demo_events_only.hpp).
#include "demo_events_only.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include <fmt/core.h>

#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/core/clock.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/driver/driver_node.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/driver/packet_monitor.hpp"

namespace evrace::tools {

namespace {


std::string profile_text(const std::string& profile, const std::string& topic) {
  return profile == topic ? fmt::format("'{}' (the XML profile named after the topic)", profile)
                          : fmt::format("'{}'", profile);
}

}  // namespace

void run_transport_demo(const TransportDemoOptions& o) {
  std::vector<std::string> overrides = {"source:=synthetic", "mode:=real_time"};
  if (o.rate_eps > 0) overrides.push_back(fmt::format("synthetic.rate_eps:={}", o.rate_eps));
  if (!o.encoding.empty()) overrides.push_back("encoding:=" + o.encoding);
  const driver::DriverParams params = driver::load_driver_params("", overrides);

  core::ShutdownSignal shutdown;
  // Two participants in one process would hand samples over directly; switched off so that the
  // demo measures what separate processes see (the shared-memory transport).
  core::set_intraprocess_delivery(false);
  driver::DriverNodeOptions node_options;
  node_options.participant.profiles_file = o.qos_file;
  if (o.reliable) {
    node_options.fallback_profile = core::profiles::reliable_writer;
    node_options.lookup = core::QosLookup::fallback_only;
  }
  driver::DriverNode node(params, nullptr, node_options);

  core::ParticipantOptions sub_options;
  sub_options.node_name = "demo_echo";
  sub_options.profiles_file = o.qos_file;
  core::Participant sub_participant(sub_options);
  driver::PacketMonitor monitor;
  monitor.keep_recent(4000);
  core::Subscriber<event_camera_msgs::msg::EventPacketPubSubType> subscriber(
      sub_participant, params.topic,
      [&monitor](const event_camera_msgs::msg::EventPacket& msg, const core::SampleMeta& meta) {
        monitor.on_packet(msg, core::now_ns(), meta);
      },
      o.reliable ? core::profiles::reliable_reader : core::profiles::sensor_reader,
      o.reliable ? core::QosLookup::fallback_only : core::QosLookup::topic_then_fallback);

  fmt::print("evrace demo --events-only: an event camera stream over Fast DDS, published and received in this process\n");
  fmt::print("  source      {}\n", node.source().name());
  fmt::print("  publisher   participant 'driver': {} (DDS topic rt{}), event_camera_msgs/msg/EventPacket\n",
             node.topic(), node.topic());
  fmt::print("              encoding {}, one packet per {} us of sensor time, paced in real time\n",
             params.encoding, params.period_us);
  fmt::print("              QoS profile {}\n", profile_text(node.profile(), node.topic()));
  fmt::print("  subscriber  participant 'demo_echo': decodes every packet, QoS profile {}\n",
             profile_text(subscriber.profile(), subscriber.topic()));
  fmt::print("              (intra-process delivery off: samples cross the shared-memory transport)\n");
  fmt::print("  latency     receive time - header.stamp (host time of a packet's first event), so it\n");
  fmt::print("              includes the {} us a packet takes to fill; transport = DDS reception -\n",
             params.period_us);
  fmt::print("              source timestamp, the middleware's share alone\n");
  fmt::print("  also try    'evrace echo' in another terminal while this runs; Ctrl-C stops\n\n");
  std::fflush(stdout);

  // Both sides must have matched, or the first packets go to a reader that does not know the
  // writer yet and are lost.
  if (!node.wait_for_matched(1, std::chrono::seconds(5)) ||
      !subscriber.wait_for_matched(1, std::chrono::seconds(5))) {
    fmt::print("  (no match after 5 s: check that shared memory and UDP on localhost are usable)\n");
  }
  node.start();
  const int64_t start = core::monotonic_ns();
  monitor.take_window(start);
  monitor.take_transport_window(start);
  driver::MonitorTotals last{};
  while (shutdown.wait_for(std::chrono::seconds(1))) {
    const int64_t now = core::monotonic_ns();
    const core::StatsSnapshot w = monitor.take_window(now);
    const core::StatsSnapshot transport = monitor.take_transport_window(now);
    const driver::MonitorTotals t = monitor.totals();
    fmt::print("[demo {:4.0f} s] {}\n", static_cast<double>(now - start) * 1e-9,
               driver::format_status(w, transport, t.seq_gaps - last.seq_gaps,
                                     t.decode_drops - last.decode_drops));
    std::fflush(stdout);
    last = t;
    if (static_cast<double>(now - start) * 1e-9 >= o.duration_s - 1e-3 || node.finished()) break;
  }
  node.stop();
  const double elapsed = static_cast<double>(core::monotonic_ns() - start) * 1e-9;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the last packets in flight
  if (node.error()) std::rethrow_exception(node.error());

  const auto& c = node.counters();
  const driver::MonitorTotals t = monitor.totals();
  const int64_t end = core::monotonic_ns();
  const core::StatsSnapshot whole = monitor.take_whole(end);
  const core::StatsSnapshot transport = monitor.take_transport_whole(end);
  const uint64_t sent = c.packets.load();
  if (o.picture) {
    const std::vector<events::Event> recent = monitor.recent_events();
    fmt::print("\nThe last {} events the subscriber decoded ({}x{} sensor; the gate's checkered frame):\n",
               recent.size(), t.resolution.width, t.resolution.height);
    fmt::print("{}", driver::render_ascii(recent, t.resolution, 60, 22));
  }
  fmt::print("\nSummary over {:.1f} s\n", elapsed);
  fmt::print("  published  {} packets, {} events ({:.2f} Mev/s), {:.1f} MB\n", sent, c.events.load(),
             static_cast<double>(c.events.load()) / elapsed / 1e6, static_cast<double>(c.bytes.load()) / 1e6);
  fmt::print("  received   {} packets, {} events; lost {} packets ({:.3f} %), decode drops {}\n",
             t.packets, t.events, sent > t.packets ? sent - t.packets : 0,
             sent > 0 ? 100.0 * static_cast<double>(sent - std::min(sent, t.packets)) / static_cast<double>(sent) : 0.0,
             t.decode_drops);
  fmt::print("  latency    p50 {:.2f} ms, p90 {:.2f} ms, p99 {:.2f} ms, max {:.2f} ms\n",
             whole.latency_p50_ms, whole.latency_p90_ms, whole.latency_p99_ms, whole.latency_max_ms);
  fmt::print("  transport  p50 {:.3f} ms, p99 {:.3f} ms, max {:.3f} ms\n", transport.latency_p50_ms,
             transport.latency_p99_ms, transport.latency_max_ms);
  fmt::print("  driver     late packets (> 1 ms behind schedule) {}, dropped events {}\n",
             c.late_packets.load(), c.dropped_events.load());
  std::fflush(stdout);
}


}  // namespace evrace::tools
