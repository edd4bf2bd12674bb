// evrace record: subscribe to ROS topics over Fast DDS and write a rosbag2 folder (MCAP files +
// metadata.yaml) until Ctrl-C / SIGTERM or --duration-s.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "node_cli.hpp"
#include "evrace/core/clock.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/recorder/recorder.hpp"
#include "evrace/recorder/recorder_params.hpp"

namespace evrace::tools {

namespace {

struct RecordOptions {
  std::string params_file;
  std::vector<std::string> overrides;
  std::vector<std::string> topics;  // exact names, or namespaces ending in "/"
  std::string output;
  std::string compression;
  long max_bag_size = -1;
  double max_bag_duration_s = -1;
  bool no_sync = false;
  std::string ns = "/";
  std::string qos_file;
  double duration_s = 0;
  bool quiet = false;
  bool all = false;
};

std::string yaml_list(const std::vector<std::string>& items) {
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", '" : "'") + items[i] + "'";
  return out + "]";
}

void run_record(const RecordOptions& o) {
  const std::string params_file = params_file_or_default(o.params_file, "recorder");
  if (o.all && !o.topics.empty()) throw std::invalid_argument("record: --all and a topic list exclude each other");
  std::vector<std::string> overrides = o.overrides;
  std::vector<std::string> topics;
  std::vector<std::string> namespaces;
  for (const std::string& t : o.topics) (t.size() > 1 && t.back() == '/' ? namespaces : topics).push_back(t);
  if (!topics.empty()) overrides.push_back("topics:=" + yaml_list(topics));
  if (!namespaces.empty()) overrides.push_back("namespaces:=" + yaml_list(namespaces));
  if (!o.output.empty()) overrides.push_back("output:='" + o.output + "'");
  if (!o.compression.empty()) overrides.push_back("compression:=" + o.compression);
  if (o.max_bag_size >= 0) overrides.push_back(fmt::format("max_bag_size_bytes:={}", o.max_bag_size));
  if (o.max_bag_duration_s >= 0) overrides.push_back(fmt::format("max_bag_duration_s:={}", o.max_bag_duration_s));
  if (o.no_sync) overrides.push_back("sync_chunks:=false");
  const recorder::RecorderParams params = recorder::load_recorder_params(params_file, overrides);

  core::ParticipantOptions po;
  po.node_name = "recorder";
  po.ns = o.ns;
  po.profiles_file = o.qos_file;
  core::ShutdownSignal shutdown;
  recorder::Recorder rec(params, po);
  fmt::print("evrace record: {} -> {} ({} chunks){}; Ctrl-C stops\n",
             topics.empty() && namespaces.empty() ? "all topics" : yaml_list(o.topics), rec.folder().string(),
             params.compression, params.sync_chunks ? "" : ", no fsync");
  std::fflush(stdout);
  rec.start();
  const int64_t start_ns = core::monotonic_ns();
  int64_t next_status = start_ns + 1'000'000'000;
  recorder::RecorderCounters last = rec.counters();
  int64_t last_ns = start_ns;
  size_t topics_seen = 0;
  while (!rec.failed() && shutdown.wait_for(std::chrono::milliseconds(20))) {
    const int64_t now = core::monotonic_ns();
    if (o.duration_s > 0 && static_cast<double>(now - start_ns) * 1e-9 >= o.duration_s) break;
    const auto topics_now = rec.topics();
    for (size_t i = topics_seen; i < topics_now.size(); ++i) {
      fmt::print("  + {} ({}, {})\n", topics_now[i].name, topics_now[i].type,
                 topics_now[i].reliable ? "reliable" : "best effort");
    }
    topics_seen = topics_now.size();
    if (now < next_status || o.quiet) continue;
    next_status += 1'000'000'000;
    const recorder::RecorderCounters c = rec.counters();
    const double dt = static_cast<double>(now - last_ns) * 1e-9;
    fmt::print("[record {:7.1f} s] {:7.0f} msg/s {:8.2f} MB/s | topics {} | lost {} | dropped {} | {:.1f} MB in {} file(s)\n",
               static_cast<double>(now - start_ns) * 1e-9, static_cast<double>(c.messages - last.messages) / dt,
               static_cast<double>(c.bytes - last.bytes) / dt / 1e6, topics_seen, c.lost, c.dropped,
               static_cast<double>(c.bytes_on_disk) / 1e6, c.files);
    std::fflush(stdout);
    last = c;
    last_ns = now;
  }
  try {
    rec.stop();
  } catch (const std::exception& e) {
    const recorder::RecorderCounters c = rec.counters();
    throw std::runtime_error(fmt::format(
        "record: {} ({} messages were written before the fault and are kept; run `evrace bag recover {}`)",
        e.what(), c.messages, rec.folder().string()));
  }
  const recorder::RecorderCounters c = rec.counters();
  fmt::print("evrace record: {} messages, {:.1f} MB of payload, {} file(s) ({:.1f} MB) in {}; lost {}, dropped {}, "
             "back-pressure waits {}\n",
             c.messages, static_cast<double>(c.bytes) / 1e6, c.files, static_cast<double>(c.bytes_on_disk) / 1e6,
             rec.folder().string(), c.lost, c.dropped, c.queue_waits);
}

}  // namespace

void register_record(CLI::App& app) {
  auto options = std::make_shared<RecordOptions>();
  CLI::App* cmd = app.add_subcommand("record", "Record ROS topics into a rosbag2 folder (MCAP + metadata.yaml)");
  cmd->add_option("topics", options->topics,
                  "Topics to record (exact names; a name ending in '/' records that namespace); none = all");
  cmd->add_flag("-a,--all", options->all, "Record every topic discovered (the default when no topic is given)");
  cmd->add_option("-o,--output", options->output, "Bag folder (default rosbag2_YYYY_MM_DD-HH_MM_SS)");
  cmd->add_option("--compression", options->compression, "MCAP chunk compression")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  cmd->add_option("--max-bag-size", options->max_bag_size, "Split when a file reaches this many bytes (0 = never)");
  cmd->add_option("--max-bag-duration", options->max_bag_duration_s, "Split after this many seconds (0 = never)");
  cmd->add_flag("--no-sync", options->no_sync, "Do not fdatasync each chunk (faster, less crash-safe)");
  cmd->add_option("--params", options->params_file,
                  "Parameter file (node 'recorder'); default params/recorder.yaml if present");
  cmd->add_option("-p,--param", options->overrides, "Override a parameter: key:=value (repeatable)");
  cmd->add_option("--ns", options->ns, "ROS namespace of the node");
  cmd->add_option("--qos-file", options->qos_file, "Fast DDS XML profiles (default params/qos/evrace_qos.xml)");
  cmd->add_option("--duration-s", options->duration_s, "Stop after this many seconds (0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("-q,--quiet", options->quiet, "No per-second status lines");
  cmd->callback([options] { run_record(*options); });
}

}  // namespace evrace::tools
