// recorder_make_load_bag <folder>: 1 s of detections (40 Hz, /detector/detections) and velocity
// setpoints (100 Hz, /controller/cmd_vel), reliable, for bench_record.sh to play in a loop beside
// the 24 Mev/s event stream.
#include <cstdio>
#include <exception>

#include "bag_test_util.hpp"
#include "evrace/bag/qos_yaml.hpp"
#include "evrace/recorder/rosbag_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output bag folder>\n", argv[0]);
    return 2;
  }
  try {
    namespace bt = evrace::bag::test;
    evrace::recorder::RosbagWriterOptions o;
    o.folder = argv[1];
    evrace::recorder::RosbagWriter w(o);
    const std::string qos = evrace::bag::offered_qos_yaml({evrace::bag::OfferedQos{}});
    const int det = w.add_topic(bt::kDetectionsTopic, "vision_msgs/msg/Detection2DArray", qos);
    const int cmd = w.add_topic(bt::kTwistTopic, "geometry_msgs/msg/TwistStamped", qos);
    for (int ms = 0; ms < 1000; ++ms) {
      const uint64_t t = bt::kSampleT0 + uint64_t(ms) * 1'000'000;
      if (ms % 25 == 0) w.write(det, t, t, bt::detections_cdr(ms / 25));
      if (ms % 10 == 0) w.write(cmd, t, t, bt::twist_cdr(ms / 10));
    }
    w.close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "recorder_make_load_bag: %s\n", e.what());
    return 1;
  }
  return 0;
}
