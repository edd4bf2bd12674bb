#include "capture_compare.hpp"

#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <vector>

#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "vision_msgs/msg/Detection2DArrayPubSubTypes.h"
#include "evrace/bag/bag_reader.hpp"
#include "evrace/events/codec.hpp"

namespace evrace::playback {

namespace {

struct TopicMessages {
  std::string type;
  std::vector<std::vector<uint8_t>> data;
};

std::map<std::string, TopicMessages> load(const std::filesystem::path& path) {
  std::map<std::string, TopicMessages> out;
  auto reader = bag::open_bag(path);
  for (const bag::BagTopic& t : reader->topics()) out[t.name].type = t.type;
  bag::BagMessage msg;
  while (reader->next(msg)) out[msg.topic->name].data.push_back(std::move(msg.data));
  return out;
}

template <class PubSub>
bool decode(const std::vector<uint8_t>& cdr, typename PubSub::type& out) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(cdr.size()));
  std::copy(cdr.begin(), cdr.end(), payload.data);
  payload.length = static_cast<uint32_t>(cdr.size());
  try {
    return type.deserialize(&payload, &out);
  } catch (...) {
    return false;
  }
}

int64_t stamp_ns(const builtin_interfaces::msg::Time& t) { return int64_t{t.sec()} * 1'000'000'000 + t.nanosec(); }

// Each returns "" when equal within tolerance, else "field: actual vs golden".
std::string diff_event_packet(const std::vector<uint8_t>& a_cdr, const std::vector<uint8_t>& g_cdr,
                              const FieldTolerances& tol) {
  event_camera_msgs::msg::EventPacket a, g;
  if (!decode<event_camera_msgs::msg::EventPacketPubSubType>(a_cdr, a)) return "actual: not a valid EventPacket CDR";
  if (!decode<event_camera_msgs::msg::EventPacketPubSubType>(g_cdr, g)) return "golden: not a valid EventPacket CDR";
  if (tol.stamp_ns >= 0 && std::llabs(stamp_ns(a.header().stamp()) - stamp_ns(g.header().stamp())) > tol.stamp_ns) {
    return fmt::format("header.stamp: {} ns vs {} ns (tolerance {})", stamp_ns(a.header().stamp()),
                       stamp_ns(g.header().stamp()), tol.stamp_ns);
  }
  if (a.header().frame_id() != g.header().frame_id()) return fmt::format("header.frame_id: '{}' vs '{}'", a.header().frame_id(), g.header().frame_id());
  if (a.width() != g.width() || a.height() != g.height()) return fmt::format("size: {}x{} vs {}x{}", a.width(), a.height(), g.width(), g.height());
  if (a.seq() != g.seq()) return fmt::format("seq: {} vs {}", a.seq(), g.seq());
  if (a.encoding() != g.encoding()) return fmt::format("encoding: '{}' vs '{}'", a.encoding(), g.encoding());
  if (tol.compare_time_base && a.time_base() != g.time_base()) return fmt::format("time_base: {} vs {}", a.time_base(), g.time_base());
  const auto encoding = events::parse_encoding(g.encoding());
  if (!encoding) {
    return a.events() == g.events() ? "" : fmt::format("events: bytes differ (encoding '{}' not decodable)", g.encoding());
  }
  // Fresh decoders per message: evt3 packets from evrace's encoder carry their own TIME_HIGH.
  std::vector<events::Event> ea, eg;
  events::make_decoder(*encoding, {a.width(), a.height()})->decode(a.events(), a.time_base(), ea);
  events::make_decoder(*encoding, {g.width(), g.height()})->decode(g.events(), g.time_base(), eg);
  if (ea.size() != eg.size()) return fmt::format("events: {} decoded vs {}", ea.size(), eg.size());
  for (size_t i = 0; i < ea.size(); ++i) {
    const events::Event& x = ea[i];
    const events::Event& y = eg[i];
    if (x.x != y.x || x.y != y.y || x.p != y.p || std::llabs(x.t_ns - y.t_ns) > tol.event_time_ns) {
      return fmt::format("events[{}]: (t {} x {} y {} p {}) vs (t {} x {} y {} p {})", i, x.t_ns, x.x, x.y, int(x.p),
                         y.t_ns, y.x, y.y, int(y.p));
    }
  }
  return "";
}

std::string diff_value(const char* field, double a, double g, double tol) {
  if (std::isnan(a) && std::isnan(g)) return "";
  if (!(std::fabs(a - g) <= tol)) return fmt::format("{}: {} vs {} (tolerance {})", field, a, g, tol);
  return "";
}

std::string diff_twist(const std::vector<uint8_t>& a_cdr, const std::vector<uint8_t>& g_cdr, const FieldTolerances& tol) {
  geometry_msgs::msg::TwistStamped a, g;
  if (!decode<geometry_msgs::msg::TwistStampedPubSubType>(a_cdr, a)) return "actual: not a valid TwistStamped CDR";
  if (!decode<geometry_msgs::msg::TwistStampedPubSubType>(g_cdr, g)) return "golden: not a valid TwistStamped CDR";
  if (tol.stamp_ns >= 0 && std::llabs(stamp_ns(a.header().stamp()) - stamp_ns(g.header().stamp())) > tol.stamp_ns) {
    return fmt::format("header.stamp: {} vs {}", stamp_ns(a.header().stamp()), stamp_ns(g.header().stamp()));
  }
  const auto& la = a.twist().linear();
  const auto& lg = g.twist().linear();
  const auto& aa = a.twist().angular();
  const auto& ag = g.twist().angular();
  for (const std::string& d : {diff_value("twist.linear.x", la.x(), lg.x(), tol.value_abs),
                               diff_value("twist.linear.y", la.y(), lg.y(), tol.value_abs),
                               diff_value("twist.linear.z", la.z(), lg.z(), tol.value_abs),
                               diff_value("twist.angular.x", aa.x(), ag.x(), tol.value_abs),
                               diff_value("twist.angular.y", aa.y(), ag.y(), tol.value_abs),
                               diff_value("twist.angular.z", aa.z(), ag.z(), tol.value_abs)}) {
    if (!d.empty()) return d;
  }
  return "";
}

// Detections: the same number per message, in the same order (the detector publishes them by
// decreasing score), each within the box and score tolerances.
std::string diff_detections(const std::vector<uint8_t>& a_cdr, const std::vector<uint8_t>& g_cdr,
                            const FieldTolerances& tol) {
  vision_msgs::msg::Detection2DArray a, g;
  if (!decode<vision_msgs::msg::Detection2DArrayPubSubType>(a_cdr, a)) return "actual: not a valid Detection2DArray CDR";
  if (!decode<vision_msgs::msg::Detection2DArrayPubSubType>(g_cdr, g)) return "golden: not a valid Detection2DArray CDR";
  if (tol.stamp_ns >= 0 && std::llabs(stamp_ns(a.header().stamp()) - stamp_ns(g.header().stamp())) > tol.stamp_ns) {
    return fmt::format("header.stamp: {} ns vs {} ns (tolerance {})", stamp_ns(a.header().stamp()),
                       stamp_ns(g.header().stamp()), tol.stamp_ns);
  }
  if (a.header().frame_id() != g.header().frame_id()) {
    return fmt::format("header.frame_id: '{}' vs '{}'", a.header().frame_id(), g.header().frame_id());
  }
  if (a.detections().size() != g.detections().size()) {
    return fmt::format("detections: {} vs {}", a.detections().size(), g.detections().size());
  }
  for (size_t i = 0; i < a.detections().size(); ++i) {
    const vision_msgs::msg::Detection2D& da = a.detections()[i];
    const vision_msgs::msg::Detection2D& dg = g.detections()[i];
    const std::string at = fmt::format("detections[{}].", i);
    if (da.id() != dg.id()) return fmt::format("{}id: '{}' vs '{}'", at, da.id(), dg.id());
    const auto& ba = da.bbox();
    const auto& bg = dg.bbox();
    for (const std::string& d :
         {diff_value((at + "bbox.center.x").c_str(), ba.center().position().x(), bg.center().position().x(), tol.box_px),
          diff_value((at + "bbox.center.y").c_str(), ba.center().position().y(), bg.center().position().y(), tol.box_px),
          diff_value((at + "bbox.size_x").c_str(), ba.size_x(), bg.size_x(), tol.box_px),
          diff_value((at + "bbox.size_y").c_str(), ba.size_y(), bg.size_y(), tol.box_px)}) {
      if (!d.empty()) return d;
    }
    if (da.results().size() != dg.results().size()) {
      return fmt::format("{}results: {} vs {}", at, da.results().size(), dg.results().size());
    }
    for (size_t k = 0; k < da.results().size(); ++k) {
      const auto& ha = da.results()[k].hypothesis();
      const auto& hg = dg.results()[k].hypothesis();
      if (ha.class_id() != hg.class_id()) {
        return fmt::format("{}results[{}].class_id: '{}' vs '{}'", at, k, ha.class_id(), hg.class_id());
      }
      const std::string d = diff_value(fmt::format("{}results[{}].score", at, k).c_str(), ha.score(), hg.score(), tol.score_abs);
      if (!d.empty()) return d;
    }
  }
  return "";
}

// RTPS pads serialized samples to 4 bytes with zeros: equal up to that padding.
std::string diff_bytes(const std::vector<uint8_t>& a, const std::vector<uint8_t>& g) {
  const size_t n = std::min(a.size(), g.size());
  for (size_t i = 0; i < n; ++i) {
    if (a[i] != g[i]) return fmt::format("byte {}: 0x{:02x} vs 0x{:02x}", i, a[i], g[i]);
  }
  const std::vector<uint8_t>& longer = a.size() > g.size() ? a : g;
  if (longer.size() - n > 3) return fmt::format("size: {} bytes vs {}", a.size(), g.size());
  for (size_t i = n; i < longer.size(); ++i) {
    if (longer[i] != 0) return fmt::format("byte {}: non-zero past the other's end", i);
  }
  return "";
}

}  // namespace

Comparison compare_captures(const std::filesystem::path& actual, const std::filesystem::path& golden,
                            const FieldTolerances& defaults, const std::map<std::string, FieldTolerances>& tolerances) {
  Comparison result;
  const auto a = load(actual);
  const auto g = load(golden);
  auto fail = [&](std::string what) {
    result.equal = false;
    result.first_difference = std::move(what);
    return result;
  };
  for (const auto& [topic, gm] : g) {
    if (a.count(topic) == 0) return fail(fmt::format("topic {}: in the golden capture, missing in {}", topic, actual.string()));
  }
  for (const auto& [topic, am] : a) {
    auto it = g.find(topic);
    if (it == g.end()) return fail(fmt::format("topic {}: in {}, not in the golden capture", topic, actual.string()));
    const TopicMessages& gm = it->second;
    if (am.type != gm.type) return fail(fmt::format("topic {}: type {} vs golden {}", topic, am.type, gm.type));
    auto tol_it = tolerances.find(topic);
    const FieldTolerances& tol = tol_it == tolerances.end() ? defaults : tol_it->second;
    const size_t n = std::min(am.data.size(), gm.data.size());
    for (size_t i = 0; i < n; ++i) {
      std::string d;
      if (gm.type == "event_camera_msgs/msg/EventPacket" || gm.type == "event_array_msgs/msg/EventArray") {
        d = diff_event_packet(am.data[i], gm.data[i], tol);
      } else if (gm.type == "geometry_msgs/msg/TwistStamped") {
        d = diff_twist(am.data[i], gm.data[i], tol);
      } else if (gm.type == "vision_msgs/msg/Detection2DArray") {
        d = diff_detections(am.data[i], gm.data[i], tol);
      } else {
        d = diff_bytes(am.data[i], gm.data[i]);
      }
      if (!d.empty()) return fail(fmt::format("topic {} message {}: {} (actual vs golden)", topic, i, d));
      ++result.messages_compared;
    }
    if (am.data.size() != gm.data.size()) {
      return fail(fmt::format("topic {}: {} messages vs {} in the golden capture (first {} equal)", topic,
                              am.data.size(), gm.data.size(), n));
    }
  }
  return result;
}

}  // namespace evrace::playback
