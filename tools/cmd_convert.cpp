// `evrace convert IN OUT`: any readable recording to a writable one (.dat, .txt), optionally a
// time slice; _bbox.npy to _bbox.npy rewrites boxes in the N-AU-DR layout. Writes OUT through a
// temporary file so that a failed conversion never leaves a half-written OUT behind.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "evrace/events/boxes.hpp"
#include "evrace/events/files.hpp"
#include "progress.hpp"

namespace evrace::tools {

namespace {

namespace ev = evrace::events;
namespace fs = std::filesystem;

struct ConvertOptions {
  std::string input;
  std::string output;
  bool force = false;
  std::optional<int64_t> start_us;
  std::optional<int64_t> duration_us;
  std::string resolution;  // "WxH", overrides the input's
  bool progress = false;
  bool no_progress = false;
  bool quiet = false;
};

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

ev::Resolution parse_resolution(const std::string& text) {
  const size_t x = text.find('x');
  try {
    size_t used_w = 0, used_h = 0;
    const unsigned long w = std::stoul(text.substr(0, x), &used_w);
    const unsigned long h = std::stoul(text.substr(x + 1), &used_h);
    if (x != std::string::npos && used_w == x && used_h == text.size() - x - 1 && w > 0 && h > 0 &&
        w <= 65536 && h <= 65536) {
      return {static_cast<uint32_t>(w), static_cast<uint32_t>(h)};
    }
  } catch (const std::exception&) {
  }
  throw std::runtime_error(fmt::format("--resolution '{}': expected WIDTHxHEIGHT, e.g. 240x180", text));
}

// OUT's sibling with the same extension, so the writer picks the same format.
fs::path temporary_for(const fs::path& output) {
  return output.parent_path() / (output.stem().string() + ".partial" + output.extension().string());
}

// Runs write(tmp) on OUT's temporary and renames it to OUT only when write succeeded; on failure
// the temporary is removed and the error goes on.
template <typename Write>
void write_through_temporary(const fs::path& output, const Write& write) {
  const fs::path tmp = temporary_for(output);
  try {
    write(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, output);
}

void check_paths(const ConvertOptions& o) {
  const fs::path in = o.input;
  const fs::path out = o.output;
  std::error_code ec;
  if (!fs::exists(in, ec)) throw std::runtime_error(fmt::format("{}: no such file", o.input));
  if (fs::exists(out, ec)) {
    if (fs::equivalent(in, out, ec)) {
      throw std::runtime_error(fmt::format("{}: input and output are the same file", o.output));
    }
    if (!o.force) throw std::runtime_error(fmt::format("{}: exists (use --force to overwrite)", o.output));
  }
}

void convert_boxes(const ConvertOptions& o) {
  if (o.start_us || o.duration_us) {
    throw std::runtime_error("--start-us/--duration-us apply to events, not to _bbox.npy boxes");
  }
  const auto boxes = ev::read_boxes(o.input);
  write_through_temporary(o.output, [&](const fs::path& tmp) { ev::write_boxes(tmp, boxes); });
  if (!o.quiet) fmt::print("{}: {} boxes written (N-AU-DR layout)\n", o.output, boxes.size());
}

void convert_events(const ConvertOptions& o) {
  const auto format = ev::writable_format(o.output);
  if (!format) {
    throw std::runtime_error(fmt::format("{}: cannot write extension '{}': writable formats are .dat, .txt "
                                         "(and .npy for _bbox.npy input)",
                                         o.output, lower_extension(o.output)));
  }
  // Checked before any use: the ns times below must not overflow int64.
  constexpr int64_t kMaxUs = INT64_MAX / 2000;
  if (o.start_us && (*o.start_us < 0 || *o.start_us > kMaxUs)) {
    throw std::runtime_error(fmt::format("--start-us {}: must be in [0, {}]", *o.start_us, kMaxUs));
  }
  if (o.duration_us && (*o.duration_us <= 0 || *o.duration_us > kMaxUs)) {
    throw std::runtime_error(fmt::format("--duration-us {}: must be in [1, {}]", *o.duration_us, kMaxUs));
  }
  auto reader = ev::open_reader(o.input);
  const ev::Resolution resolution = o.resolution.empty() ? reader->info().resolution : parse_resolution(o.resolution);
  const int64_t start_ns = o.start_us.value_or(0) * 1000;
  const int64_t end_ns = o.duration_us ? start_ns + *o.duration_us * 1000 : INT64_MAX;

  uint64_t written = 0;
  write_through_temporary(o.output, [&](const fs::path& tmp) {
    auto writer = ev::open_writer(tmp, resolution);
    ProgressBar bar(fmt::format("converting {}", fs::path(o.input).filename().string()), reader->info().file_bytes,
                    ProgressBar::Unit::Bytes, progress_mode(o.progress, o.no_progress));
    std::vector<ev::Event> chunk;
    bool past_end = false;
    while (!past_end && reader->read(chunk, 1 << 16)) {
      // Readers deliver non-decreasing time, so the slice is one contiguous range.
      auto first = std::lower_bound(chunk.begin(), chunk.end(), start_ns,
                                    [](const ev::Event& e, int64_t t) { return e.t_ns < t; });
      auto last = std::lower_bound(first, chunk.end(), end_ns,
                                   [](const ev::Event& e, int64_t t) { return e.t_ns < t; });
      past_end = last != chunk.end();
      writer->write(std::span<const ev::Event>(chunk.data() + (first - chunk.begin()), static_cast<size_t>(last - first)));
      written += static_cast<uint64_t>(last - first);
      bar.update(reader->bytes_read());
    }
    writer->close();
    bar.update(reader->info().file_bytes);
  });
  if (!o.quiet) {
    const auto& stats = reader->stats();
    fmt::print("{}: {} events written ({} -> {}); input dropped: outside resolution {}, time backwards {}, bad records {}\n",
               o.output, written, ev::format_name(reader->info().format), ev::format_name(*format),
               stats.out_of_range, stats.time_backwards, stats.bad_records);
  }
}

}  // namespace

void register_convert(CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  auto* cmd = app.add_subcommand("convert",
                                 "Convert an event recording (.dat, .raw, text) to .dat or .txt (format from OUT's "
                                 "extension), or rewrite a _bbox.npy in the N-AU-DR layout");
  cmd->add_option("input", o->input, "Input recording")->required();
  cmd->add_option("output", o->output, "Output file (.dat, .txt; .npy for boxes)")->required();
  cmd->add_flag("-f,--force", o->force, "Overwrite OUT if it exists");
  cmd->add_option("--start-us", o->start_us, "Keep events from this time on (microseconds, file time)");
  cmd->add_option("--duration-us", o->duration_us, "Keep this many microseconds from --start-us (or time 0)");
  cmd->add_option("--resolution", o->resolution, "Sensor size WIDTHxHEIGHT for OUT (default: the input's)");
  cmd->add_flag("--progress", o->progress, "Show a progress bar even when stderr is not a terminal");
  cmd->add_flag("--no-progress", o->no_progress, "Never show a progress bar");
  cmd->add_flag("-q,--quiet", o->quiet, "No summary line");
  cmd->callback([o] {
    check_paths(*o);
    const bool boxes = lower_extension(o->input) == ".npy";
    if (boxes != (lower_extension(o->output) == ".npy")) {
      throw std::runtime_error(fmt::format("{} -> {}: boxes (.npy) convert only to boxes (.npy)", o->input, o->output));
    }
    if (boxes) convert_boxes(*o);
    else convert_events(*o);
  });
}

}  // namespace evrace::tools
