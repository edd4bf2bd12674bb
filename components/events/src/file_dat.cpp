// Prophesee .dat (Event2D / EventCD, as in the Gen1 and N-AU-DR datasets): "% " header lines, one
// event-type byte and one event-size byte, then 8-byte little-endian records
//   uint32 t_us; uint32 addr = x (bits 0-13) | y (bits 14-27) | p (bits 28-31).
#include <cstring>

#include <fmt/core.h>

#include "file_input.hpp"

namespace evrace::events::detail {

namespace {

constexpr uint8_t kEventTypeEvent2d = 0;   // "Event2D" (Gen1, N-AU-DR, N-CARS)
constexpr uint8_t kEventTypeEventCd = 12;  // "EventCD" (Metavision writers): same record layout
constexpr uint8_t kRecordBytes = 8;
constexpr uint32_t kMaxCoordinate = (1u << 14) - 1;

uint32_t load_u32(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}

void store_u32(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
  p[2] = static_cast<uint8_t>(v >> 16);
  p[3] = static_cast<uint8_t>(v >> 24);
}

uint32_t parse_dimension(const std::string& file, const std::string& key, const std::string& text) {
  uint32_t value = 0;
  size_t used = 0;
  try {
    const unsigned long parsed = std::stoul(text, &used);
    if (parsed == 0 || parsed > kMaxCoordinate + 1) used = 0;
    value = static_cast<uint32_t>(parsed);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw FormatError(fmt::format("{}: header '% {} {}': expected a pixel count between 1 and {}",
                                  file, key, text, kMaxCoordinate + 1));
  }
  return value;
}

class DatReader final : public EventReader {
 public:
  explicit DatReader(const std::filesystem::path& path)
      : in_(path), filter_(stats_) {
    info_.format = FileFormat::Dat;
    info_.file_bytes = in_.file_bytes();
    info_.header = read_percent_header(in_);
    uint32_t width = 0;
    uint32_t height = 0;
    std::string value;
    for (const auto& line : info_.header) {
      if (header_value(line, "Width", value)) width = parse_dimension(in_.name(), "Width", value);
      if (header_value(line, "Height", value)) height = parse_dimension(in_.name(), "Height", value);
    }
    if ((width == 0) != (height == 0)) {
      throw FormatError(fmt::format("{}: header declares only one of Width/Height ({}x{})",
                                    in_.name(), width, height));
    }
    info_.resolution = {width, height};
    filter_.set_resolution(info_.resolution);

    if (!in_.ensure(2)) {
      throw FormatError(fmt::format("{}: file ends at offset {} before the event type and size bytes",
                                    in_.name(), in_.offset() + in_.size()));
    }
    const uint8_t type = in_.data()[0];
    const uint8_t size = in_.data()[1];
    if (type != kEventTypeEvent2d && type != kEventTypeEventCd) {
      throw FormatError(fmt::format("{}: offset {}: event type {} is not supported (expected 0 = Event2D or 12 = EventCD)",
                                    in_.name(), in_.offset(), type));
    }
    if (size != kRecordBytes) {
      throw FormatError(fmt::format("{}: offset {}: event size {} (expected 8 bytes per record)",
                                    in_.name(), in_.offset() + 1, size));
    }
    in_.consume(2);
    info_.data_offset = in_.offset();
  }

  const RecordingInfo& info() const override { return info_; }
  const ReadStats& stats() const override { return stats_; }
  uint64_t bytes_read() const override { return in_.offset(); }

  bool read(std::vector<Event>& out, size_t max_events) override {
    out.clear();
    if (max_events == 0) return false;
    out.reserve(std::min<size_t>(max_events, BlockInput::kDefaultBlockBytes / kRecordBytes));
    while (out.size() < max_events) {
      if (in_.size() < kRecordBytes && !in_.refill()) {
        if (in_.size() != 0) {
          throw FormatError(fmt::format("{}: truncated record at offset {}: {} trailing bytes (records are 8 bytes)",
                                        in_.name(), in_.offset(), in_.size()));
        }
        break;
      }
      const size_t records = std::min(in_.size() / kRecordBytes, max_events - out.size());
      const uint8_t* p = in_.data();
      for (size_t i = 0; i < records; ++i, p += kRecordBytes) {
        const uint32_t t_us = load_u32(p);
        const uint32_t addr = load_u32(p + 4);
        const uint32_t polarity = addr >> 28;
        if (polarity > 1) {
          ++stats_.bad_records;
          continue;
        }
        Event e;
        e.t_ns = int64_t{t_us} * 1000;
        e.x = static_cast<uint16_t>(addr & kMaxCoordinate);
        e.y = static_cast<uint16_t>((addr >> 14) & kMaxCoordinate);
        e.p = static_cast<uint8_t>(polarity);
        if (filter_.accept(e)) out.push_back(e);
      }
      in_.consume(records * kRecordBytes);
    }
    return !out.empty();
  }

 private:
  BlockInput in_;
  RecordingInfo info_;
  ReadStats stats_;
  EventFilter filter_;
};

class DatWriter final : public EventWriter {
 public:
  DatWriter(const std::filesystem::path& path, Resolution resolution)
      : out_(path), check_(out_.name(), resolution, kMaxCoordinate) {
    if (resolution.width > kMaxCoordinate + 1 || resolution.height > kMaxCoordinate + 1) {
      throw FormatError(fmt::format("{}: resolution {}x{} exceeds the 14-bit .dat coordinates",
                                    out_.name(), resolution.width, resolution.height));
    }
    // No "% Date" line: outputs are deterministic (same events, same bytes).
    std::string header = "% Data file containing Event2D events.\n% Version 2\n";
    if (resolution.known()) {
      header += fmt::format("% Height {}\n% Width {}\n", resolution.height, resolution.width);
    }
    out_.append(header);
    const uint8_t type_and_size[2] = {kEventTypeEvent2d, kRecordBytes};
    out_.append(type_and_size, 2);
  }

  ~DatWriter() override {
    try {
      close();
    } catch (const std::exception&) {
      // A destructor must not throw; callers that care call close() themselves.
    }
  }

  void write(std::span<const Event> events) override {
    if (out_.closed()) throw FormatError(fmt::format("{}: write after close", out_.name()));
    // Slices keep the output buffer near one block however large the span is.
    constexpr size_t kSlice = 64 * 1024;
    for (size_t begin = 0; begin < events.size(); begin += kSlice) {
      const auto slice = events.subspan(begin, std::min(kSlice, events.size() - begin));
      uint8_t* record = out_.grow(slice.size() * kRecordBytes);
      size_t done = 0;
      for (const Event& e : slice) {
        if (const auto problem = check(e); !problem.empty()) {
          out_.drop_tail((slice.size() - done) * kRecordBytes);  // keep only the valid records
          throw FormatError(problem);
        }
        ++done;
        store_u32(record, static_cast<uint32_t>(e.t_ns / 1000));  // .dat carries us: sub-us dropped
        store_u32(record + 4, uint32_t{e.x} | uint32_t{e.y} << 14 | uint32_t{e.p} << 28);
        record += kRecordBytes;
        check_.accepted(e);
      }
      out_.flush_if_full();
    }
  }

  void close() override { out_.close(); }

 private:
  // Empty when the event can be written, else the error message.
  std::string check(const Event& e) const {
    if (e.t_ns < 0 || e.t_ns / 1000 > int64_t{UINT32_MAX}) {
      return fmt::format("{}: event #{}: time {} ns does not fit the 32-bit microsecond field",
                         out_.name(), check_.written(), e.t_ns);
    }
    return check_.problem(e);
  }

  BlockOutput out_;
  WriteCheck check_;
};

}  // namespace

std::unique_ptr<EventReader> open_dat_reader(const std::filesystem::path& path) {
  return std::make_unique<DatReader>(path);
}

std::unique_ptr<EventWriter> open_dat_writer(const std::filesystem::path& path, Resolution resolution) {
  return std::make_unique<DatWriter>(path, resolution);
}

}  // namespace evrace::events::detail
