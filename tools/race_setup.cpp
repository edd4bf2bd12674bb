#include "race_setup.hpp"

#include <fmt/core.h>

#include <stdexcept>

#include "evrace/detector/detection_pipeline.hpp"

namespace evrace::tools {

GateSourceFactory::GateSourceFactory(const GateSourceChoice& choice) {
  if (choice.gates == "oracle") {
    oracle_ = true;
    description_ = "oracle: the simulator's truth boxes at each window's middle";
    return;
  }
  if (choice.gates != "detector") {
    throw std::invalid_argument(
        fmt::format("--gates '{}' is not 'detector' or 'oracle'", choice.gates));
  }
  if (!choice.model.empty()) config_.model = choice.model;
  const auto path = detector::resolve_model_path(config_.model);
  model_ = detector::load_detector_model(path, choice.threads);
  config_ = detector::resolve_config(config_, *model_);
  description_ = fmt::format("detector: {} (live confidence >= {}, NMS IoU {})", path.string(),
                             config_.confidence_threshold, config_.nms_iou);
}

std::unique_ptr<race::GateSource> GateSourceFactory::make() {
  if (oracle_) return std::make_unique<race::OracleGates>();
  return std::make_unique<race::NetworkGates>(*model_, config_);
}

nlohmann::json race_json(const race::RaceResult& r) {
  nlohmann::json j;
  j["track"] = r.track;
  j["gate_source"] = r.gate_source;
  j["end"] = std::string(race::race_end_name(r.end));
  j["reason"] = r.reason;
  j["gates_in_order"] = r.gates_in_order;
  j["gates_total"] = r.gates_total;
  j["laps_done"] = r.laps_done;
  j["sim_time_s"] = r.sim_time_s;
  j["race_time_s"] = r.race_time_s;
  j["events"] = r.events;
  j["windows"] = r.windows;
  j["windows_run"] = r.windows_run;
  j["windows_skipped"] = r.windows_skipped;
  j["windows_with_target"] = r.windows_with_target;
  j["planner_gates_passed"] = r.planner_gates_passed;
  j["planner_rejected_boxes"] = r.planner.rejected_boxes;
  j["planner_acquisitions"] = r.planner.acquisitions;
  j["planner_drops"] = r.planner.drops;
  j["planner_map_passages"] = r.planner.map_passages;
  j["planner_map_rejected_boxes"] = r.planner.map_rejected_boxes;
  j["planner_detour_windows"] = r.planner.detour_windows;
  j["controller_rejected_targets"] = r.control.rejected_targets;
  j["px4_denied_commands"] = r.px4.denied_commands;
  j["px4_offboard_losses"] = r.px4.offboard_losses;
  nlohmann::json crossings = nlohmann::json::array();
  for (const auto& c : r.crossings) {
    crossings.push_back({{"gate", c.gate}, {"t_s", c.t_s}, {"in_order", c.in_order},
                         {"forward", c.forward}, {"offset_u_m", c.offset_u}, {"offset_v_m", c.offset_v}});
  }
  j["crossings"] = crossings;
  nlohmann::json decisions = nlohmann::json::array();
  for (const auto& d : r.decisions) {
    nlohmann::json row = {{"t_s", d.t_s}, {"window_s", d.window_s},
                          {"state", std::string(planner::state_name(d.state))}, {"detections", d.detections}};
    if (d.target) row["target"] = {d.target->cx, d.target->cy, d.target->w, d.target->h, d.target->score};
    decisions.push_back(row);
  }
  j["decisions"] = decisions;
  return j;
}

}  // namespace evrace::tools
