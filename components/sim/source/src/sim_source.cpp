#include "evrace/sim/sim_source.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <any>
#include <cmath>
#include <stdexcept>

#include "evrace/core/params.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/driver/source_registry.hpp"
#include "evrace/sim/sim_params.hpp"

namespace evrace::sim {

namespace {
// Simulated per refill: short, so that live streaming starts at once and memory stays small.
constexpr int64_t kChunkNs = 10'000'000;
}  // namespace

SimSource::SimSource(const SimConfig& config, double duration_s, std::string origin)
    : config_(config), duration_s_(duration_s), origin_(std::move(origin)) {
  if (!(duration_s > 0 && duration_s <= 1e5)) {
    throw std::invalid_argument(fmt::format("sim source: duration_s = {} is not in (0, 1e5]", duration_s));
  }
  config_.trajectory.random.duration_s = std::max(config_.trajectory.random.duration_s, duration_s);
  rewind();
}

events::Resolution SimSource::resolution() const { return sim_->resolution(); }

bool SimSource::read(std::vector<events::Event>& out, size_t max_events) {
  out.clear();
  const auto end_ns = static_cast<int64_t>(std::llround(duration_s_ * 1e9));
  // Refill until events are pending or the pass is over (a still scene may give empty chunks).
  while (pending_pos_ >= pending_.size()) {
    if (sim_->time_ns() >= end_ns) return false;
    pending_.clear();
    pending_pos_ = 0;
    boxes_.clear();
    sim_->run_until(std::min(sim_->time_ns() + kChunkNs, end_ns), pending_, boxes_);
    if (observer_) observer_(pending_, boxes_, sim_->time_ns());
  }
  const size_t n = std::min(max_events, pending_.size() - pending_pos_);
  const auto first = pending_.begin() + static_cast<std::ptrdiff_t>(pending_pos_);
  out.assign(first, first + static_cast<std::ptrdiff_t>(n));
  pending_pos_ += n;
  return true;
}

void SimSource::rewind() {
  sim_ = std::make_unique<Simulator>(config_);
  pending_.clear();
  pending_pos_ = 0;
}

std::string SimSource::name() const {
  return fmt::format("simulator ({}, seed {}, {} s per pass, {}x{})", origin_, config_.seed,
                     duration_s_, config_.camera.width, config_.camera.height);
}

const core::ParamTable<SimSourceParams>& sim_source_param_table() {
  using P = SimSourceParams;
  using core::Range;
  static const core::ParamTable<P> table = [] {
    core::ParamTable<P> t("driver");  // a section of the driver's params file
    t.add("sim.duration_s", &P::duration_s, "s", Range{0.001, 1e5},
          "simulated time per pass; loop restarts the same seed");
    t.add("sim.seed", &P::seed, "", Range{-1, 9.2e18}, "-1 = the seed of the sim params file");
    return t;
  }();
  return table;
}

void register_sim_source() {
  const auto factory = [](const driver::DriverParams& p,
                          const std::any& section) -> std::unique_ptr<driver::EventSource> {
    const auto& own = std::any_cast<const SimSourceParams&>(section);
    SimConfig config = p.file.empty() ? SimConfig{} : load_sim_config(p.file);
    if (own.seed >= 0) config.seed = static_cast<uint64_t>(own.seed);
    try {
      return std::make_unique<SimSource>(config, own.duration_s,
                                         p.file.empty() ? "built-in defaults" : p.file);
    } catch (const std::invalid_argument& e) {
      throw core::ParamError(fmt::format("source = sim: {}", e.what()));
    }
  };
  driver::register_source(
      "sim", factory,
      driver::params_section(sim_source_param_table(),
                             "the event-camera simulator streamed live (source: sim)"));
}

}  // namespace evrace::sim
