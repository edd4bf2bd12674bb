#pragma once
// The simulator as a driver source (`evrace drive --source sim`): events of a Simulator streamed
// in sensor-time order, chunk by chunk, as they are simulated (boxes are not part of the stream).
// rewind() restarts the same configuration and seed, so every pass gives the same events.
// Target evrace_sim_source (links evrace_sim, evrace_sim_params and evrace_driver).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "evrace/driver/event_source.hpp"
#include "evrace/sim/simulator.hpp"

namespace evrace::sim {

class SimSource : public driver::EventSource {
 public:
  // duration_s: simulated seconds per pass (> 0); the random path is lengthened to cover it.
  // Throws std::invalid_argument naming the parameter for a bad duration or configuration.
  SimSource(const SimConfig& config, double duration_s, std::string origin = "built-in defaults");

  events::Resolution resolution() const override;
  bool read(std::vector<events::Event>& out, size_t max_events) override;
  void rewind() override;
  std::string name() const override;

  const Simulator& simulator() const { return *sim_; }

 private:
  SimConfig config_;
  double duration_s_;
  std::string origin_;
  std::unique_ptr<Simulator> sim_;
  std::vector<events::Event> pending_;
  std::vector<events::Box> boxes_;  // discarded
  size_t pending_pos_ = 0;
};

// Registers SimSource as the driver's source "sim": file = sim params file ("" = built-in
// defaults), sim.duration_s, sim.seed (-1 = the file's seed).
void register_sim_source();

}  // namespace evrace::sim
