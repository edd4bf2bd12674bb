#include "evrace/detector/detection_message.hpp"

#include "evrace/core/time_msg.hpp"

namespace evrace::detector {

void fill_detection_array(const WindowResult& result, const std::string& frame_id,
                          vision_msgs::msg::Detection2DArray& msg) {
  msg.header().stamp(core::to_time_msg(result.stamp_ns));
  msg.header().frame_id(frame_id);
  msg.detections().clear();
  msg.detections().reserve(result.detections.size());
  for (const SensorDetection& d : result.detections) {
    vision_msgs::msg::Detection2D det;
    det.header(msg.header());
    vision_msgs::msg::ObjectHypothesisWithPose hyp;
    hyp.hypothesis().class_id(kGateClass);
    hyp.hypothesis().score(d.score);
    det.results().push_back(hyp);
    det.bbox().center().position().x(static_cast<double>(d.x) + 0.5 * static_cast<double>(d.w));
    det.bbox().center().position().y(static_cast<double>(d.y) + 0.5 * static_cast<double>(d.h));
    det.bbox().center().theta(0.0);
    det.bbox().size_x(d.w);
    det.bbox().size_y(d.h);
    msg.detections().push_back(std::move(det));
  }
}

std::vector<SensorDetection> read_detection_array(const vision_msgs::msg::Detection2DArray& msg) {
  std::vector<SensorDetection> out;
  out.reserve(msg.detections().size());
  for (const vision_msgs::msg::Detection2D& det : msg.detections()) {
    SensorDetection d;
    const double w = det.bbox().size_x();
    const double h = det.bbox().size_y();
    d.x = static_cast<float>(det.bbox().center().position().x() - 0.5 * w);
    d.y = static_cast<float>(det.bbox().center().position().y() - 0.5 * h);
    d.w = static_cast<float>(w);
    d.h = static_cast<float>(h);
    if (!det.results().empty()) {
      d.score = static_cast<float>(det.results()[0].hypothesis().score());
      d.class_id = det.results()[0].hypothesis().class_id() == kGateClass ? 0 : 1;
    }
    out.push_back(d);
  }
  return out;
}

}  // namespace evrace::detector
