#pragma once
// The planner's messages:
//   vision_msgs/Detection2DArray -> GateBox list (bbox centre and size in sensor pixels, the first
//   hypothesis' score; see components/detector/detection_message.hpp for the layout);
//   TargetDecision -> evrace_msgs/TargetGate (fields: idl/evrace_msgs/msg/TargetGate.msg) and
//   evrace_msgs/RaceStatus (the stack's belief: gates the planner counted as passed).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "evrace/planner/race_planner.hpp"
#include "evrace_msgs/msg/RaceStatus.h"
#include "evrace_msgs/msg/TargetGate.h"
#include "vision_msgs/msg/Detection2DArray.h"

namespace evrace::planner {

std::vector<GateBox> gate_boxes(const vision_msgs::msg::Detection2DArray& msg);
// The reverse, in the detector's layout (class "gate", the box's score): for captures and tests.
vision_msgs::msg::Detection2DArray detection_array(int64_t stamp_ns, const std::string& frame_id,
                                                   std::span<const GateBox> boxes);

// header: the detections' header (stamp = the window's last event, frame_id the camera's).
void fill_target_gate(const TargetDecision& decision, const PlannerParams& params,
                      const std_msgs::msg::Header& header, evrace_msgs::msg::TargetGate& out);

// started: a window arrived (RACING from then on, FINISHED once every lap is flown).
evrace_msgs::msg::RaceStatus race_status(const TargetDecision& decision, const PlannerParams& params,
                                         bool started, int64_t stamp_ns, double elapsed_s);

}  // namespace evrace::planner
