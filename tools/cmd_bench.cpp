// evrace bench transport: driver -> subscriber throughput, loss and latency over Fast DDS on this
// host. For each QoS profile and offered rate, a publisher runs in a SEPARATE process (this binary,
// hidden subcommand `bench publish-worker`) so the samples really cross the shared-memory
// transport; this process subscribes, decodes and measures.
//
// The publisher pre-builds 250 ms of the synthetic gate stream as 1 ms mono packets and replays
// them in real time (time_base shifted each replay, so the decoded stream stays continuous): the
// benchmark measures transport, not the event generator. Latency = receive time - header.stamp
// (host time of a packet's first event), so it includes the packet period; transport latency =
// DDS reception - source timestamp (write() to reception), the middleware's share alone.
#include <sys/wait.h>
#include <unistd.h>

#include <spawn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/core/clock.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/stats.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/core/time_msg.hpp"
#include "evrace/driver/clock.hpp"
#include "evrace/driver/pacer.hpp"
#include "evrace/driver/packet_message.hpp"
#include "evrace/driver/packet_monitor.hpp"
#include "evrace/driver/packetizer.hpp"
#include "evrace/driver/synthetic_source.hpp"

extern char** environ;

namespace evrace::tools {

namespace {

using EventPacketPubSub = event_camera_msgs::msg::EventPacketPubSubType;
using EventPacket = event_camera_msgs::msg::EventPacket;

struct Profile {
  std::string name;
  const char* writer;
  const char* reader;
};

Profile profile_by_name(const std::string& name) {
  if (name == "best_effort") return {name, core::profiles::sensor_writer, core::profiles::sensor_reader};
  if (name == "reliable") return {name, core::profiles::reliable_writer, core::profiles::reliable_reader};
  throw std::invalid_argument(fmt::format("bench: unknown profile '{}' (best_effort, reliable)", name));
}

// ---------------------------------------------------------------- publisher (child process)

struct WorkerOptions {
  std::string topic;
  std::string profile = "best_effort";
  double rate_eps = 1e6;
  double duration_s = 5.0;
  long period_us = 1000;
  std::string qos_file;
};

void run_worker(const WorkerOptions& o) {
  const Profile profile = profile_by_name(o.profile);
  // Pre-build the replay ring.
  driver::SyntheticConfig synthetic;
  synthetic.rate_eps = o.rate_eps;
  synthetic.duration_s = 0.25;
  driver::SyntheticSource source(synthetic);
  driver::PacketizerConfig pc;
  pc.period_ns = o.period_us * 1000;
  pc.events_per_packet = 0;
  pc.encoding = events::Encoding::Mono;
  driver::Packetizer packetizer(pc);
  std::vector<driver::Packet> ring;
  std::vector<events::Event> chunk;
  while (source.read(chunk, 1 << 16)) packetizer.push(chunk, ring);
  packetizer.flush(ring);
  if (ring.empty()) throw std::runtime_error("bench worker: no packets generated");
  const int64_t ring_span_ns = int64_t{250'000'000} / pc.period_ns * pc.period_ns;
  // Messages are filled once; per packet only stamp, seq and time_base change.
  std::vector<EventPacket> messages(ring.size());
  driver::PacketMeta meta;
  meta.encoding = "mono";
  meta.frame_id = "bench_camera";
  meta.resolution = source.resolution();
  for (size_t i = 0; i < ring.size(); ++i) driver::fill_message(ring[i], 0, meta, messages[i]);
  const std::vector<driver::Packet>& templates = ring;

  core::ParticipantOptions po;
  po.node_name = "bench_driver";
  po.profiles_file = o.qos_file;
  core::Participant participant(po);
  core::Publisher<EventPacketPubSub> publisher(participant, o.topic, profile.writer,
                                               core::QosLookup::fallback_only);
  if (!publisher.wait_for_matched(1, std::chrono::seconds(15))) {
    throw std::runtime_error("bench worker: no subscriber matched within 15 s");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let discovery settle both ways

  driver::SystemClock clock;
  driver::Pacer pacer(driver::PaceMode::RealTime, 1.0, clock);
  std::atomic<bool> stop{false};
  const auto total_packets = static_cast<uint64_t>(std::llround(o.duration_s * 1e9 / static_cast<double>(pc.period_ns)));
  uint64_t published = 0;
  uint64_t events = 0;
  uint64_t failures = 0;
  uint64_t late = 0;
  std::vector<double> lateness_ms;  // release time - due time: the publisher's own delay
  lateness_ms.reserve(total_packets);
  const int64_t start_ns = clock.now_ns();
  for (uint64_t k = 0; k < total_packets; ++k) {
    const size_t i = k % templates.size();
    const int64_t shift = static_cast<int64_t>(k / templates.size()) * ring_span_ns;
    const driver::Packet& t = templates[i];
    const int64_t stamp = pacer.host_time_ns(t.first_t_ns + shift);
    pacer.wait_until(t.due_t_ns + shift, stop);
    if (pacer.last_lateness_ns() > 1'000'000) ++late;
    lateness_ms.push_back(static_cast<double>(pacer.last_lateness_ns()) * 1e-6);
    EventPacket& msg = messages[i];
    msg.header().stamp(core::to_time_msg(stamp));
    msg.seq(k);
    msg.time_base(t.time_base_ns + static_cast<uint64_t>(shift));
    if (publisher.publish(msg)) {
      ++published;
      events += t.event_count;
    } else {
      ++failures;
    }
  }
  const int64_t end_ns = clock.now_ns();
  if (auto* writer = publisher.dds()) {
    writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::sort(lateness_ms.begin(), lateness_ms.end());
  nlohmann::json result = {{"packets", published}, {"events", events}, {"failures", failures},
                           {"late", late}, {"start_ns", start_ns}, {"end_ns", end_ns},
                           {"lateness_p50_ms", core::percentile_nearest_rank(lateness_ms, 50)},
                           {"lateness_p99_ms", core::percentile_nearest_rank(lateness_ms, 99)}};
  fmt::print("{}\n", result.dump());
  std::fflush(stdout);
}

// ---------------------------------------------------------------- subscriber (this process)

struct BenchOptions {
  std::vector<double> rates_mev = {1.0, 12.0, 24.0};
  std::vector<std::string> profiles = {"best_effort", "reliable"};
  double duration_s = 5.0;
  long period_us = 1000;
  std::string json_path;
  std::string qos_file;
};

struct RunResult {
  std::string profile;
  double offered_mev = 0;
  uint64_t published_packets = 0;
  uint64_t published_events = 0;
  uint64_t publish_failures = 0;
  uint64_t late_packets = 0;
  double pub_late_p50_ms = 0, pub_late_p99_ms = 0;
  uint64_t received_packets = 0;
  uint64_t received_events = 0;
  uint64_t seq_gaps = 0;
  uint64_t decode_drops = 0;
  double publish_s = 0;
  double p50_ms = 0, p90_ms = 0, p99_ms = 0, max_ms = 0;
  double transport_p50_ms = 0, transport_p99_ms = 0, transport_max_ms = 0;
};

std::string read_all(int fd) {
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  return out;
}

RunResult run_one(core::Participant& participant, const BenchOptions& o, const Profile& profile,
                  double rate_mev, int index) {
  const std::string topic = fmt::format("/evrace_bench/p{}_{}_{}", ::getpid(), profile.name, index);
  driver::PacketMonitor monitor;
  core::Subscriber<EventPacketPubSub> subscriber(
      participant, topic,
      [&monitor](const EventPacket& msg, const core::SampleMeta& meta) {
        monitor.on_packet(msg, core::now_ns(), meta);
      },
      profile.reader, core::QosLookup::fallback_only);

  std::vector<std::string> args = {"evrace", "bench", "publish-worker", "--topic", topic,
                                   "--profile", profile.name,
                                   "--rate-eps", fmt::format("{}", rate_mev * 1e6),
                                   "--duration-s", fmt::format("{}", o.duration_s),
                                   "--period-us", fmt::format("{}", o.period_us)};
  if (!o.qos_file.empty()) {
    args.push_back("--qos-file");
    args.push_back(o.qos_file);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) throw std::runtime_error("bench: pipe() failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  pid_t child = 0;
  const int rc = posix_spawn(&child, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fd[1]);
  if (rc != 0) {
    ::close(pipe_fd[0]);
    throw std::runtime_error(fmt::format("bench: cannot start the publisher process (error {})", rc));
  }
  const std::string output = read_all(pipe_fd[0]);
  ::close(pipe_fd[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(fmt::format("bench: the publisher process failed (status {}): {}",
                                         status, output));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const nlohmann::json pub = nlohmann::json::parse(output.substr(output.rfind('{')));

  RunResult r;
  r.profile = profile.name;
  r.offered_mev = rate_mev;
  r.published_packets = pub.at("packets").get<uint64_t>();
  r.published_events = pub.at("events").get<uint64_t>();
  r.publish_failures = pub.at("failures").get<uint64_t>();
  r.late_packets = pub.at("late").get<uint64_t>();
  r.pub_late_p50_ms = pub.at("lateness_p50_ms").get<double>();
  r.pub_late_p99_ms = pub.at("lateness_p99_ms").get<double>();
  r.publish_s = static_cast<double>(pub.at("end_ns").get<int64_t>() - pub.at("start_ns").get<int64_t>()) * 1e-9;
  const driver::MonitorTotals t = monitor.totals();
  const int64_t now = core::monotonic_ns();
  const core::StatsSnapshot whole = monitor.take_whole(now);
  const core::StatsSnapshot transport = monitor.take_transport_whole(now);
  r.received_packets = t.packets;
  r.received_events = t.events;
  r.seq_gaps = t.seq_gaps;
  r.decode_drops = t.decode_drops;
  r.p50_ms = whole.latency_p50_ms;
  r.p90_ms = whole.latency_p90_ms;
  r.p99_ms = whole.latency_p99_ms;
  r.max_ms = whole.latency_max_ms;
  r.transport_p50_ms = transport.latency_p50_ms;
  r.transport_p99_ms = transport.latency_p99_ms;
  r.transport_max_ms = transport.latency_max_ms;
  return r;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a.empty() ? "unknown" : fmt::format("{} {} {}", a, b, c);
}

void run_bench(const BenchOptions& o) {
  std::vector<Profile> profiles;
  for (const std::string& name : o.profiles) profiles.push_back(profile_by_name(name));
  core::ParticipantOptions po;
  po.node_name = "bench_subscriber";
  po.profiles_file = o.qos_file;
  core::Participant participant(po);
  const std::string load_before = load_average();
  fmt::print("evrace bench transport: publisher and subscriber in separate processes on this host,\n"
             "  {} us mono packets, {:.1f} s per run, {} CPUs, load average {}\n",
             o.period_us, o.duration_s, std::thread::hardware_concurrency(), load_before);
  fmt::print("  latency = receive time - header.stamp (first event of the packet; includes the period)\n");
  fmt::print("  transport = DDS reception - source timestamp (write() to reception, no packet period)\n");
  fmt::print("  pub late = how late the publisher released packets (CPU contention on its side)\n\n");
  fmt::print("{:<12} {:>8} {:>9} {:>9} {:>10} {:>12} {:>8} {:>8} {:>8} {:>9} {:>9} {:>10}\n", "profile",
             "offered", "published", "delivered", "lost pkts", "lost events", "p50 ms", "p99 ms", "max ms",
             "transport", "transport", "pub late");
  fmt::print("{:<12} {:>8} {:>9} {:>9} {:>10} {:>12} {:>8} {:>8} {:>8} {:>9} {:>9} {:>10}\n", "", "Mev/s",
             "Mev/s", "Mev/s", "", "", "", "", "", "p50 ms", "p99 ms", "p99 ms");
  std::fflush(stdout);
  std::vector<RunResult> results;
  int index = 0;
  for (const Profile& profile : profiles) {
    for (double rate : o.rates_mev) {
      const RunResult r = run_one(participant, o, profile, rate, index++);
      const uint64_t lost_packets = r.published_packets > r.received_packets ? r.published_packets - r.received_packets : 0;
      const uint64_t lost_events = r.published_events > r.received_events ? r.published_events - r.received_events : 0;
      fmt::print("{:<12} {:>8.2f} {:>9.2f} {:>9.2f} {:>10} {:>12} {:>8.2f} {:>8.2f} {:>8.2f} {:>9.3f} {:>9.3f} "
                 "{:>10.2f}\n", r.profile,
                 r.offered_mev, static_cast<double>(r.published_events) / r.publish_s / 1e6,
                 static_cast<double>(r.received_events) / r.publish_s / 1e6,
                 fmt::format("{} ({:.2f}%)", lost_packets,
                             r.published_packets ? 100.0 * static_cast<double>(lost_packets) / static_cast<double>(r.published_packets) : 0.0),
                 lost_events, r.p50_ms, r.p99_ms, r.max_ms, r.transport_p50_ms, r.transport_p99_ms,
                 r.pub_late_p99_ms);
      std::fflush(stdout);
      results.push_back(r);
    }
  }
  fmt::print("\nload average after: {}\n", load_average());
  if (!o.json_path.empty()) {
    nlohmann::json runs = nlohmann::json::array();
    for (const RunResult& r : results) {
      runs.push_back({{"profile", r.profile}, {"offered_mev_s", r.offered_mev},
                      {"published_packets", r.published_packets}, {"published_events", r.published_events},
                      {"publish_failures", r.publish_failures}, {"late_packets", r.late_packets},
                      {"publisher_lateness_p50_ms", r.pub_late_p50_ms},
                      {"publisher_lateness_p99_ms", r.pub_late_p99_ms},
                      {"publish_s", r.publish_s}, {"received_packets", r.received_packets},
                      {"received_events", r.received_events}, {"seq_gaps", r.seq_gaps},
                      {"decode_drops", r.decode_drops},
                      {"delivered_mev_s", static_cast<double>(r.received_events) / r.publish_s / 1e6},
                      {"latency_p50_ms", r.p50_ms}, {"latency_p90_ms", r.p90_ms},
                      {"latency_p99_ms", r.p99_ms}, {"latency_max_ms", r.max_ms},
                      {"transport_latency_p50_ms", r.transport_p50_ms},
                      {"transport_latency_p99_ms", r.transport_p99_ms},
                      {"transport_latency_max_ms", r.transport_max_ms}});
    }
    const nlohmann::json doc = {{"benchmark", "transport"}, {"period_us", o.period_us},
                                {"duration_s", o.duration_s}, {"encoding", "mono"},
                                {"cpus", std::thread::hardware_concurrency()},
                                {"load_average_before", load_before}, {"runs", runs}};
    if (o.json_path == "-") {
      fmt::print("{}\n", doc.dump(2));
    } else {
      std::ofstream out(o.json_path);
      if (!out) throw std::runtime_error(fmt::format("bench: cannot write {}", o.json_path));
      out << doc.dump(2) << "\n";
    }
  }
}

}  // namespace

void register_bench(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "Measure the event path (transport over Fast DDS) and the detector");
  bench->require_subcommand(1);

  auto options = std::make_shared<BenchOptions>();
  CLI::App* transport = bench->add_subcommand(
      "transport", "Driver -> subscriber over Fast DDS in separate processes: rate, loss, latency");
  transport->add_option("--rates", options->rates_mev, "Offered rates [Mev/s]")
      ->delimiter(',')->check(CLI::Range(0.001, 100.0))->capture_default_str();
  transport->add_option("--profiles", options->profiles, "QoS profiles: best_effort, reliable")
      ->delimiter(',')->check(CLI::IsMember({"best_effort", "reliable"}))->capture_default_str();
  transport->add_option("--duration-s", options->duration_s, "Seconds per run")
      ->check(CLI::Range(0.5, 600.0))->capture_default_str();
  transport->add_option("--period-us", options->period_us, "Packet period [us]")
      ->check(CLI::Range(100, 100000))->capture_default_str();
  transport->add_option("--json", options->json_path, "Also write the results as JSON to this file ('-' = stdout)");
  transport->add_option("--qos-file", options->qos_file, "Fast DDS XML profiles (default params/qos/evrace_qos.xml)");
  transport->callback([options] { run_bench(*options); });

  auto worker = std::make_shared<WorkerOptions>();
  CLI::App* w = bench->add_subcommand("publish-worker", "internal: the publisher process of bench transport");
  w->group("");  // hidden from --help
  w->add_option("--topic", worker->topic)->required();
  w->add_option("--profile", worker->profile);
  w->add_option("--rate-eps", worker->rate_eps);
  w->add_option("--duration-s", worker->duration_s);
  w->add_option("--period-us", worker->period_us);
  w->add_option("--qos-file", worker->qos_file);
  w->callback([worker] { run_worker(*worker); });

  register_bench_detector(*bench);
  register_bench_race(*bench);
  register_bench_spin(*bench);
}

}  // namespace evrace::tools
