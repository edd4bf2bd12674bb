#pragma once
// The simulator as a driver source (`evrace drive --source sim`): events of a Simulator streamed
// in sensor-time order, chunk by chunk, as they are simulated (boxes are not part of the stream;
// set_chunk_observer() sees them, e.g. for a demo that scores detections against the truth).
// rewind() restarts the same configuration and seed, so every pass gives the same events.
// Target evrace_sim_source (links evrace_sim, evrace_sim_params and evrace_driver).

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "evrace/core/param_table.hpp"
#include "evrace/driver/event_source.hpp"
#include "evrace/events/boxes.hpp"
#include "evrace/sim/simulator.hpp"

namespace evrace::sim {

class SimSource : public driver::EventSource {
 public:
  // After each simulated chunk: its events, the truth boxes of its label ticks (one box per
  // visible gate and tick; a tick with no gate has none) and the chunk's end time [ns]: every
  // label tick <= t_end_ns has been labelled. Times restart at 0 after rewind().
  using ChunkObserver = std::function<void(std::span<const events::Event> events,
                                           std::span<const events::Box> boxes, int64_t t_end_ns)>;

  // duration_s: simulated seconds per pass (> 0); the random path is lengthened to cover it.
  // Throws std::invalid_argument naming the parameter for a bad duration or configuration.
  SimSource(const SimConfig& config, double duration_s, std::string origin = "built-in defaults");

  events::Resolution resolution() const override;
  bool read(std::vector<events::Event>& out, size_t max_events) override;
  void rewind() override;
  std::string name() const override;

  const Simulator& simulator() const { return *sim_; }
  const SimConfig& config() const { return config_; }
  // Called on the thread that calls read() (the driver's worker), so it must be cheap and
  // thread-safe towards whoever reads what it stores. Set it before streaming starts.
  void set_chunk_observer(ChunkObserver observer) { observer_ = std::move(observer); }

 private:
  SimConfig config_;
  double duration_s_;
  std::string origin_;
  std::unique_ptr<Simulator> sim_;
  std::vector<events::Event> pending_;
  std::vector<events::Box> boxes_;  // the last chunk's, handed to observer_
  ChunkObserver observer_;
  size_t pending_pos_ = 0;
};

// The source's own keys in the driver's params file, "sim.duration_s" and "sim.seed" (registered
// as the source's params section, so the driver does not know them). The driver's `file` names
// the simulator's params file (params/sim.yaml layout; "" = the built-in defaults).
struct SimSourceParams {
  double duration_s = 60.0;  // simulated seconds per pass (loop restarts the same seed)
  long seed = -1;            // -1 = the seed of the sim params file
};
const core::ParamTable<SimSourceParams>& sim_source_param_table();

// Registers SimSource as the driver's source "sim" with its params section (the table above):
// file = sim params file ("" = built-in defaults), sim.duration_s, sim.seed (-1 = the file's seed).
void register_sim_source();

}  // namespace evrace::sim
