#include "evrace/detector/window_inference.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <stdexcept>

namespace evrace::detector {

events::PlaneMapping make_plane_mapping(events::Resolution sensor, events::PlaneMapping::Mode mode,
                                        const nn::ModelConfig& model) {
  const uint32_t rows = static_cast<uint32_t>(model.rows);
  const uint32_t cols = static_cast<uint32_t>(model.cols);
  if (!sensor.known()) {
    throw std::invalid_argument(fmt::format("detector: unknown sensor size {}x{}", sensor.width, sensor.height));
  }
  if (mode == events::PlaneMapping::Mode::Pad && (sensor.width > cols || sensor.height > rows)) {
    throw std::invalid_argument(fmt::format(
        "detector: the {}x{} (width x height) sensor does not fit the model's {}x{} input plane "
        "in plane_mode pad; use plane_mode resize or a model with a larger plane",
        sensor.width, sensor.height, cols, rows));
  }
  return events::PlaneMapping(sensor, mode, rows, cols);
}

std::vector<SensorDetection> to_sensor(const std::vector<nn::Detection>& plane,
                                       const events::PlaneMapping& mapping) {
  const float width = static_cast<float>(mapping.sensor().width);
  const float height = static_cast<float>(mapping.sensor().height);
  std::vector<SensorDetection> out;
  out.reserve(plane.size());
  for (const nn::Detection& d : plane) {
    events::PixelBox p;
    p.x = static_cast<float>(d.box.col);
    p.y = static_cast<float>(d.box.row);
    p.w = static_cast<float>(d.box.width);
    p.h = static_cast<float>(d.box.height);
    const events::PixelBox s = mapping.plane_to_sensor(p);
    const float x0 = std::clamp(s.x, 0.0f, width);
    const float y0 = std::clamp(s.y, 0.0f, height);
    const float x1 = std::clamp(s.x + s.w, 0.0f, width);
    const float y1 = std::clamp(s.y + s.h, 0.0f, height);
    if (!(x1 > x0) || !(y1 > y0)) continue;  // entirely in the padding
    out.push_back({x0, y0, x1 - x0, y1 - y0, static_cast<float>(d.score),
                   static_cast<uint32_t>(d.class_id), static_cast<float>(d.class_logit)});
  }
  return out;
}

WindowInference::WindowInference(DetectorModel& model, events::PlaneMapping::Mode mode,
                                 nn::DecodeOptions decode)
    : model_(model), mode_(mode), decode_(decode), geometry_(model.geometry()) {
  if (model.contract().from_file) check_plane_mapping(model.contract(), mode, model.source());
}

WindowResult WindowInference::run(const WindowJob& job) {
  WindowResult r;
  r.index = job.index;
  r.first_t_ns = job.first_t_ns;
  r.last_t_ns = job.last_t_ns;
  r.stamp_ns = job.stamp_ns;
  r.events = job.events.size();
  r.sensor = job.sensor;
  bool reset = job.reset_before;
  if (!mapping_ || !(mapping_->sensor() == job.sensor)) {
    check_sensor(model_.contract(), job.sensor, model_.source());
    mapping_.emplace(make_plane_mapping(job.sensor, mode_, model_.config()));
    reset = true;
  }
  if (reset) model_.reset_state();
  r.state_reset = reset;

  input_.sites.clear();
  input_.features.clear();
  input_.batch_size = 0;
  input_.skipped = 0;
  input_.rows = mapping_->plane_rows();
  input_.cols = mapping_->plane_cols();
  events::append_sparse_window(input_, job.events, *mapping_);
  r.active_sites = input_.size();
  r.skipped_events = input_.skipped;
  if (input_.sites.empty()) return r;  // nothing on the sensor: keep the state as it is

  const nn::Tensor x = nn::make_input_from<events::SparseSite>(
      static_cast<int32_t>(input_.rows), static_cast<int32_t>(input_.cols), 1, input_.sites,
      input_.features);
  r.outputs = model_.forward(x);
  r.ran = true;
  const std::vector<nn::Detection> plane =
      nn::decode(r.outputs.data(), static_cast<int64_t>(r.outputs.size()), geometry_, decode_);
  r.detections = to_sensor(plane, *mapping_);
  return r;
}

}  // namespace evrace::detector
