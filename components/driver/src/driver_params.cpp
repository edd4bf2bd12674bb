#include "evrace/driver/driver_params.hpp"

#include <fmt/format.h>

#include "evrace/core/params.hpp"
#include "evrace/driver/file_source.hpp"
#include "evrace/driver/source_registry.hpp"

namespace evrace::driver {

namespace {

constexpr const char* kNodeName = "driver";

void fail(const core::ParamFile& file, const std::string& what) {
  throw core::ParamError(fmt::format("{}: {}", file.source(), what));
}

// "source = 'x' is not an available source (...)": what both the loader and make_source say.
std::string unavailable_source(const std::string& name) {
  const std::vector<std::string> registered = registered_sources();
  return fmt::format("source = '{}' is not an available event source (built in: {}; registered: {})",
                     name, fmt::join(builtin_sources(), ", "),
                     registered.empty() ? std::string("none") : fmt::format("{}", fmt::join(registered, ", ")));
}

}  // namespace

DriverParams load_driver_params(core::ParamFile& f) {
  DriverParams p;
  // Any name: registered sources are only known at run time, so it is checked below.
  f.get("source", p.source);
  f.get("file", p.file);
  f.get("bag_topic", p.bag_topic);
  f.get("mode", p.mode, {"real_time", "rate", "afap"});
  f.get("rate", p.rate, core::Range{0.001, 1000.0});
  f.get("loop", p.loop);
  f.get("period_us", p.period_us, core::Range{0, 10'000'000});
  f.get("events_per_packet", p.events_per_packet, core::Range{0, 10'000'000});
  f.get("encoding", p.encoding, {"evt3", "mono"});
  f.get("topic", p.topic);
  f.get("frame_id", p.frame_id);
  f.get("sensor_width", p.sensor_width, core::Range{0, 2048});
  f.get("sensor_height", p.sensor_height, core::Range{0, 2048});
  f.get("read_chunk_events", p.read_chunk_events, core::Range{1, 10'000'000});
  f.get("diagnostics_period_s", p.diagnostics_period_s, core::Range{0.01, 3600.0});
  f.get("synthetic.rate_eps", p.synthetic.rate_eps, core::Range{1e3, 1e8});
  f.get("synthetic.duration_s", p.synthetic.duration_s, core::Range{0.0, 1e6});
  f.get("synthetic.seed", p.synthetic.seed, core::Range{0, 4294967295.0});
  f.get("synthetic.noise_fraction", p.synthetic.noise_fraction, core::Range{0.0, 1.0});
  f.get("synthetic.width", p.synthetic.width, core::Range{32, 2048});
  f.get("synthetic.height", p.synthetic.height, core::Range{32, 2048});
  f.get("sim.duration_s", p.sim.duration_s, core::Range{0.001, 1e5});
  f.get("sim.seed", p.sim.seed, core::Range{-1, 9.2e18});
  f.finish();

  // Combinations the per-key checks cannot see.
  if ((p.period_us > 0) == (p.events_per_packet > 0)) {
    fail(f, fmt::format("exactly one of period_us ({}) and events_per_packet ({}) must be > 0",
                        p.period_us, p.events_per_packet));
  }
  if (p.period_us > 0 && p.period_us < 10) {
    fail(f, fmt::format("period_us = {} is below 10 us", p.period_us));
  }
  if (!source_available(p.source)) {
    fail(f, unavailable_source(p.source));
  }
  if (p.source == "file" && p.file.empty()) {
    fail(f, "source = file needs a recording: set file (or pass --file)");
  }
  if (!p.bag_topic.empty() && p.bag_topic.front() != '/') {
    fail(f, fmt::format("bag_topic = '{}' must be a ROS name like /event_camera/events, or \"\" "
                        "for the bag's first event topic", p.bag_topic));
  }
  if ((p.sensor_width == 0) != (p.sensor_height == 0)) {
    fail(f, fmt::format("sensor_width = {} and sensor_height = {} must both be 0 or both be set",
                        p.sensor_width, p.sensor_height));
  }
  if (p.topic.empty() || p.topic.rfind("rt/", 0) == 0) {
    fail(f, fmt::format("topic = '{}' must be a ROS name like /event_camera/events (no rt/ prefix)",
                        p.topic));
  }
  return p;
}

DriverParams load_driver_params(const std::string& path, const std::vector<std::string>& overrides) {
  core::ParamFile f =
      path.empty() ? core::ParamFile::empty(kNodeName) : core::ParamFile::load(path, kNodeName);
  f.apply_overrides(overrides);
  return load_driver_params(f);
}

DriverLoopConfig loop_config(const DriverParams& p) {
  DriverLoopConfig c;
  c.packets.period_ns = p.period_us * 1000;
  c.packets.events_per_packet = p.events_per_packet;
  c.packets.encoding = events::parse_encoding(p.encoding).value_or(events::Encoding::Evt3);
  c.mode = parse_pace_mode(p.mode).value_or(PaceMode::RealTime);
  c.rate = p.rate;
  c.loop = p.loop;
  c.read_chunk_events = p.read_chunk_events;
  return c;
}

std::unique_ptr<EventSource> make_source(const DriverParams& p) {
  if (p.source == "file") {
    return std::make_unique<FileSource>(p.file, events::Resolution{p.sensor_width, p.sensor_height});
  }
  if (p.source == "synthetic") {
    return std::make_unique<SyntheticSource>(p.synthetic);
  }
  const SourceFactory factory = find_source_factory(p.source);
  if (!factory) {
    throw core::ParamError(unavailable_source(p.source));
  }
  std::unique_ptr<EventSource> source = factory(p);
  if (!source) {
    throw core::ParamError(fmt::format("source = '{}': its factory made no source", p.source));
  }
  return source;
}

std::string yaml_quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
    }
    out += c;
  }
  out += '"';
  return out;
}

}  // namespace evrace::driver
