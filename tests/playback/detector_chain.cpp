#include "detector_chain.hpp"

#include <fmt/core.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <thread>

#include "evrace/detector/detector_node.hpp"
#include "evrace/recorder/player.hpp"
#include "playback_chain.hpp"

namespace evrace::playback {

namespace {

// 191 x 255 plane (the sensor 240 x 180 pads into it, grid 5 x 7) with 2-4 channels per block.
nn::ModelConfig tiny_paper_plane() {
  nn::ModelConfig c;
  c.channels = {2, 2, 4, 4, 4};
  c.reduce_channels = 4;
  c.hidden_features = 8;
  return c;
}

}  // namespace

uint64_t record_detector_capture(const std::filesystem::path& events_capture,
                                 const std::filesystem::path& output,
                                 const core::ParticipantOptions& participant) {
  detector::DetectorConfig config;
  config.window_events = 1000;
  config.window_queue = "lossless";
  config.confidence_threshold = 0.3;
  config.nms_iou = 0.1;  // the golden capture's (recorded before the default became 0.3)
  config.diagnostics_period_s = 1.0;
  detector::DetectorNodeOptions node_options;
  node_options.participant = participant;
  node_options.participant.node_name = "detector";
  node_options.input_fallback_profile = core::profiles::reliable_reader;
  node_options.lookup = core::QosLookup::fallback_only;
  node_options.diagnostics = false;

  recorder::PlayerOptions po;
  po.afap = true;
  po.wait_for_matched_s = 10;
  core::ParticipantOptions pp = participant;
  pp.node_name = "playback_player";

  std::unique_ptr<detector::DetectorNode> node;
  std::unique_ptr<recorder::Player> player;
  ChainRun run;
  run.output = output;
  run.topics = {kDetectionsTopic};
  run.participant = participant;
  run.prepare = [&] {
    node = std::make_unique<detector::DetectorNode>(
        config, detector::random_detector_model(3, 1, tiny_paper_plane()), node_options);
    node->start();
  };
  run.run = [&]() -> uint64_t {
    player = std::make_unique<recorder::Player>(events_capture, po, pp);
    std::atomic<bool> stop{false};
    const uint64_t packets = player->play(stop).published;
    // Every packet received and every window processed (lossless), or give up after 30 s.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < until) {
      const detector::DetectorNodeCounters c = node->counters();
      if (c.intake.packets >= packets && c.processed >= c.windows_completed) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const detector::DetectorNodeCounters c = node->counters();
    if (c.intake.packets < packets || c.processed < c.windows_completed || c.dropped > 0) {
      throw std::runtime_error(fmt::format(
          "playback: detector got {} of {} packets, processed {} of {} windows, dropped {}",
          c.intake.packets, packets, c.processed, c.windows_completed, c.dropped));
    }
    return c.processed;
  };
  const uint64_t recorded = record_chain(run);
  node->stop();
  return recorded;
}

}  // namespace evrace::playback
