#include "playback_chain.hpp"

#include <fmt/core.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <thread>

#include "evrace/bag/bag_reader.hpp"
#include "evrace/driver/driver_node.hpp"
#include "evrace/recorder/player.hpp"
#include "evrace/recorder/recorder.hpp"

namespace evrace::playback {

uint64_t record_chain(const ChainRun& run) {
  recorder::RecorderParams params;
  params.output = run.output.string();
  params.topics = run.topics;
  params.sync_chunks = false;
  params.diagnostics_period_s = 0;
  params.compression = "zstd";
  core::ParticipantOptions po = run.participant;
  po.node_name = "playback_recorder";
  recorder::Recorder rec(params, po);
  rec.start();
  if (run.prepare) run.prepare();
  if (!rec.wait_for_topics(run.topics.size(), run.match_timeout)) {
    throw std::runtime_error(fmt::format("playback: the recorder did not match all of {} topics within {} ms",
                                         run.topics.size(), run.match_timeout.count()));
  }
  const uint64_t published = run.run();
  // Wait for the recorder to catch up: every message the chain reported, else until idle.
  uint64_t last = rec.counters().messages;
  auto last_change = std::chrono::steady_clock::now();
  while (!rec.failed()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const uint64_t now = rec.counters().messages;
    if (published > 0 && now >= published) break;
    if (now != last) {
      last = now;
      last_change = std::chrono::steady_clock::now();
    } else if (std::chrono::steady_clock::now() - last_change > run.idle_timeout) {
      break;
    }
  }
  rec.stop();
  return rec.counters().messages;
}

uint64_t record_driver_capture(const std::filesystem::path& output, const core::ParticipantOptions& participant) {
  driver::DriverParams params;
  params.source = "synthetic";
  params.synthetic.seed = 7;
  params.synthetic.rate_eps = 200'000;
  params.synthetic.duration_s = 0.05;
  params.mode = "afap";
  params.encoding = "evt3";
  params.period_us = 1000;
  params.frame_id = "event_camera";
  driver::DriverNodeOptions options;
  options.participant = participant;
  options.participant.node_name = "driver";
  options.fallback_profile = core::profiles::reliable_writer;
  options.lookup = core::QosLookup::fallback_only;
  options.diagnostics = false;
  std::unique_ptr<driver::DriverNode> node;
  ChainRun run;
  run.output = output;
  run.topics = {params.topic};
  run.participant = participant;
  run.prepare = [&] { node = std::make_unique<driver::DriverNode>(params, nullptr, options); };
  run.run = [&]() -> uint64_t {
    if (!node->wait_for_matched(1, std::chrono::seconds(10))) throw std::runtime_error("playback: driver not matched");
    node->start();
    if (!node->wait_finished(std::chrono::seconds(30))) throw std::runtime_error("playback: driver did not finish");
    if (node->error()) std::rethrow_exception(node->error());
    return node->counters().packets.load();
  };
  const uint64_t recorded = record_chain(run);
  node->stop();
  return recorded;
}

uint64_t replay_capture(const std::filesystem::path& input, const std::filesystem::path& output,
                        const core::ParticipantOptions& participant) {
  std::vector<std::string> topics;
  for (const bag::BagTopic& t : bag::open_bag(input)->topics()) topics.push_back(t.name);
  recorder::PlayerOptions po;
  po.afap = true;
  po.wait_for_matched_s = 10;
  core::ParticipantOptions pp = participant;
  pp.node_name = "playback_player";
  std::unique_ptr<recorder::Player> player;
  ChainRun run;
  run.output = output;
  run.topics = topics;
  run.participant = participant;
  run.prepare = [&] { player = std::make_unique<recorder::Player>(input, po, pp); };
  run.run = [&]() -> uint64_t {
    std::atomic<bool> stop{false};
    return player->play(stop).published;
  };
  return record_chain(run);
}

}  // namespace evrace::playback
