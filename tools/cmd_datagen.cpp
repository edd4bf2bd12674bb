// evrace datagen: a simulated N-AU-DR dataset (train/val/test folders of <stem>_td.dat +
// <stem>_bbox.npy, manifest.json), recordings simulated in parallel, one per worker thread.
#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "node_cli.hpp"
#include "evrace/sim/dataset.hpp"
#include "evrace/sim/sim_params.hpp"
#include "evrace/viz/event_image.hpp"
#include "progress.hpp"

namespace evrace::tools {

namespace {

namespace fs = std::filesystem;

struct DatagenOptions {
  std::string out_dir;
  std::string preset = "sim";
  uint32_t recordings = 0;
  double hours = 0;
  double duration_s = 60;
  uint64_t seed = 1;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  bool preview = false;
  double preview_every_s = 10;
  bool video = false;
  double video_s = 10;
  int upscale = 3;
  std::string split = "0.8,0.1,0.1";
  std::string params_file;
  std::vector<std::string> overrides;
  bool force = false;
  bool progress = false;
  bool no_progress = false;
};

void parse_split(const std::string& text, sim::DatasetOptions& o) {
  double a = 0, b = 0, c = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &a, &b, &c, &tail) != 3) {
    throw std::invalid_argument(
        fmt::format("--split '{}' must be three shares train,val,test such as 0.8,0.1,0.1", text));
  }
  o.split_train = a;
  o.split_val = b;
  o.split_test = c;
}

// What datagen writes; with --force only these are replaced.
const std::vector<std::string>& owned_entries() {
  static const std::vector<std::string> names = {"train", "val", "test", "preview", "manifest.json"};
  return names;
}

void prepare_output(const fs::path& out, bool force) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw std::runtime_error(fmt::format("{}: exists and is not a folder", out.string()));
  }
  if (fs::is_directory(out, ec) && !fs::is_empty(out, ec)) {
    if (!force) {
      throw std::runtime_error(fmt::format(
          "{}: folder is not empty; pass --force to replace its train/val/test/preview folders "
          "and manifest.json",
          out.string()));
    }
    for (const std::string& name : owned_entries()) {
      fs::remove_all(out / name, ec);
      if (ec) throw std::runtime_error(fmt::format("{}: cannot remove: {}", (out / name).string(), ec.message()));
    }
  }
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create folder: {}", out.string(), ec.message()));
}

// Previews: PNGs of a chunk's event histogram with the truth boxes every preview_every_s, and
// optionally an MJPG video of the first video_s seconds of each recording (one frame per chunk).
class PreviewWriter {
 public:
  PreviewWriter(const fs::path& dir, const DatagenOptions& o) : dir_(dir), o_(o) {}

  void on_chunk(const sim::RecordingPlan& plan, std::span<const events::Event> ev,
                std::span<const events::Box> boxes, int64_t t_end_ns) {
    State& s = state(plan.index);
    const bool png = o_.preview && t_end_ns >= s.next_png_ns;
    const bool frame = o_.video && static_cast<double>(t_end_ns) * 1e-9 <= o_.video_s + 1e-9;
    if (!png && !frame) {
      if (s.video) s.video.reset();  // past video_s: close the file
      return;
    }
    const events::Resolution res{plan.config.camera.width, plan.config.camera.height};
    viz::Image img = viz::upscale(viz::event_image(ev, res), o_.upscale);
    // The last label tick of the chunk shows where the gates are at its end.
    std::vector<events::Box> last;
    if (!boxes.empty()) {
      for (const events::Box& b : boxes) {
        if (b.t_us == boxes.back().t_us) last.push_back(b);
      }
    }
    viz::draw_boxes(img, viz::labeled(last), static_cast<float>(o_.upscale));
    if (png) {
      fs::create_directories(dir_ / plan.split);
      viz::write_png(img, dir_ / plan.split /
                              fmt::format("{}_{:07}ms.png", plan.stem, t_end_ns / 1'000'000));
      s.next_png_ns += static_cast<int64_t>(std::llround(o_.preview_every_s * 1e9));
    }
    if (frame) {
      if (!s.video) {
        fs::create_directories(dir_ / plan.split);
        s.video = std::make_unique<viz::VideoWriter>(dir_ / plan.split / (plan.stem + ".avi"), 20.0,
                                                     img.width, img.height);
      }
      s.video->write(img);
    }
  }

 private:
  struct State {
    int64_t next_png_ns = 0;
    std::unique_ptr<viz::VideoWriter> video;
  };
  State& state(uint32_t index) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return states_[index];  // std::map: references stay valid; one worker per recording
  }

  fs::path dir_;
  const DatagenOptions& o_;
  std::mutex mutex_;
  std::map<uint32_t, State> states_;
};

void run_datagen(const DatagenOptions& o) {
  const auto preset = sim::parse_preset(o.preset);
  if (!preset) throw std::invalid_argument(fmt::format("--preset '{}' is not sim or real-like", o.preset));
  sim::DatasetOptions d;
  d.preset = *preset;
  d.duration_s = o.duration_s;
  d.seed = o.seed;
  d.tool_version = "evrace 0.1.0";
  parse_split(o.split, d);
  if ((o.recordings > 0) == (o.hours > 0)) {
    throw std::invalid_argument("give exactly one of --recordings N and --hours H");
  }
  if (o.hours > 0) {
    const double n = std::ceil(o.hours * 3600.0 / o.duration_s - 1e-9);
    if (n > 100000) throw std::invalid_argument(fmt::format("--hours {} needs {} recordings (at most 100000)", o.hours, n));
    d.recordings = static_cast<uint32_t>(n);
  } else {
    d.recordings = o.recordings;
  }
  const std::string params_file = params_file_or_default(o.params_file, "sim");
  if (!params_file.empty()) {
    d.base = sim::load_sim_config(params_file, o.overrides);
    d.base_origin = params_file;
  } else if (!o.overrides.empty()) {
    throw std::invalid_argument("-p overrides need a params file (--params params/sim.yaml)");
  }
  const std::vector<sim::RecordingPlan> plans = sim::plan_dataset(d);

  const fs::path out(o.out_dir);
  prepare_output(out, o.force);
  fmt::print("evrace datagen: {} recordings x {} s ({} preset, seed {}, {} jobs) -> {}\n",
             plans.size(), d.duration_s, o.preset, d.seed, o.jobs, out.string());
  std::fflush(stdout);

  const double total_s = d.duration_s * static_cast<double>(plans.size());
  std::atomic<uint64_t> done_ms{0};
  sim::DatasetRun run;
  run.jobs = o.jobs;
  run.on_progress = [&](double s) { done_ms += static_cast<uint64_t>(std::llround(s * 1e3)); };
  PreviewWriter preview(out / "preview", o);
  if (o.preview || o.video) {
    run.on_chunk = [&](const sim::RecordingPlan& p, std::span<const events::Event> ev,
                       std::span<const events::Box> b, int64_t t) { preview.on_chunk(p, ev, b, t); };
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<sim::RecordingResult> results;
  {
    // Workers only count; this thread draws the bar (total = simulated milliseconds).
    ProgressBar bar("datagen", static_cast<uint64_t>(std::llround(total_s * 1e3)), ProgressBar::Unit::Items,
                    progress_mode(o.progress, o.no_progress), stderr, "sim ms");
    std::exception_ptr error;
    std::atomic<bool> finished{false};
    std::thread worker([&] {
      try {
        results = sim::generate_recordings(plans, d.duration_s, out, run);
      } catch (...) {
        error = std::current_exception();
      }
      finished = true;
    });
    while (!finished.load()) {
      bar.update(done_ms.load());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    worker.join();
    bar.update(done_ms.load());
    bar.finish();
    if (error) std::rethrow_exception(error);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const fs::path manifest = out / "manifest.json";
  std::ofstream m(manifest, std::ios::binary);
  m << sim::dataset_manifest(d, plans, results);
  m.close();
  if (!m) throw std::runtime_error(fmt::format("{}: cannot write the manifest", manifest.string()));

  uint64_t events = 0, boxes = 0;
  std::map<std::string, int> per_split;
  for (size_t i = 0; i < results.size(); ++i) {
    events += results[i].events;
    boxes += results[i].boxes;
    ++per_split[plans[i].split];
  }
  fmt::print("evrace datagen: wrote {} recordings (train {}, val {}, test {}), {:.1f} simulated s, "
             "{:.2f} Mev, {} boxes in {:.1f} s wall ({:.2f}x real time over {} jobs); manifest {}\n",
             results.size(), per_split["train"], per_split["val"], per_split["test"], total_s,
             static_cast<double>(events) / 1e6, boxes, wall_s, total_s / wall_s, o.jobs,
             manifest.string());
}

}  // namespace

void register_datagen(CLI::App& app) {
  auto o = std::make_shared<DatagenOptions>();
  CLI::App* cmd = app.add_subcommand(
      "datagen", "Simulate an N-AU-DR dataset: train/val/test folders of _td.dat + _bbox.npy and a manifest");
  cmd->add_option("OUT_DIR", o->out_dir, "Output folder (created; must be empty unless --force)")->required();
  cmd->add_option("--preset", o->preset,
                  "sim: clean, contrast threshold varied per recording (the paper's simulated set); "
                  "real-like: DAVIS240 lens, noisier pixel, light 100/50/varied, gates moved")
      ->check(CLI::IsMember({"sim", "real-like"}));
  cmd->add_option("--recordings", o->recordings, "Number of recordings")->check(CLI::Range(1, 100000));
  cmd->add_option("--hours", o->hours, "Total simulated hours instead of --recordings (rounded up)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--duration-s", o->duration_s, "Length of each recording [s] (N-AU-DR: 60)")
      ->check(CLI::Range(0.05, 3600.0));
  cmd->add_option("--seed", o->seed, "Dataset seed; same seed, same bytes (any --jobs)");
  cmd->add_option("--jobs", o->jobs, "Worker threads, one recording each (default: all cores)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--split", o->split, "Shares of train,val,test recordings");
  cmd->add_option("--params", o->params_file,
                  "Simulator parameters (node 'sim'); default params/sim.yaml if present");
  cmd->add_option("-p,--param", o->overrides, "Override a simulator parameter: key:=value (repeatable)");
  cmd->add_flag("--preview", o->preview,
                "Write PNGs of event histograms with their boxes to OUT_DIR/preview/<split>/");
  cmd->add_option("--preview-every-s", o->preview_every_s, "Simulated seconds between preview PNGs")
      ->check(CLI::Range(0.05, 3600.0));
  cmd->add_flag("--video", o->video, "Write an MJPG .avi of each recording's start to OUT_DIR/preview/<split>/");
  cmd->add_option("--video-s", o->video_s, "Simulated seconds per video (20 frames of 50 ms per second)")
      ->check(CLI::Range(0.05, 3600.0));
  cmd->add_option("--upscale", o->upscale, "Preview enlargement factor")->check(CLI::Range(1, 16));
  cmd->add_flag("--force", o->force, "Replace train/val/test/preview and manifest.json in a non-empty OUT_DIR");
  cmd->add_flag("--progress", o->progress, "Show the progress bar even when stderr is not a terminal");
  cmd->add_flag("--no-progress", o->no_progress, "Never show the progress bar");
  cmd->callback([o] { run_datagen(*o); });
}

}  // namespace evrace::tools
