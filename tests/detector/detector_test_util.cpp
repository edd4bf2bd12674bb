#include "detector_test_util.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <random>

#include "evrace/core/time_msg.hpp"
#include "evrace/events/codec.hpp"

namespace evrace::detector::test {

nn::ModelConfig tiny_config(int32_t rows, int32_t cols) {
  nn::ModelConfig c;
  c.rows = rows;
  c.cols = cols;
  c.channels = {2, 2, 2, 2, 2};
  c.reduce_channels = 2;
  c.hidden_features = 4;
  return c;
}

std::unique_ptr<DetectorModel> tiny_model(uint64_t seed, int threads, const std::string& architecture,
                                          const nn::ModelConfig& config) {
  auto model = random_detector_model(seed, threads, config, architecture);
  // With 2 channels and zero biases the random ReLU features and the GRU candidate are often
  // exactly zero, and then the state never changes anything. Positive offsets make the
  // recurrence observable.
  for (const nn::Parameter& p : model->model().parameters()) {
    if (p.name == "reduce.bn.beta" || p.name == "block5.bn2.beta") p.value->setConstant(0.5f);
    if (p.name == "gru.candidate.bias") p.value->setConstant(0.8f);
  }
  return model;
}

namespace {
float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }
}  // namespace

namespace {
void set_head(DetectorModel& model, const nn::Box& box, double score, bool zero_weights) {
  const nn::YoloGeometry g = model.geometry();
  ASSERT_EQ(g.grid_rows, 1);
  ASSERT_EQ(g.grid_cols, 1);
  for (const nn::Parameter& p : model.model().parameters()) {
    if (p.name == "head.fc2.weight") {
      if (zero_weights) p.value->setZero();
      else *p.value *= 0.05f;  // small input/state-dependent variation around the bias
    }
    if (p.name != "head.fc2.bias") continue;
    float* b = p.value->data();
    b[0] = static_cast<float>((box.row + box.height / 2) / g.cell_height());  // row offset
    b[1] = 0.5f;
    b[2] = static_cast<float>((box.col + box.width / 2) / g.cell_width());  // col offset
    b[3] = 0.5f;
    b[4] = static_cast<float>(std::sqrt(box.height / g.plane_rows));
    b[5] = 0.1f;
    b[6] = static_cast<float>(std::sqrt(box.width / g.plane_cols));
    b[7] = 0.1f;
    b[8] = logit(score);
    b[9] = -20.0f;
    b[10] = 0.0f;
  }
}
}  // namespace

void force_output(DetectorModel& model, const nn::Box& box, double score) {
  set_head(model, box, score, true);
}

void bias_output(DetectorModel& model, const nn::Box& box, double score) {
  set_head(model, box, score, false);
}

std::vector<events::Event> random_events(size_t n, uint32_t width, uint32_t height, uint64_t seed,
                                         int64_t t0_us) {
  std::mt19937_64 rng(seed);
  std::vector<events::Event> out(n);
  for (size_t i = 0; i < n; ++i) {
    out[i].t_ns = (t0_us + static_cast<int64_t>(i)) * 1000;
    out[i].x = static_cast<uint16_t>(rng() % width);
    out[i].y = static_cast<uint16_t>(rng() % height);
    out[i].p = static_cast<uint8_t>(rng() % 2);
  }
  return out;
}

DetectorConfig test_config(size_t window_events) {
  DetectorConfig c;
  c.window_events = window_events;
  c.confidence_threshold = 0.0;  // every predictor: the scores show the state
  c.offline_confidence_threshold = 0.0;
  c.nms_iou = 1.0;
  c.max_gap_ms = 50;
  return c;
}

event_camera_msgs::msg::EventPacket make_packet(const std::vector<events::Event>& events,
                                                events::Resolution sensor, uint64_t seq,
                                                int64_t stamp_ns, const std::string& encoding) {
  event_camera_msgs::msg::EventPacket msg;
  std::vector<uint8_t> payload;
  const auto enc = events::parse_encoding(encoding);
  uint64_t time_base = 0;
  if (enc) time_base = events::make_encoder(*enc)->encode(events, payload);
  msg.header().stamp(core::to_time_msg(stamp_ns));
  msg.header().frame_id("cam0");
  msg.width(sensor.width);
  msg.height(sensor.height);
  msg.seq(seq);
  msg.time_base(time_base);
  msg.encoding(encoding);
  msg.is_bigendian(false);
  msg.events(payload);
  return msg;
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("evrace_detector_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace evrace::detector::test
