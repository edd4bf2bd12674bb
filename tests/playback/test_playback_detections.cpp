// The decoded Detection2DArray comparison of the playback harness: boxes and scores within
// tolerances, counts, classes and frames exactly; a failure names the message and the field.
#include <gtest/gtest.h>

#include <functional>

#include "bag_test_util.hpp"
#include "capture_compare.hpp"
#include "evrace/recorder/rosbag_writer.hpp"
#include "vision_msgs/msg/Detection2DArrayPubSubTypes.h"

namespace evrace::playback {
namespace {

using bag::test::TempDir;
using Edit = std::function<void(int, vision_msgs::msg::Detection2DArray&)>;

std::vector<uint8_t> to_cdr(vision_msgs::msg::Detection2DArray& m) {
  vision_msgs::msg::Detection2DArrayPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  if (!type.serialize(&m, &payload)) throw std::runtime_error("serialize failed");
  return {payload.data, payload.data + payload.length};
}

vision_msgs::msg::Detection2DArray from_cdr(const std::vector<uint8_t>& cdr) {
  vision_msgs::msg::Detection2DArrayPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(cdr.size()));
  std::copy(cdr.begin(), cdr.end(), payload.data);
  payload.length = static_cast<uint32_t>(cdr.size());
  vision_msgs::msg::Detection2DArray m;
  if (!type.deserialize(&payload, &m)) throw std::runtime_error("deserialize failed");
  return m;
}

// Five messages of bag_test_util's detections (1-3 boxes each), edited by `edit`.
void write_capture(const std::filesystem::path& folder, const Edit& edit) {
  recorder::RosbagWriterOptions o;
  o.folder = folder;
  o.sync_chunks = false;
  recorder::RosbagWriter w(o);
  const int t = w.add_topic(bag::test::kDetectionsTopic, "vision_msgs/msg/Detection2DArray", "");
  for (int i = 0; i < 5; ++i) {
    vision_msgs::msg::Detection2DArray m = from_cdr(bag::test::detections_cdr(i));
    edit(i, m);
    const std::vector<uint8_t> cdr = to_cdr(m);
    w.write(t, uint64_t(i) * 1000, uint64_t(i) * 1000, cdr);
  }
  w.close();
}

FieldTolerances loose() {
  FieldTolerances t;
  t.box_px = 0.05;
  t.score_abs = 1e-4;
  return t;
}

TEST(PlaybackDetections, GivenSmallBoxAndScoreChanges_WhenComparedWithTolerance_ThenEqualAndStrictFails) {
  TempDir dir("pb_det_tol");
  write_capture(dir / "golden", [](int, vision_msgs::msg::Detection2DArray&) {});
  write_capture(dir / "actual", [](int i, vision_msgs::msg::Detection2DArray& m) {
    if (i != 2) return;
    auto& d = m.detections()[1];
    d.bbox().center().position().x(d.bbox().center().position().x() + 0.01);
    d.results()[0].hypothesis().score(d.results()[0].hypothesis().score() + 5e-5);
  });
  const Comparison c = compare_captures(dir / "actual", dir / "golden", loose());
  EXPECT_TRUE(c.equal) << c.first_difference;
  EXPECT_EQ(c.messages_compared, 5u);
  const Comparison strict = compare_captures(dir / "actual", dir / "golden");
  EXPECT_FALSE(strict.equal);
  EXPECT_NE(strict.first_difference.find("message 2"), std::string::npos) << strict.first_difference;
  EXPECT_NE(strict.first_difference.find("detections[1].bbox.center.x"), std::string::npos)
      << strict.first_difference;
}

TEST(PlaybackDetections, GivenScoreBeyondTolerance_WhenCompared_ThenScoreFieldNamed) {
  TempDir dir("pb_det_score");
  write_capture(dir / "golden", [](int, vision_msgs::msg::Detection2DArray&) {});
  write_capture(dir / "actual", [](int i, vision_msgs::msg::Detection2DArray& m) {
    if (i == 4) m.detections()[0].results()[0].hypothesis().score(0.9);
  });
  const Comparison c = compare_captures(dir / "actual", dir / "golden", loose());
  EXPECT_FALSE(c.equal);
  EXPECT_NE(c.first_difference.find("message 4"), std::string::npos) << c.first_difference;
  EXPECT_NE(c.first_difference.find("results[0].score"), std::string::npos) << c.first_difference;
}

TEST(PlaybackDetections, GivenMissingDetection_WhenCompared_ThenCountNamed) {
  TempDir dir("pb_det_count");
  write_capture(dir / "golden", [](int, vision_msgs::msg::Detection2DArray&) {});
  write_capture(dir / "actual", [](int i, vision_msgs::msg::Detection2DArray& m) {
    if (i == 1) m.detections().pop_back();
  });
  const Comparison c = compare_captures(dir / "actual", dir / "golden", loose());
  EXPECT_FALSE(c.equal);
  EXPECT_NE(c.first_difference.find("detections: 1 vs 2"), std::string::npos) << c.first_difference;
}

TEST(PlaybackDetections, GivenOtherClassOrFrame_WhenCompared_ThenNamedEvenWithTolerance) {
  TempDir dir("pb_det_class");
  write_capture(dir / "golden", [](int, vision_msgs::msg::Detection2DArray&) {});
  write_capture(dir / "class", [](int i, vision_msgs::msg::Detection2DArray& m) {
    if (i == 0) m.detections()[0].results()[0].hypothesis().class_id("person");
  });
  write_capture(dir / "frame", [](int i, vision_msgs::msg::Detection2DArray& m) {
    if (i == 3) m.header().frame_id("other");
  });
  const Comparison c = compare_captures(dir / "class", dir / "golden", loose());
  EXPECT_FALSE(c.equal);
  EXPECT_NE(c.first_difference.find("class_id: 'person' vs 'gate'"), std::string::npos) << c.first_difference;
  const Comparison f = compare_captures(dir / "frame", dir / "golden", loose());
  EXPECT_FALSE(f.equal);
  EXPECT_NE(f.first_difference.find("header.frame_id"), std::string::npos) << f.first_difference;
}

TEST(PlaybackDetections, GivenStampShift_WhenStampsCompared_ThenOnlyStrictStampFails) {
  TempDir dir("pb_det_stamp");
  write_capture(dir / "golden", [](int, vision_msgs::msg::Detection2DArray&) {});
  write_capture(dir / "actual", [](int, vision_msgs::msg::Detection2DArray& m) {
    m.header().stamp().nanosec(m.header().stamp().nanosec() + 100);
  });
  FieldTolerances t = loose();
  EXPECT_TRUE(compare_captures(dir / "actual", dir / "golden", t).equal);  // stamps not compared
  t.stamp_ns = 0;
  const Comparison c = compare_captures(dir / "actual", dir / "golden", t);
  EXPECT_FALSE(c.equal);
  EXPECT_NE(c.first_difference.find("header.stamp"), std::string::npos) << c.first_difference;
}

}  // namespace
}  // namespace evrace::playback
