#include "evrace/planner/target_message.hpp"

#include <limits>

#include "evrace/core/time_msg.hpp"

namespace evrace::planner {

namespace {

uint8_t wire_state(TargetState s) {
  namespace C = evrace_msgs::msg::TargetGate_Constants;
  switch (s) {
    case TargetState::Searching: return C::STATE_SEARCHING;
    case TargetState::Tracking: return C::STATE_TRACKING;
    case TargetState::Holding: return C::STATE_HOLDING;
    case TargetState::Passed: return C::STATE_PASSED;
  }
  return C::STATE_SEARCHING;
}

}  // namespace

std::vector<GateBox> gate_boxes(const vision_msgs::msg::Detection2DArray& msg) {
  std::vector<GateBox> out;
  out.reserve(msg.detections().size());
  for (const vision_msgs::msg::Detection2D& det : msg.detections()) {
    GateBox b;
    b.cx = det.bbox().center().position().x();
    b.cy = det.bbox().center().position().y();
    b.w = det.bbox().size_x();
    b.h = det.bbox().size_y();
    b.score = det.results().empty() ? 0.0 : det.results()[0].hypothesis().score();
    out.push_back(b);
  }
  return out;
}

vision_msgs::msg::Detection2DArray detection_array(int64_t stamp_ns, const std::string& frame_id,
                                                   std::span<const GateBox> boxes) {
  vision_msgs::msg::Detection2DArray msg;
  msg.header().stamp(core::to_time_msg(stamp_ns));
  msg.header().frame_id(frame_id);
  for (const GateBox& b : boxes) {
    vision_msgs::msg::Detection2D d;
    d.header(msg.header());
    d.bbox().center().position().x(b.cx);
    d.bbox().center().position().y(b.cy);
    d.bbox().size_x(b.w);
    d.bbox().size_y(b.h);
    vision_msgs::msg::ObjectHypothesisWithPose h;
    h.hypothesis().class_id("gate");
    h.hypothesis().score(b.score);
    d.results().push_back(h);
    msg.detections().push_back(d);
  }
  return msg;
}

void fill_target_gate(const TargetDecision& d, const PlannerParams& params,
                      const std_msgs::msg::Header& header, evrace_msgs::msg::TargetGate& out) {
  out.header(header);
  out.window_start(header.stamp());  // Detection2DArray carries only the window's end
  out.window_events(0);              // unknown to the planner
  out.state(wire_state(d.state));
  out.gate_visible(d.state == TargetState::Tracking);
  out.detection_count(d.detection_count);
  out.age_s(static_cast<float>(d.age_s));
  out.next_gate_bearing(d.next_gate_bearing ? static_cast<float>(*d.next_gate_bearing)
                                            : std::numeric_limits<float>::quiet_NaN());
  out.next_gate_distance(d.next_gate_distance ? static_cast<float>(*d.next_gate_distance)
                                              : std::numeric_limits<float>::quiet_NaN());
  vision_msgs::msg::BoundingBox2D box;
  out.score(0.0F);
  if (d.target && (d.state == TargetState::Tracking || d.state == TargetState::Holding)) {
    box.center().position().x(d.target->cx);
    box.center().position().y(d.target->cy);
    box.size_x(d.target->w);
    box.size_y(d.target->h);
    out.score(static_cast<float>(d.target->score));
  }
  out.bbox(box);
  if (d.state == TargetState::Passed && d.gates_passed > 0) {
    out.gate_id(static_cast<int32_t>((d.gates_passed - 1) % params.gate_count));
  } else if (d.state == TargetState::Tracking || d.state == TargetState::Holding) {
    out.gate_id(static_cast<int32_t>(d.gate_index));
  } else {
    out.gate_id(-1);
  }
}

evrace_msgs::msg::RaceStatus race_status(const TargetDecision& d, const PlannerParams& params,
                                         bool started, int64_t stamp_ns, double elapsed_s) {
  namespace C = evrace_msgs::msg::RaceStatus_Constants;
  evrace_msgs::msg::RaceStatus s;
  s.header().stamp(core::to_time_msg(stamp_ns));
  s.header().frame_id("");
  s.state(!started ? C::STATE_IDLE : d.finished ? C::STATE_FINISHED : C::STATE_RACING);
  s.gate_index(d.finished ? params.gate_count : d.gate_index);
  s.gate_count(params.gate_count);
  s.lap(d.lap);
  s.lap_count(params.laps);
  s.elapsed_s(started ? elapsed_s : 0.0);
  s.message(started ? (d.finished ? "every lap flown" : std::string(state_name(d.state))) : "waiting for detections");
  return s;
}

}  // namespace evrace::planner
