// DetectorNode over DDS in one process: EventPackets in, Detection2DArray out (sensor pixels,
// stamp = host time of the window's last event, frame from the packets), counters.
#include <gtest/gtest.h>
#include <unistd.h>

#include <condition_variable>
#include <mutex>
#include <thread>

#include "detector_test_util.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/core/time_msg.hpp"
#include "evrace/detector/detection_message.hpp"
#include "evrace/detector/detector_node.hpp"

namespace evrace::detector {
namespace {

core::ParticipantOptions participant(const std::string& name) {
  core::ParticipantOptions o;
  o.node_name = name;
  o.domain_id = 1 + static_cast<int>((::getpid() + 97) % 230);
  o.profiles_file = EVRACE_QOS_FILE;
  return o;
}

TEST(DetectorNode, GivenPacketsOverDds_WhenTwoWindowsComplete_ThenTwoDetectionArraysInSensorPixels) {
  DetectorConfig config = test::test_config(1000);
  config.confidence_threshold = 0.5;
  config.diagnostics_period_s = 0.2;
  auto model = test::tiny_model(1);
  test::force_output(*model, nn::Box{16, 11, 20, 30}, 0.9);
  DetectorNodeOptions options;
  options.participant = participant("detector");
  options.input_fallback_profile = core::profiles::reliable_reader;
  options.lookup = core::QosLookup::fallback_only;
  DetectorNode node(config, std::move(model), options);

  core::Participant peer(participant("peer"));
  core::Publisher<event_camera_msgs::msg::EventPacketPubSubType> pub(
      peer, "/event_camera/events", core::profiles::reliable_writer, core::QosLookup::fallback_only);
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<vision_msgs::msg::Detection2DArray> received;
  core::Subscriber<vision_msgs::msg::Detection2DArrayPubSubType> sub(
      peer, "/detector/detections",
      [&](vision_msgs::msg::Detection2DArray& m) {
        std::lock_guard lock(mutex);
        received.push_back(m);
        cv.notify_all();
      },
      core::profiles::default_reader, core::QosLookup::fallback_only);

  node.start();
  ASSERT_TRUE(pub.wait_for_matched(1, std::chrono::seconds(10)));
  ASSERT_TRUE(node.wait_for_matched_subscribers(1, std::chrono::seconds(10)));
  const auto ev = test::random_events(2200, 60, 50, 1, 500);
  const int64_t host0 = 1'700'000'000'000'000'000;
  const auto send = [&](uint64_t seq) {
    const size_t begin = 440 * seq;
    const std::vector<events::Event> part(ev.begin() + begin, ev.begin() + begin + 440);
    return pub.publish(test::make_packet(part, {60, 50}, seq, host0 + (part.front().t_ns - ev.front().t_ns)));
  };
  const auto wait_for = [&](size_t n) {
    std::unique_lock lock(mutex);
    return cv.wait_for(lock, std::chrono::seconds(10), [&] { return received.size() >= n; });
  };
  // Window 0 completes in packet 2, window 1 in packet 4; waiting in between keeps latest-wins
  // from dropping window 0 on a loaded machine.
  for (uint64_t seq = 0; seq < 3; ++seq) ASSERT_TRUE(send(seq));
  ASSERT_TRUE(wait_for(1));
  for (uint64_t seq = 3; seq < 5; ++seq) ASSERT_TRUE(send(seq));
  ASSERT_TRUE(wait_for(2)) << "received " << received.size();
  node.stop();
  ASSERT_EQ(received.size(), 2u);
  for (size_t w = 0; w < 2; ++w) {
    const auto& m = received[w];
    EXPECT_EQ(m.header().frame_id(), "cam0");
    EXPECT_EQ(core::from_time_msg(m.header().stamp()), host0 + (ev[1000 * w + 999].t_ns - ev.front().t_ns));
    const auto boxes = read_detection_array(m);
    ASSERT_EQ(boxes.size(), 1u);
    EXPECT_NEAR(boxes[0].x, 10.0, 1e-3);
    EXPECT_NEAR(boxes[0].y, 10.0, 1e-3);
    EXPECT_NEAR(boxes[0].score, 0.9, 1e-5);
  }
  const DetectorNodeCounters c = node.counters();
  EXPECT_EQ(c.intake.packets, 5u);
  EXPECT_EQ(c.windows_completed, 2u);
  EXPECT_EQ(c.processed + c.dropped, 2u);
  EXPECT_EQ(c.processed, 2u);
  EXPECT_EQ(c.detections, 2u);
  EXPECT_EQ(c.intake.seq_gaps, 0u);
  node.stop();  // idempotent
}

}  // namespace
}  // namespace evrace::detector
