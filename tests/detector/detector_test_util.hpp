#pragma once
// Shared by the detector tests: tiny models whose output the test controls, deterministic
// event streams, EventPacket building.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "event_camera_msgs/msg/EventPacket.h"
#include "evrace/detector/detector_config.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/events/event.hpp"
#include "evrace/nn/yolo.hpp"

namespace evrace::detector::test {

// A 63 x 63 plane (grid 1 x 1: 11 outputs) with 2 channels everywhere: fast, same structure.
nn::ModelConfig tiny_config(int32_t rows = 63, int32_t cols = 63);

std::unique_ptr<DetectorModel> tiny_model(uint64_t seed = 1, int threads = 1,
                                          const std::string& architecture = "recurrent_detector",
                                          const nn::ModelConfig& config = tiny_config());

// Makes the head output constant: fc2 weight 0, bias such that predictor 0 of cell (0, 0) is the
// plane box `box` with score `score` and predictor 1 scores about 0.
void force_output(DetectorModel& model, const nn::Box& box, double score);

// Same bias, but the fc2 weights stay: the boxes depend on the input and the state around a
// valid box (a random tiny head alone decodes to empty boxes).
void bias_output(DetectorModel& model, const nn::Box& box, double score);

// n events on a width x height sensor from seed, times t0_us, t0_us + 1, ... (one per us).
std::vector<events::Event> random_events(size_t n, uint32_t width, uint32_t height, uint64_t seed,
                                         int64_t t0_us = 0);

// Detections compared exactly (same model, same input: bit-identical).
DetectorConfig test_config(size_t window_events = 1000);

// evt3 packet(s) of the events, seq and stamp given.
event_camera_msgs::msg::EventPacket make_packet(const std::vector<events::Event>& events,
                                                events::Resolution sensor, uint64_t seq,
                                                int64_t stamp_ns, const std::string& encoding = "evt3");

std::filesystem::path temp_dir(const std::string& name);

}  // namespace evrace::detector::test
