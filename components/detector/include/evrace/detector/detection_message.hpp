#pragma once
// WindowResult <-> vision_msgs/msg/Detection2DArray:
//   header.stamp     the window's last event (stamp_ns: host time live, sensor time offline)
//   header.frame_id  the EventPacket's frame_id
//   detections[i]    header as above; bbox.center = box centre, size_x = width, size_y = height,
//                    in SENSOR pixels (x right, y down); results[0].hypothesis.class_id "gate",
//                    score = confidence; id "" (no tracking).

#include <string>
#include <vector>

#include "evrace/detector/window_inference.hpp"
#include "vision_msgs/msg/Detection2DArray.h"

namespace evrace::detector {

inline constexpr const char* kGateClass = "gate";

void fill_detection_array(const WindowResult& result, const std::string& frame_id,
                          vision_msgs::msg::Detection2DArray& msg);

// Back to sensor boxes (top-left corner form); class_id 0 for "gate", 1 for anything else.
std::vector<SensorDetection> read_detection_array(const vision_msgs::msg::Detection2DArray& msg);

}  // namespace evrace::detector
