#pragma once
// `evrace demo` (the README's main job): in one process, over Fast DDS (intra-process delivery
// off, so samples cross the shared-memory transport),
//   driver   (participant 'driver')      the event-camera simulator, recording 0 of the
//            real-like dataset preset, streamed in real time on /event_camera/events;
//   detector (participant 'detector')    the gate detector with the shipped model,
//            /event_camera/events -> /detector/detections;
//   viewer   (participant 'demo_viewer') subscribes both: a status line per second, a summary
//            with the agreement with the simulator's truth, pictures (PNG sheet, AVI video) and
//            a terminal picture of the last window.

#include <cstdint>
#include <string>
#include <vector>

namespace evrace::tools {

struct DetectorDemoOptions {
  double duration_s = 10.0;
  uint64_t seed = 1;               // dataset seed of the real-like preset
  std::string model;               // "" = the params file's (models/gate_detector.evnn)
  long long random_init = -1;      // >= 0: random weights from this seed instead of a file
  int threads = 1;
  double threshold = -1;           // < 0: the params file's offline_confidence_threshold
  std::string params_file;         // "" = params/detector.yaml if present
  std::vector<std::string> overrides;
  std::string out_dir = "evrace_demo";
  bool picture = true;
  std::string qos_file;
};

// Throws std::runtime_error with one line naming the file and what to do (model problems),
// or what the nodes throw.
void run_detector_demo(const DetectorDemoOptions& options);

}  // namespace evrace::tools
