#pragma once
// `evrace demo --events-only`: the transport demo (the README's main job before the detector):
// the driver publishes the embedded synthetic gate recording over Fast DDS and a second
// participant in the same process subscribes, decodes and reports rate, loss and latency once per
// second, then a summary and an ASCII picture of the last events.

#include <string>

namespace evrace::tools {

struct TransportDemoOptions {
  double duration_s = 10.0;
  double rate_eps = 0;  // 0: the params default
  std::string encoding;
  bool reliable = false;
  bool picture = true;
  std::string qos_file;
};

// Throws what the driver throws (bad parameters, source errors).
void run_transport_demo(const TransportDemoOptions& options);

}  // namespace evrace::tools
