#include "evrace/sim/dataset.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "evrace/sim/random.hpp"

namespace evrace::sim {

namespace {

using nlohmann::ordered_json;

// 2025-01-01 00:00:00 UTC; synthetic dates fall within the following year.
constexpr int64_t kEpochBase = 1735689600;

uint64_t mix(uint64_t a, uint64_t b) {
  Rng r(a ^ (b * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull));
  return r.next();
}

std::string threshold_text(double t) { return fmt::format("{:.2f}", t); }

}  // namespace

std::string_view preset_name(Preset p) { return p == Preset::Sim ? "sim" : "real-like"; }

std::optional<Preset> parse_preset(std::string_view name) {
  if (name == "sim") return Preset::Sim;
  if (name == "real-like") return Preset::RealLike;
  return std::nullopt;
}

void apply_davis240_sensor(SimConfig& c, double threshold) {
  c.events.threshold_on = c.events.threshold_off = threshold;
  c.camera.hfov_deg = 60.0;
  c.camera.vfov_deg = 50.0;
  c.events.threshold_sigma = 0.05;
  c.events.leak_rate_hz = 0.2;
  c.events.shot_noise_rate_hz = 0.5;
  c.events.hot_pixel_fraction = 5e-4;
  c.events.hot_pixel_rate_hz = 100.0;
}

void validate(const DatasetOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("datagen: " + what); };
  if (o.recordings < 1 || o.recordings > 100000) {
    bad(fmt::format("recordings = {} is not in 1..100000", o.recordings));
  }
  if (!(o.duration_s >= 0.05 && o.duration_s <= 3600)) {
    bad(fmt::format("duration_s = {} is not in [0.05, 3600]", o.duration_s));
  }
  const double sum = o.split_train + o.split_val + o.split_test;
  if (o.split_train < 0 || o.split_val < 0 || o.split_test < 0 || std::fabs(sum - 1.0) > 1e-6) {
    bad(fmt::format("split = {},{},{} must be three shares >= 0 that sum to 1", o.split_train,
                    o.split_val, o.split_test));
  }
  if (!(o.threshold_min >= 0.01 && o.threshold_max <= 2 && o.threshold_min <= o.threshold_max)) {
    bad(fmt::format("threshold range [{}, {}] must lie in [0.01, 2] with min <= max",
                    o.threshold_min, o.threshold_max));
  }
  validate(o.base);
}

std::string format_date(int64_t unix_time) {
  using namespace std::chrono;
  const sys_seconds t{seconds{unix_time}};
  const sys_days day = floor<days>(t);
  const year_month_day ymd{day};
  const hh_mm_ss hms{t - day};
  return fmt::format("{:02}-{:02}-{:04}_{:02}-{:02}-{:02}", static_cast<unsigned>(ymd.day()),
                     static_cast<unsigned>(ymd.month()), static_cast<int>(ymd.year()),
                     hms.hours().count(), hms.minutes().count(), hms.seconds().count());
}

std::vector<RecordingPlan> plan_dataset(const DatasetOptions& o) {
  validate(o);
  const uint32_t n = o.recordings;
  // Split sizes by rounding the cumulative shares, so they always add up to n.
  const auto n_train = static_cast<uint32_t>(std::llround(o.split_train * n));
  const auto n_trval =
      std::min<uint32_t>(n, static_cast<uint32_t>(std::llround((o.split_train + o.split_val) * n)));
  // Recordings are assigned to splits in a seeded shuffle, so light levels (which cycle with the
  // index) spread over all splits.
  std::vector<uint32_t> order(n);
  for (uint32_t i = 0; i < n; ++i) order[i] = i;
  Rng shuffle(mix(o.seed, 0xDA7A5E7ull));
  for (uint32_t i = n; i > 1; --i) std::swap(order[i - 1], order[shuffle.below(i)]);
  std::vector<std::string> split(n);
  for (uint32_t k = 0; k < n; ++k) {
    split[order[k]] = k < n_train ? "train" : k < n_trval ? "val" : "test";
  }

  Rng dates(mix(o.seed, 0xD47Eull));
  const int64_t start = kEpochBase + static_cast<int64_t>(dates.below(365ull * 86400));
  // Recordings follow each other with a gap, as in a recording session.
  const int64_t spacing = static_cast<int64_t>(std::ceil(o.duration_s)) + 30;

  std::vector<RecordingPlan> plans(n);
  for (uint32_t i = 0; i < n; ++i) {
    RecordingPlan& p = plans[i];
    Rng r(mix(o.seed, i + 1));
    p.index = i;
    p.split = split[i];
    p.unix_time = start + static_cast<int64_t>(i) * spacing;
    SimConfig& c = p.config;
    c = o.base;
    c.seed = r.next();
    c.trajectory.kind = TrajectoryKind::Random;
    c.trajectory.random.duration_s = std::max(c.trajectory.random.duration_s, o.duration_s);
    if (o.preset == Preset::Sim) {
      // Two decimals, so that the file name carries the exact threshold.
      p.threshold = std::round(r.uniform(o.threshold_min, o.threshold_max) * 100.0) / 100.0;
      p.threshold = std::clamp(p.threshold, o.threshold_min, o.threshold_max);
      c.events.threshold_on = c.events.threshold_off = p.threshold;
      p.stem = fmt::format("{}_{}_{}", format_date(p.unix_time), p.unix_time,
                           threshold_text(p.threshold));
    } else {
      // The DAVIS240 and its lens, a noisier pixel, and the paper's light levels.
      p.threshold = std::round(r.uniform(0.2, 0.4) * 100.0) / 100.0;
      apply_davis240_sensor(c, p.threshold);
      static const char* kLights[] = {"100", "50", "varied"};
      p.light = kLights[i % 3];
      if (p.light == "100") {
        c.scene.lights.level = 1.0;
      } else if (p.light == "50") {
        c.scene.lights.level = 0.5;
      } else {
        // Slow dimming and brightening between about 25 % and 100 %.
        c.scene.lights.level = 0.625;
        c.scene.lights.flicker_depth = 0.6;
        c.scene.lights.flicker_hz = r.uniform(0.05, 0.3);
      }
      p.gates_moved = (i / 3) % 2 == 1;  // every light level with and without moved gates
      c.scene.gates_moved = p.gates_moved;
      p.stem = fmt::format("{}_{}_{}light{}", format_date(p.unix_time), p.unix_time, p.light,
                           p.gates_moved ? "_gatemoved" : "");
    }
    validate(c);
  }
  return plans;
}

std::optional<RecordingName> parse_recording_name(std::string_view name) {
  for (std::string_view suffix : {"_td.dat", "_bbox.npy"}) {
    if (name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix) {
      name.remove_suffix(suffix.size());
      break;
    }
  }
  // Fields separated by '_': date, time, unix time, then threshold or "<light>light" [gatemoved].
  std::vector<std::string> f;
  size_t pos = 0;
  while (pos <= name.size()) {
    const size_t next = std::min(name.find('_', pos), name.size());
    f.emplace_back(name.substr(pos, next - pos));
    pos = next + 1;
  }
  if (f.size() < 4 || f.size() > 5) return std::nullopt;
  RecordingName out;
  char tail = 0;
  if (std::sscanf(f[0].c_str(), "%2d-%2d-%4d%c", &out.day, &out.month, &out.year, &tail) != 3 ||
      std::sscanf(f[1].c_str(), "%2d-%2d-%2d%c", &out.hour, &out.minute, &out.second, &tail) != 3) {
    return std::nullopt;
  }
  long long unix_time = 0;
  if (std::sscanf(f[2].c_str(), "%lld%c", &unix_time, &tail) != 1) return std::nullopt;
  out.unix_time = unix_time;
  if (format_date(out.unix_time) != f[0] + "_" + f[1]) return std::nullopt;
  const std::string& kind = f[3];
  if (kind.size() > 5 && kind.substr(kind.size() - 5) == "light") {
    out.light = kind.substr(0, kind.size() - 5);
    if (out.light != "100" && out.light != "50" && out.light != "varied") return std::nullopt;
    if (f.size() == 5) {
      if (f[4] != "gatemoved") return std::nullopt;
      out.gates_moved = true;
    }
    return out;
  }
  double threshold = 0;
  if (f.size() != 4 || std::sscanf(kind.c_str(), "%lf%c", &threshold, &tail) != 1) {
    return std::nullopt;
  }
  out.threshold = threshold;
  return out;
}

std::vector<RecordingResult> generate_recordings(const std::vector<RecordingPlan>& plans,
                                                 double duration_s,
                                                 const std::filesystem::path& out_dir,
                                                 const DatasetRun& run) {
  if (run.jobs < 1 || run.jobs > 256) {
    throw std::invalid_argument(fmt::format("datagen: jobs = {} is not in 1..256", run.jobs));
  }
  for (const RecordingPlan& p : plans) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir / p.split, ec);
    if (ec) {
      throw std::runtime_error(
          fmt::format("{}: cannot create folder: {}", (out_dir / p.split).string(), ec.message()));
    }
  }
  std::vector<RecordingResult> results(plans.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  // One recording per worker at a time; every recording depends on its plan only.
  auto worker = [&] {
    while (!failed.load()) {
      const size_t i = next.fetch_add(1);
      if (i >= plans.size()) return;
      const RecordingPlan& plan = plans[i];
      try {
        const auto t0 = std::chrono::steady_clock::now();
        Simulator sim(plan.config);
        int64_t last_ns = 0;
        const RecordingSummary s = write_recording(
            sim, out_dir / plan.split / plan.stem, duration_s, 0.05,
            [&](std::span<const events::Event> ev, std::span<const events::Box> boxes, int64_t t_ns) {
              if (run.on_chunk) run.on_chunk(plan, ev, boxes, t_ns);
              if (run.on_progress) run.on_progress(static_cast<double>(t_ns - last_ns) * 1e-9);
              last_ns = t_ns;
            });
        RecordingResult& r = results[i];
        r.events_path = s.events_path;
        r.boxes_path = s.boxes_path;
        r.events = s.events;
        r.boxes = s.boxes;
        r.samples = sim.stats().samples;
        r.dropped_rate = sim.event_stats().dropped_rate;
        r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  const unsigned threads = std::min<unsigned>(run.jobs, static_cast<unsigned>(plans.size()));
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

namespace {

ordered_json config_object(const SimConfig& c) {
  const auto kind = c.trajectory.kind == TrajectoryKind::Spin       ? "spin"
                    : c.trajectory.kind == TrajectoryKind::RaceLine ? "race_line"
                                                                    : "random";
  const EventModelConfig& e = c.events;
  const RandomPathConfig& r = c.trajectory.random;
  const SceneConfig& s = c.scene;
  // Same key names as params/sim.yaml, so a recording can be re-made from its manifest entry.
  return ordered_json{
      {"seed", c.seed},
      {"camera", {{"width", c.camera.width}, {"height", c.camera.height},
                  {"hfov_deg", c.camera.hfov_deg}, {"vfov_deg", c.camera.vfov_deg},
                  {"uptilt_deg", c.camera.uptilt_deg}, {"near_m", c.camera.near_m}}},
      {"render", {{"aa_grid", c.render.aa_grid}}},
      {"events", {{"threshold_on", e.threshold_on}, {"threshold_off", e.threshold_off},
                  {"threshold_sigma", e.threshold_sigma}, {"threshold_min", e.threshold_min},
                  {"refractory_s", e.refractory_s}, {"lin_log_dn", e.lin_log_dn},
                  {"cutoff_hz", e.cutoff_hz}, {"cutoff_bright_dn", e.cutoff_bright_dn},
                  {"cutoff_min_ratio", e.cutoff_min_ratio}, {"leak_rate_hz", e.leak_rate_hz},
                  {"leak_rate_sigma", e.leak_rate_sigma}, {"shot_noise_rate_hz", e.shot_noise_rate_hz},
                  {"shot_bright_dn", e.shot_bright_dn}, {"shot_dim_gain_max", e.shot_dim_gain_max},
                  {"hot_pixel_fraction", e.hot_pixel_fraction},
                  {"hot_pixel_rate_hz", e.hot_pixel_rate_hz},
                  {"max_event_rate_eps", e.max_event_rate_eps}, {"rate_bucket_s", e.rate_bucket_s}}},
      {"labels", {{"min_box_px", c.labels.min_box_px},
                  {"min_visible_fraction", c.labels.min_visible_fraction}}},
      {"sampling", {{"change_fraction", c.sampling.change_fraction},
                    {"flow_px_per_sample", c.sampling.flow_px_per_sample},
                    {"min_rate_hz", c.sampling.min_rate_hz}, {"max_rate_hz", c.sampling.max_rate_hz},
                    {"label_rate_hz", c.sampling.label_rate_hz}}},
      {"scene", {{"room", {{"length_m", s.room.length_m}, {"width_m", s.room.width_m},
                           {"height_m", s.room.height_m}}},
                 {"lights", {{"level", s.lights.level}, {"flicker_hz", s.lights.flicker_hz},
                             {"flicker_depth", s.lights.flicker_depth}}},
                 {"white_dn", s.white_dn},
                 {"gates", {{"count", s.layout.count},
                            {"centre_height_min_m", s.layout.centre_height_min_m},
                            {"centre_height_max_m", s.layout.centre_height_max_m},
                            {"wall_margin_m", s.layout.wall_margin_m},
                            {"min_spacing_m", s.layout.min_spacing_m},
                            {"yaw_jitter_rad", s.layout.yaw_jitter_rad}}},
                 {"gates_moved", s.gates_moved}, {"move_shift_m", s.move_shift_m},
                 {"move_yaw_rad", s.move_yaw_rad}}},
      {"trajectory", {{"kind", kind},
                      {"random", {{"duration_s", r.duration_s}, {"speed_min_mps", r.speed_min_mps},
                                  {"speed_max_mps", r.speed_max_mps},
                                  {"yaw_rate_max_radps", r.yaw_rate_max_radps},
                                  {"tilt_max_rad", r.tilt_max_rad}, {"height_min_m", r.height_min_m},
                                  {"height_max_m", r.height_max_m},
                                  {"wall_margin_m", r.wall_margin_m}}},
                      {"spin_rate_radps", c.trajectory.spin_rate_radps},
                      {"spin_height_m", c.trajectory.spin_height_m},
                      {"race_speed_mps", c.trajectory.race_speed_mps}}}};
}

}  // namespace

std::string config_json(const SimConfig& config) { return config_object(config).dump(2); }

std::string dataset_manifest(const DatasetOptions& o, const std::vector<RecordingPlan>& plans,
                             const std::vector<RecordingResult>& results) {
  ordered_json m;
  m["format"] = "evrace datagen manifest 1";
  m["tool_version"] = o.tool_version;
  m["preset"] = std::string(preset_name(o.preset));
  m["seed"] = o.seed;
  m["recordings"] = o.recordings;
  m["duration_s"] = o.duration_s;
  m["split"] = {{"train", o.split_train}, {"val", o.split_val}, {"test", o.split_test}};
  m["threshold_range"] = {o.threshold_min, o.threshold_max};
  m["base_params"] = o.base_origin;
  m["layout"] = "N-AU-DR (SPEC.md section 6): <split>/<stem>_td.dat + <stem>_bbox.npy";
  ordered_json list = ordered_json::array();
  for (size_t i = 0; i < plans.size(); ++i) {
    const RecordingPlan& p = plans[i];
    ordered_json r;
    r["index"] = p.index;
    r["split"] = p.split;
    r["stem"] = p.stem;
    r["events_file"] = p.split + "/" + p.stem + "_td.dat";
    r["boxes_file"] = p.split + "/" + p.stem + "_bbox.npy";
    r["unix_time"] = p.unix_time;
    r["threshold"] = p.threshold;
    if (!p.light.empty()) r["light"] = p.light;
    r["gates_moved"] = p.gates_moved;
    if (i < results.size()) {
      r["events"] = results[i].events;
      r["boxes"] = results[i].boxes;
      r["samples"] = results[i].samples;
      r["dropped_by_rate_limit"] = results[i].dropped_rate;
    }
    r["config"] = config_object(p.config);
    list.push_back(std::move(r));
  }
  m["recording_list"] = std::move(list);
  return m.dump(2) + "\n";
}

}  // namespace evrace::sim
