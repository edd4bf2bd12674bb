// evrace play: publish a bag (rosbag2 folder, .mcap or .db3) onto Fast DDS with its original
// timing (or --rate, --afap), as the raw recorded CDR under each topic's ROS type.
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "node_cli.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/recorder/player.hpp"

namespace evrace::tools {

namespace {

struct PlayOptions {
  std::string path;
  std::string params_file;
  std::vector<std::string> overrides;
  double rate = 0;
  bool afap = false;
  bool loop = false;
  double start_offset_s = -1;
  double duration_s = -1;
  std::vector<std::string> topics;
  double wait_s = -1;
  bool keep_event_array = false;
  std::vector<std::string> remaps;
  std::string ns = "/";
  std::string qos_file;
};

std::string yaml_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", '" : "'") + items[i] + "'";
  return out + "]";
}

// Flags become ParamFile overrides: the same checks and messages as the YAML.
recorder::PlayerOptions player_options(const PlayOptions& o) {
  const std::string params_file = params_file_or_default(o.params_file, "player");
  std::vector<std::string> ov = o.overrides;
  if (o.rate > 0) ov.push_back(fmt::format("rate:={}", o.rate));
  if (o.afap) ov.push_back("afap:=true");
  if (o.loop) ov.push_back("loop:=true");
  if (o.start_offset_s >= 0) ov.push_back(fmt::format("start_offset_s:={}", o.start_offset_s));
  if (o.duration_s >= 0) ov.push_back(fmt::format("duration_s:={}", o.duration_s));
  if (!o.topics.empty()) ov.push_back("topics:=" + yaml_list(o.topics));
  if (o.wait_s >= 0) ov.push_back(fmt::format("wait_for_matched_s:={}", o.wait_s));
  if (o.keep_event_array) ov.push_back("as_event_packet:=false");
  return recorder::load_player_options(params_file, ov);
}

void run_play(const PlayOptions& o) {
  const recorder::PlayerOptions options = player_options(o);
  core::ParticipantOptions po;
  po.node_name = "player";
  po.ns = o.ns;
  po.remaps = o.remaps;
  po.profiles_file = o.qos_file;
  core::ShutdownSignal shutdown;
  recorder::Player player(o.path, options, po);
  fmt::print("evrace play: {} ({}); Ctrl-C stops\n", o.path,
             options.afap ? "as fast as possible" : fmt::format("rate x{}", options.rate));
  for (const auto& out : player.outputs()) {
    fmt::print("  {}{} ({}, profile {})\n", out.topic,
               out.topic == out.bag_topic ? "" : fmt::format(" (from {})", out.bag_topic), out.type, out.profile);
  }
  std::fflush(stdout);
  std::atomic<bool> stop{false};
  std::thread watcher([&] {
    while (shutdown.wait_for(std::chrono::milliseconds(50)) && !stop.load()) {
    }
    stop.store(true);
  });
  recorder::PlayerCounters c;
  try {
    c = player.play(stop);
  } catch (...) {
    stop.store(true);
    watcher.join();
    throw;
  }
  stop.store(true);
  watcher.join();
  fmt::print("evrace play: published {} messages ({} loops), publish failures {}, worst lateness {:.2f} ms\n",
             c.published, c.loops, c.publish_failures, c.late_max_ms);
}

}  // namespace

void register_play(CLI::App& app) {
  auto o = std::make_shared<PlayOptions>();
  CLI::App* cmd = app.add_subcommand("play", "Play a bag (rosbag2 folder, .mcap or .db3) onto DDS");
  cmd->add_option("path", o->path, "rosbag2 folder, .mcap or .db3")->required();
  cmd->add_option("--params", o->params_file, "Parameter file (node 'player'); default params/player.yaml if present");
  cmd->add_option("-p,--param", o->overrides, "Override a parameter: key:=value (repeatable)");
  auto* rate = cmd->add_option("-r,--rate", o->rate, "Speed factor (1 = original timing)")
                   ->check(CLI::Range(0.001, 1000.0));
  cmd->add_flag("--afap", o->afap, "As fast as possible")->excludes(rate);
  cmd->add_flag("-l,--loop", o->loop, "Start again at the end");
  cmd->add_option("--start-offset-s", o->start_offset_s, "Skip this much bag time")->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration-s", o->duration_s, "Play this much bag time (0 = all)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--topics", o->topics, "Only these topics (names as recorded)");
  cmd->add_option("--remap", o->remaps, "ROS remapping from:=to (repeatable)");
  cmd->add_flag("--keep-event-array", o->keep_event_array,
                "Publish event_array_msgs/msg/EventArray under its own type (default: as "
                "event_camera_msgs/msg/EventPacket, same layout)");
  cmd->add_option("--wait-for-subscribers-s", o->wait_s,
                  "Wait up to this long for a subscriber on every topic before playing")->check(CLI::NonNegativeNumber);
  cmd->add_option("--ns", o->ns, "ROS namespace of the node");
  cmd->add_option("--qos-file", o->qos_file, "Fast DDS XML profiles (default params/qos/evrace_qos.xml)");
  cmd->callback([o] { run_play(*o); });
}

}  // namespace evrace::tools
