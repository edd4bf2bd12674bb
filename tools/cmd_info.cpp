// `evrace info FILE...`: what a recording holds (format, resolution, events, rate, polarity,
// time span, what the reader dropped), as text or one JSON object per line (--json).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "evrace/events/boxes.hpp"
#include "evrace/events/files.hpp"
#include "progress.hpp"

namespace evrace::tools {

namespace {

namespace ev = evrace::events;

struct InfoOptions {
  std::vector<std::string> files;
  bool verbose = false;
  bool json = false;
  bool progress = false;
  bool no_progress = false;
};

struct EventSummary {
  uint64_t events = 0;
  uint64_t on = 0;
  int64_t t_first_ns = 0;
  int64_t t_last_ns = 0;
  uint16_t x_min = UINT16_MAX, x_max = 0, y_min = UINT16_MAX, y_max = 0;
};

std::string time_text(int64_t t_ns) {
  if (t_ns % 1000 == 0) return fmt::format("{} us", t_ns / 1000);
  return fmt::format("{:.3f} us", static_cast<double>(t_ns) / 1000.0);
}

void info_boxes(const std::string& file, const InfoOptions& options) {
  const auto boxes = ev::read_boxes(file);
  uint64_t t_min = UINT64_MAX, t_max = 0;
  std::vector<uint64_t> per_class;
  for (const auto& b : boxes) {
    t_min = std::min(t_min, b.t_us);
    t_max = std::max(t_max, b.t_us);
    if (b.class_id < 1024) {
      if (per_class.size() <= b.class_id) per_class.resize(b.class_id + 1);
      ++per_class[b.class_id];
    }
  }
  if (options.json) {
    nlohmann::json j;
    j["file"] = file;
    j["format"] = "npy-boxes";
    j["boxes"] = boxes.size();
    j["t_first_us"] = boxes.empty() ? nlohmann::json() : nlohmann::json(t_min);
    j["t_last_us"] = boxes.empty() ? nlohmann::json() : nlohmann::json(t_max);
    j["per_class"] = per_class;
    fmt::print("{}\n", j.dump());
    return;
  }
  fmt::print("{}\n  format       npy-boxes\n  boxes        {}\n", file, boxes.size());
  if (!boxes.empty()) fmt::print("  t first      {} us\n  t last       {} us\n", t_min, t_max);
  for (size_t c = 0; c < per_class.size(); ++c) {
    if (per_class[c] > 0) fmt::print("  class {:<6} {}\n", c, per_class[c]);
  }
}

void info_events(const std::string& file, const InfoOptions& options) {
  auto reader = ev::open_reader(file);
  const auto& info = reader->info();
  EventSummary s;
  {
    ProgressBar bar(fmt::format("scanning {}", std::filesystem::path(file).filename().string()), info.file_bytes,
                    ProgressBar::Unit::Bytes, progress_mode(options.progress, options.no_progress));
    std::vector<ev::Event> chunk;
    while (reader->read(chunk, 1 << 16)) {
      if (chunk.empty()) continue;  // a block whose events were all dropped
      if (s.events == 0) s.t_first_ns = chunk.front().t_ns;
      s.t_last_ns = chunk.back().t_ns;
      for (const auto& e : chunk) {
        s.on += e.p;
        s.x_min = std::min(s.x_min, e.x);
        s.x_max = std::max(s.x_max, e.x);
        s.y_min = std::min(s.y_min, e.y);
        s.y_max = std::max(s.y_max, e.y);
      }
      s.events += chunk.size();
      bar.update(reader->bytes_read());
    }
    bar.update(reader->bytes_read());
  }
  const auto& stats = reader->stats();
  const uint64_t dropped = stats.out_of_range + stats.time_backwards + stats.bad_records;
  const double duration_s = static_cast<double>(s.t_last_ns - s.t_first_ns) * 1e-9;
  const double rate_mev_s = duration_s > 0 ? static_cast<double>(s.events) / duration_s * 1e-6 : 0.0;
  const double on_share = s.events > 0 ? static_cast<double>(s.on) / static_cast<double>(s.events) : 0.0;

  if (options.json) {
    nlohmann::json j;
    j["file"] = file;
    j["format"] = std::string(ev::format_name(info.format));
    j["width"] = info.resolution.width;
    j["height"] = info.resolution.height;
    j["file_bytes"] = info.file_bytes;
    j["data_offset"] = info.data_offset;
    j["events"] = s.events;
    j["on"] = s.on;
    j["off"] = s.events - s.on;
    j["on_share"] = on_share;
    j["duration_s"] = duration_s;
    j["rate_mev_s"] = rate_mev_s;
    if (s.events > 0) {
      j["t_first_ns"] = s.t_first_ns;
      j["t_last_ns"] = s.t_last_ns;
      j["x_range"] = {s.x_min, s.x_max};
      j["y_range"] = {s.y_min, s.y_max};
    } else {
      j["t_first_ns"] = nullptr;
      j["t_last_ns"] = nullptr;
      j["x_range"] = nullptr;
      j["y_range"] = nullptr;
    }
    j["dropped"] = {{"out_of_range", stats.out_of_range},
                    {"time_backwards", stats.time_backwards},
                    {"bad_records", stats.bad_records}};
    j["triggers"] = stats.triggers;
    j["header"] = info.header;
    fmt::print("{}\n", j.dump());
    return;
  }

  fmt::print("{}\n", file);
  fmt::print("  format       {}\n", ev::format_name(info.format));
  if (info.resolution.known()) {
    fmt::print("  resolution   {}x{}\n", info.resolution.width, info.resolution.height);
  } else {
    fmt::print("  resolution   unknown (not declared by the file)\n");
  }
  fmt::print("  size         {} bytes (data from offset {})\n", info.file_bytes, info.data_offset);
  fmt::print("  events       {}\n", s.events);
  if (s.events > 0) {
    fmt::print("  duration     {:.6f} s\n", duration_s);
    fmt::print("  rate         {:.4f} Mev/s\n", rate_mev_s);
    fmt::print("  polarity     ON {:.1f}% / OFF {:.1f}% ({} / {})\n", on_share * 100.0, (1.0 - on_share) * 100.0,
               s.on, s.events - s.on);
    fmt::print("  t first      {}\n", time_text(s.t_first_ns));
    fmt::print("  t last       {}\n", time_text(s.t_last_ns));
    fmt::print("  x range      {}..{}\n", s.x_min, s.x_max);
    fmt::print("  y range      {}..{}\n", s.y_min, s.y_max);
  }
  fmt::print("  dropped      {} (outside resolution {}, time backwards {}, bad records {})\n", dropped,
             stats.out_of_range, stats.time_backwards, stats.bad_records);
  if (stats.triggers > 0) fmt::print("  triggers     {}\n", stats.triggers);
  if (options.verbose) {
    fmt::print("  header       {} lines\n", info.header.size());
    const char* prefix = info.format == ev::FileFormat::Text ? "" : "% ";  // text has no "% " lines
    for (const auto& line : info.header) fmt::print("    {}{}\n", prefix, line);
  }
}

bool is_boxes_file(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".npy";
}

}  // namespace

void register_info(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand("info", "Describe event recordings (.dat, .raw EVT 2.0/3.0, text) and _bbox.npy boxes");
  cmd->add_option("files", options->files, "Recording files")->required();
  cmd->add_flag("-v,--verbose", options->verbose, "Also print the file's header lines");
  cmd->add_flag("--json", options->json, "One JSON object per file and line (machine-readable)");
  cmd->add_flag("--progress", options->progress, "Show a progress bar even when stderr is not a terminal");
  cmd->add_flag("--no-progress", options->no_progress, "Never show a progress bar");
  cmd->callback([options] {
    bool first = true;
    for (const auto& file : options->files) {
      if (!options->json && !first) fmt::print("\n");
      first = false;
      if (is_boxes_file(file)) info_boxes(file, *options);
      else info_events(file, *options);
      std::fflush(stdout);
    }
  });
}

}  // namespace evrace::tools
