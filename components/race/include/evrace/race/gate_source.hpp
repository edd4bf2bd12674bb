#pragma once
// Where a race's gate boxes come from, per event window:
//   - NetworkGates: the detector (detector::WindowInference, the one inference path) on the
//     window's events, boxes in sensor pixels above the live confidence threshold;
//   - OracleGates: the simulator's truth at the window's middle (events::window_truth), score 1:
//     a perfect detector, so that a race tells perception from control.
// A detector's rate and latency in sim time come from DetectorTiming (lockstep runs do the real
// computation but do not depend on how long it took, so that a run is reproducible).

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "evrace/detector/detector_config.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/detector/window_assembler.hpp"
#include "evrace/detector/window_inference.hpp"
#include "evrace/events/boxes.hpp"
#include "evrace/planner/race_planner.hpp"

namespace evrace::race {

class GateSource {
 public:
  virtual ~GateSource() = default;
  virtual std::vector<planner::GateBox> detect(const detector::WindowJob& window) = 0;
  // The simulator's truth boxes as they are produced (sensor pixels, label ticks in order).
  virtual void add_truth(std::span<const events::Box> /*boxes*/) {}
  virtual std::string name() const = 0;
};

class NetworkGates : public GateSource {
 public:
  // model must outlive this object; config resolved against the model (resolve_config).
  NetworkGates(detector::DetectorModel& model, const detector::DetectorConfig& config);
  std::vector<planner::GateBox> detect(const detector::WindowJob& window) override;
  std::string name() const override { return "detector"; }

 private:
  detector::WindowInference inference_;
};

class OracleGates : public GateSource {
 public:
  std::vector<planner::GateBox> detect(const detector::WindowJob& window) override;
  void add_truth(std::span<const events::Box> boxes) override;
  std::string name() const override { return "oracle"; }

 private:
  std::vector<events::Box> truth_;  // the last second of ticks, in time order
};

// The detector on its own core: one window at a time, each taking latency_s of sim time; a
// window that completes while it is busy waits in a one-slot queue where a newer window
// replaces it (the live node's latest-window queue), so a slow detector skips windows.
struct DetectorTiming {
  double latency_s = 0.010;  // [s] per window (bench detector: ~9.6 ms on one core)
};

class TimedDetector {
 public:
  TimedDetector(GateSource& source, const DetectorTiming& timing);

  struct Result {
    int64_t window_last_ns = 0;  // the window's last event (the decision's stamp)
    int64_t delivered_ns = 0;    // when the boxes are out (sim time)
    std::vector<planner::GateBox> boxes;
  };
  void window_completed(detector::WindowJob job);
  // Runs what the detector would have finished by now_ns; returns those results in order.
  std::vector<Result> advance(int64_t now_ns);

  uint64_t windows_run() const { return run_; }
  uint64_t windows_skipped() const { return skipped_; }

 private:
  GateSource& source_;
  int64_t latency_ns_;
  int64_t busy_until_ns_ = INT64_MIN;
  std::optional<detector::WindowJob> waiting_;
  std::optional<Result> running_;
  std::optional<detector::WindowJob> running_job_;  // detected when running_ is delivered
  uint64_t run_ = 0, skipped_ = 0;
};

}  // namespace evrace::race
