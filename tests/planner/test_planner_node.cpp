// The planner's messages (Detection2DArray -> boxes, decision -> TargetGate / RaceStatus) and the
// node over DDS in one process: detections in, one TargetGate per window out, RaceStatus.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <vector>

#include "evrace/core/publisher.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/core/time_msg.hpp"
#include "evrace/planner/planner_node.hpp"
#include "evrace/planner/target_message.hpp"

namespace evrace::planner {
namespace {

namespace TG = evrace_msgs::msg::TargetGate_Constants;
namespace RS = evrace_msgs::msg::RaceStatus_Constants;

vision_msgs::msg::Detection2DArray detections(int64_t stamp_ns, const std::vector<GateBox>& boxes) {
  return detection_array(stamp_ns, "event_camera", boxes);
}

TEST(TargetMessage, GivenADetectionArray_WhenRead_ThenCentresSizesAndScoresAreTheBoxes) {
  const auto msg = detections(5, {{100, 80, 40, 30, 0.75}});
  EXPECT_EQ(msg.detections()[0].results()[0].hypothesis().class_id(), "gate");  // the detector's layout
  EXPECT_DOUBLE_EQ(msg.detections()[0].bbox().center().position().x(), 100);
  const auto boxes = gate_boxes(detections(5, {{100, 80, 40, 30, 0.75}, {20, 30, 10, 12, 0.5}}));
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_DOUBLE_EQ(boxes[0].cx, 100);
  EXPECT_DOUBLE_EQ(boxes[0].cy, 80);
  EXPECT_DOUBLE_EQ(boxes[0].w, 40);
  EXPECT_DOUBLE_EQ(boxes[0].h, 30);
  EXPECT_DOUBLE_EQ(boxes[0].score, 0.75);
  EXPECT_DOUBLE_EQ(boxes[1].score, 0.5);
}

TEST(TargetMessage, GivenEachState_WhenFilled_ThenBoxVisibilityAndGateIdFollowTheState) {
  PlannerParams params;
  std_msgs::msg::Header header;
  header.stamp(core::to_time_msg(1'000'000'123));
  header.frame_id("cam");
  TargetDecision d;
  d.state = TargetState::Tracking;
  d.target = GateBox{120, 90, 50, 40, 0.9};
  d.gate_index = 2;
  d.detection_count = 3;
  evrace_msgs::msg::TargetGate msg;
  fill_target_gate(d, params, header, msg);
  EXPECT_EQ(msg.state(), TG::STATE_TRACKING);
  EXPECT_TRUE(msg.gate_visible());
  EXPECT_EQ(msg.gate_id(), 2);
  EXPECT_EQ(msg.detection_count(), 3u);
  EXPECT_DOUBLE_EQ(msg.bbox().center().position().x(), 120);
  EXPECT_DOUBLE_EQ(msg.bbox().size_y(), 40);
  EXPECT_FLOAT_EQ(msg.score(), 0.9F);
  EXPECT_EQ(msg.header().frame_id(), "cam");
  EXPECT_EQ(core::from_time_msg(msg.header().stamp()), 1'000'000'123);

  d.state = TargetState::Holding;
  d.age_s = 0.25;
  fill_target_gate(d, params, header, msg);
  EXPECT_EQ(msg.state(), TG::STATE_HOLDING);
  EXPECT_FALSE(msg.gate_visible());
  EXPECT_DOUBLE_EQ(msg.bbox().size_x(), 50);  // the held box
  EXPECT_FLOAT_EQ(msg.age_s(), 0.25F);

  d.state = TargetState::Passed;
  d.gates_passed = 5;  // gate 0 of the second lap of 4 gates
  d.gate_index = 1;
  fill_target_gate(d, params, header, msg);
  EXPECT_EQ(msg.state(), TG::STATE_PASSED);
  EXPECT_EQ(msg.gate_id(), 0);
  EXPECT_DOUBLE_EQ(msg.bbox().size_x(), 0);

  d.state = TargetState::Searching;
  d.target.reset();
  fill_target_gate(d, params, header, msg);
  EXPECT_EQ(msg.state(), TG::STATE_SEARCHING);
  EXPECT_EQ(msg.gate_id(), -1);
}

TEST(TargetMessage, GivenAFinishedRace_WhenStatusIsMade_ThenFinishedWithEveryGate) {
  PlannerParams params;
  params.gate_count = 4;
  params.laps = 2;
  TargetDecision d;
  EXPECT_EQ(race_status(d, params, false, 0, 0).state(), RS::STATE_IDLE);
  d.gate_index = 3;
  d.lap = 1;
  EXPECT_EQ(race_status(d, params, true, 0, 1.5).state(), RS::STATE_RACING);
  d.finished = true;
  const auto s = race_status(d, params, true, 0, 9.5);
  EXPECT_EQ(s.state(), RS::STATE_FINISHED);
  EXPECT_EQ(s.gate_index(), 4u);
  EXPECT_EQ(s.lap_count(), 2u);
  EXPECT_DOUBLE_EQ(s.elapsed_s(), 9.5);
}

core::ParticipantOptions participant(const std::string& name) {
  core::ParticipantOptions o;
  o.node_name = name;
  o.domain_id = 1 + static_cast<int>((::getpid() + 131) % 230);
  o.profiles_file = EVRACE_QOS_FILE;
  return o;
}

TEST(PlannerNode, GivenDetectionsOverDds_WhenAGateIsConfirmed_ThenTargetsPerWindowAndRacingStatus) {
  PlannerNodeParams params;
  params.planner.confirm_windows = 3;
  PlannerNode node(params, participant("planner"));
  core::Participant peer(participant("peer"));
  core::Publisher<vision_msgs::msg::Detection2DArrayPubSubType> pub(peer, "/detector/detections");
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<evrace_msgs::msg::TargetGate> targets;
  std::vector<evrace_msgs::msg::RaceStatus> statuses;
  core::Subscriber<evrace_msgs::msg::TargetGatePubSubType> target_sub(
      peer, "/planner/target", [&](evrace_msgs::msg::TargetGate& m) {
        std::lock_guard lock(mutex);
        targets.push_back(m);
        cv.notify_all();
      });
  core::Subscriber<evrace_msgs::msg::RaceStatusPubSubType> status_sub(
      peer, "/planner/race_status", [&](evrace_msgs::msg::RaceStatus& m) {
        std::lock_guard lock(mutex);
        statuses.push_back(m);
        cv.notify_all();
      });
  node.start();
  ASSERT_TRUE(pub.wait_for_matched(1, std::chrono::seconds(10)));
  ASSERT_TRUE(target_sub.wait_for_matched(1, std::chrono::seconds(10)));
  ASSERT_TRUE(status_sub.wait_for_matched(1, std::chrono::seconds(10)));
  const int64_t t0 = 1'700'000'000'000'000'000;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int w = 0; w < 4; ++w) {
    std::vector<GateBox> boxes = {{100.0 + w, 80, 40, 30, 0.8}};
    if (w == 3) boxes.push_back({nan, 10, 5, 5, 0.9});  // garbage: rejected, never the target
    ASSERT_TRUE(pub.publish(detections(t0 + w * 10'000'000, boxes)));
  }
  {
    std::unique_lock lock(mutex);
    ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] {
      return targets.size() >= 4 && !statuses.empty() && statuses.back().state() == RS::STATE_RACING;
    }));
  }
  node.stop();
  std::lock_guard lock(mutex);
  ASSERT_EQ(targets.size(), 4u);
  EXPECT_EQ(targets[0].state(), TG::STATE_SEARCHING);  // being confirmed
  EXPECT_EQ(targets[1].state(), TG::STATE_SEARCHING);
  EXPECT_EQ(targets[2].state(), TG::STATE_TRACKING);
  EXPECT_DOUBLE_EQ(targets[2].bbox().center().position().x(), 102);
  EXPECT_EQ(targets[3].state(), TG::STATE_TRACKING);
  EXPECT_DOUBLE_EQ(targets[3].bbox().center().position().x(), 103);
  EXPECT_EQ(targets[3].detection_count(), 1u);
  EXPECT_EQ(core::from_time_msg(targets[3].header().stamp()), t0 + 30'000'000);
  EXPECT_EQ(node.counters().planner.rejected_boxes, 1u);
  ASSERT_FALSE(statuses.empty());
  EXPECT_EQ(statuses.back().state(), RS::STATE_RACING);
  EXPECT_EQ(statuses.back().gate_count(), 4u);
}

}  // namespace
}  // namespace evrace::planner
