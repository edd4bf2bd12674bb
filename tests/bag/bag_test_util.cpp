#include "bag_test_util.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <stdexcept>

#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/bag/qos_yaml.hpp"
#include "evrace/events/codec.hpp"
#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "vision_msgs/msg/Detection2DArrayPubSubTypes.h"

namespace evrace::bag::test {

TempDir::TempDir(const std::string& tag)
{
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("evrace_bag_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir()
{
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::vector<uint8_t> read_bytes(const std::filesystem::path& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_bytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

namespace {

template <class PubSub, class T>
std::vector<uint8_t> serialize(T msg)
{
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  if (!type.serialize(&msg, &payload)) {
    throw std::runtime_error(std::string("serialize failed for ") + type.getName());
  }
  return {payload.data, payload.data + payload.length};
}

void stamp(std_msgs::msg::Header& h, uint64_t t_ns, const std::string& frame)
{
  h.stamp().sec(static_cast<int32_t>(t_ns / 1'000'000'000ull));
  h.stamp().nanosec(static_cast<uint32_t>(t_ns % 1'000'000'000ull));
  h.frame_id(frame);
}

}  // namespace

std::vector<uint8_t> event_packet_cdr(int i, int events_per_packet)
{
  // Events spread over 1 ms starting at i ms, on a diagonal pattern of a 640x480 sensor.
  std::vector<events::Event> ev;
  for (int k = 0; k < events_per_packet; ++k) {
    events::Event e;
    e.t_ns = int64_t{i} * 1'000'000 + int64_t{k} * 1'000'000 / events_per_packet;
    e.x = static_cast<uint16_t>((i * 7 + k * 3) % 640);
    e.y = static_cast<uint16_t>((i * 5 + k) % 480);
    e.p = static_cast<uint8_t>((i + k) % 2);
    ev.push_back(e);
  }
  auto encoder = events::make_encoder(events::Encoding::Evt3);
  event_camera_msgs::msg::EventPacket m;
  const uint64_t time_base = encoder->encode(ev, m.events());
  stamp(m.header(), kSampleT0 + uint64_t(i) * 1'000'000, "event_camera");
  m.height(480);
  m.width(640);
  m.seq(static_cast<uint64_t>(i));
  m.time_base(time_base);
  m.encoding("evt3");
  m.is_bigendian(false);
  return serialize<event_camera_msgs::msg::EventPacketPubSubType>(m);
}

std::vector<uint8_t> detections_cdr(int i)
{
  vision_msgs::msg::Detection2DArray a;
  stamp(a.header(), kSampleT0 + uint64_t(i) * 1'000'000, "event_camera");
  for (int k = 0; k < 1 + i % 3; ++k) {
    vision_msgs::msg::Detection2D d;
    d.header(a.header());
    vision_msgs::msg::ObjectHypothesisWithPose h;
    h.hypothesis().class_id("gate");
    h.hypothesis().score(0.5 + 0.1 * k);
    d.results().push_back(h);
    d.bbox().center().position().x(100.0 + i + k);
    d.bbox().center().position().y(80.0 + k);
    d.bbox().size_x(40.0);
    d.bbox().size_y(30.0 + k);
    d.id("gate" + std::to_string(k));
    a.detections().push_back(d);
  }
  return serialize<vision_msgs::msg::Detection2DArrayPubSubType>(a);
}

std::vector<uint8_t> twist_cdr(int i)
{
  geometry_msgs::msg::TwistStamped t;
  stamp(t.header(), kSampleT0 + uint64_t(i) * 1'000'000, "base_link");
  t.twist().linear().x(1.0);
  t.twist().linear().y(0.01 * i);
  t.twist().linear().z(-0.02 * i);
  t.twist().angular().z(0.5);
  return serialize<geometry_msgs::msg::TwistStampedPubSubType>(t);
}

SampleCapture write_sample_capture(const std::filesystem::path& path, Compression compression,
                                   int packets, uint64_t chunk_size_bytes)
{
  McapWriterOptions options;
  options.compression = compression;
  options.chunk_size_bytes = chunk_size_bytes;
  options.sync_chunks = false;
  McapWriter w(path, options);
  const std::string sensor_qos = offered_qos_yaml(
      {OfferedQos{History::KeepLast, 5, Reliability::BestEffort, Durability::Volatile}});
  const std::string default_qos = offered_qos_yaml({OfferedQos{}});
  const uint16_t ev = w.add_channel(w.add_ros2_schema("event_camera_msgs/msg/EventPacket"),
                                    kEventsTopic, "cdr", {{"offered_qos_profiles", sensor_qos}});
  const uint16_t det = w.add_channel(w.add_ros2_schema("vision_msgs/msg/Detection2DArray"),
                                     kDetectionsTopic, "cdr", {{"offered_qos_profiles", default_qos}});
  const uint16_t tw = w.add_channel(w.add_ros2_schema("geometry_msgs/msg/TwistStamped"), kTwistTopic,
                                    "cdr", {{"offered_qos_profiles", default_qos}});
  SampleCapture c;
  c.per_topic.assign(3, 0);
  for (int i = 0; i < packets; ++i) {
    const uint64_t t = kSampleT0 + uint64_t(i) * 1'000'000;
    w.write(ev, t, t, event_packet_cdr(i));
    ++c.per_topic[0];
    if (i % 10 == 0) {
      w.write(det, t + 500'000, t + 500'000, detections_cdr(i));
      ++c.per_topic[1];
    }
    if (i % 5 == 0) {
      w.write(tw, t + 600'000, t + 600'000, twist_cdr(i));
      ++c.per_topic[2];
    }
  }
  w.close();
  c.messages = c.per_topic[0] + c.per_topic[1] + c.per_topic[2];
  return c;
}

}  // namespace evrace::bag::test
