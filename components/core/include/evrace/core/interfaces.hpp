#pragma once
// The stack's topics, each named once (like PX4's message list): every node, tool and test takes
// its default topic from here; params and remaps may still move a topic elsewhere.

#include <string_view>

namespace evrace::core::topics {

// event_camera_msgs/msg/EventPacket (evt3, mono, libcaer): driver, player -> detector, recorder
inline constexpr std::string_view kEvents = "/event_camera/events";
// vision_msgs/msg/Detection2DArray, boxes in sensor pixels: detector -> planner, viewer, recorder
inline constexpr std::string_view kDetections = "/detector/detections";

}  // namespace evrace::core::topics
