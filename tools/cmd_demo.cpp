// evrace demo: the README's main job. By default the gate detector over a simulated recording
// through the DDS stack (demo_detector.cpp); --events-only keeps the earlier transport demo, the
// embedded synthetic stream from the driver to an echo subscriber (demo_events_only.cpp).
#include <memory>

#include "commands.hpp"
#include "demo_detector.hpp"
#include "demo_events_only.hpp"

namespace evrace::tools {

namespace {

struct DemoOptions {
  bool events_only = false;
  DetectorDemoOptions detector;
  TransportDemoOptions transport;
};

}  // namespace

void register_demo(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  DetectorDemoOptions& d = options->detector;
  TransportDemoOptions& t = options->transport;
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Run the gate detector over a simulated event camera through Fast DDS and show the detections "
      "(--events-only: the transport demo, driver -> echo)");
  cmd->add_option("--duration-s", d.duration_s, "How long to stream [s]")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  cmd->add_option("--seed", d.seed, "Seed of the simulated real-like data set (recording 0 is streamed)")
      ->capture_default_str();
  cmd->add_option("--model", d.model,
                  "Model file (.evnn; default models/gate_detector.evnn via the detector's path rules)");
  cmd->add_option("--random-init", d.random_init,
                  "Use the paper network with random weights from this seed instead of a model file "
                  "(meaningless detections)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", d.threads, "Detector inference threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--threshold", d.threshold,
                  "Detector confidence threshold (default: the params file's offline_confidence_threshold, 0.3, the one evrace eval scores at; the live detector uses 0.6)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--params", d.params_file,
                  "Detector parameter file (node 'detector'); default params/detector.yaml if present");
  cmd->add_option("-p,--param", d.overrides, "Override a detector parameter: key:=value (repeatable)");
  cmd->add_option("--out-dir", d.out_dir, "Where detections.png and detections.avi go (created)")
      ->capture_default_str();
  cmd->add_flag("!--no-picture", d.picture,
                "Write no PNG/AVI and draw no terminal picture (--events-only: no terminal picture)");
  cmd->add_option("--qos-file", d.qos_file, "Fast DDS XML profiles (default params/qos/evrace_qos.xml)");
  CLI::Option* events_only = cmd->add_flag("--events-only", options->events_only,
                "The transport demo: the embedded synthetic stream, driver -> echo subscriber: rate, "
                "loss and latency (no detector)");
  cmd->add_option("--rate-eps", t.rate_eps, "--events-only: synthetic event rate [events/s] (default 1.5e6)")
      ->check(CLI::Range(1e3, 1e8))
      ->needs(events_only);
  cmd->add_option("--encoding", t.encoding, "--events-only: payload encoding (default evt3)")
      ->check(CLI::IsMember({"evt3", "mono"}))
      ->needs(events_only);
  cmd->add_flag("--reliable", t.reliable, "--events-only: the reliable profiles instead of the sensor ones")
      ->needs(events_only);
  cmd->callback([options] {
    if (options->events_only) {
      TransportDemoOptions transport = options->transport;
      transport.duration_s = options->detector.duration_s;
      transport.picture = options->detector.picture;
      transport.qos_file = options->detector.qos_file;
      run_transport_demo(transport);
    } else {
      run_detector_demo(options->detector);
    }
  });
}

}  // namespace evrace::tools
