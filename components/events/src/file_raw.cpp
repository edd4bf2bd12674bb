// Prophesee .raw (read): "% " header lines, then the camera's EVT 2.0 or EVT 3.0 word stream.
#include <fmt/core.h>

#include "evrace/events/codec.hpp"
#include "file_input.hpp"

namespace evrace::events::detail {

namespace {

enum class RawEncoding { Unknown, Evt2, Evt3 };

struct RawHeaderFacts {
  RawEncoding encoding = RawEncoding::Unknown;
  std::string encoding_text;  // what the header said, for error messages
  Resolution resolution;
};

uint32_t parse_pixels(const std::string& file, const std::string& line, const std::string& text) {
  size_t used = 0;
  unsigned long value = 0;
  try {
    value = std::stoul(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || value == 0 || value > 2048) {
    throw FormatError(fmt::format("{}: header line '% {}': bad pixel count '{}' (expected 1..2048)",
                                  file, line, text));
  }
  return static_cast<uint32_t>(value);
}

// Sensor generations whose pixel array is fixed, for older files that carry no geometry line.
Resolution resolution_from_plugin(const std::string& plugin) {
  if (plugin.find("gen4") != std::string::npos || plugin.find("imx636") != std::string::npos) {
    return {1280, 720};
  }
  if (plugin.find("gen3") != std::string::npos) return {640, 480};
  return {};
}

RawHeaderFacts parse_raw_header(const std::string& file, const std::vector<std::string>& header) {
  RawHeaderFacts facts;
  Resolution from_plugin;
  std::string value;
  for (const auto& line : header) {
    if (header_value(line, "evt", value)) {
      facts.encoding_text = "evt " + value;
      if (value == "2.0") facts.encoding = RawEncoding::Evt2;
      else if (value == "3.0") facts.encoding = RawEncoding::Evt3;
      else facts.encoding = RawEncoding::Unknown;
    } else if (header_value(line, "format", value)) {
      // "format EVT3;height=720;width=1280"
      const std::string name = value.substr(0, value.find(';'));
      facts.encoding_text = "format " + name;
      if (name == "EVT2") facts.encoding = RawEncoding::Evt2;
      else if (name == "EVT3") facts.encoding = RawEncoding::Evt3;
      else facts.encoding = RawEncoding::Unknown;
      size_t pos = value.find(';');
      while (pos != std::string::npos) {
        const size_t next = value.find(';', pos + 1);
        const std::string item = value.substr(pos + 1, next == std::string::npos ? std::string::npos : next - pos - 1);
        if (item.rfind("width=", 0) == 0) facts.resolution.width = parse_pixels(file, line, item.substr(6));
        if (item.rfind("height=", 0) == 0) facts.resolution.height = parse_pixels(file, line, item.substr(7));
        pos = next;
      }
    } else if (header_value(line, "geometry", value)) {
      const size_t x = value.find('x');
      if (x == std::string::npos) {
        throw FormatError(fmt::format("{}: header line '% {}': expected WIDTHxHEIGHT", file, line));
      }
      facts.resolution.width = parse_pixels(file, line, value.substr(0, x));
      facts.resolution.height = parse_pixels(file, line, value.substr(x + 1));
    } else if (header_value(line, "plugin_name", value)) {
      from_plugin = resolution_from_plugin(value);
    }
  }
  if (!facts.resolution.known()) facts.resolution = from_plugin.known() ? from_plugin : Resolution{};
  if (facts.encoding == RawEncoding::Unknown) {
    throw FormatError(fmt::format("{}: .raw header {} (supported: 'evt 2.0', 'evt 3.0', 'format EVT2', 'format EVT3')",
                                  file, facts.encoding_text.empty() ? std::string("has no '% evt' or '% format' line")
                                                                    : "declares unsupported encoding '" + facts.encoding_text + "'"));
  }
  return facts;
}

uint32_t load_u32(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}

class RawReaderBase : public EventReader {
 public:
  explicit RawReaderBase(const std::filesystem::path& path) : in_(path), filter_(stats_) {
    info_.file_bytes = in_.file_bytes();
    info_.header = read_percent_header(in_);
    info_.data_offset = in_.offset();
    facts_ = parse_raw_header(in_.name(), info_.header);
    info_.format = facts_.encoding == RawEncoding::Evt2 ? FileFormat::RawEvt2 : FileFormat::RawEvt3;
    info_.resolution = facts_.resolution;
    filter_.set_resolution(info_.resolution);
  }
  const RecordingInfo& info() const override { return info_; }
  const ReadStats& stats() const override { return stats_; }
  uint64_t bytes_read() const override { return in_.offset(); }

 protected:
  BlockInput in_;
  RecordingInfo info_;
  ReadStats stats_;
  EventFilter filter_;
  RawHeaderFacts facts_;
};

// EVT 2.0: 32-bit words, type in bits 28-31. CD words (0 OFF, 1 ON) carry the low 6 timestamp
// bits (22-27), x (11-21) and y (0-10); TIME_HIGH (8) carries timestamp bits 6-33.
class Evt2Reader final : public RawReaderBase {
 public:
  using RawReaderBase::RawReaderBase;

  bool read(std::vector<Event>& out, size_t max_events) override {
    out.clear();
    if (max_events == 0) return false;
    while (out.size() < max_events) {
      if (in_.size() < 4 && !in_.refill()) {
        // A camera stream cut mid-word (recording stopped): count it, do not fail.
        if (in_.size() != 0) {
          ++stats_.bad_records;
          in_.consume(in_.size());
        }
        break;
      }
      const size_t words = in_.size() / 4;
      const uint8_t* p = in_.data();
      size_t used = 0;
      while (used < words && out.size() < max_events) {
        const uint32_t w = load_u32(p + 4 * used);
        ++used;
        const uint32_t type = w >> 28;
        if (type == 0x0 || type == 0x1) {
          if (!have_time_high_) {
            ++stats_.bad_records;  // no time base yet: the event time is unknown
            continue;
          }
          Event e;
          e.t_ns = static_cast<int64_t>(time_high_ | ((w >> 22) & 0x3F)) * 1000;
          e.x = static_cast<uint16_t>((w >> 11) & 0x7FF);
          e.y = static_cast<uint16_t>(w & 0x7FF);
          e.p = static_cast<uint8_t>(type);
          if (filter_.accept(e)) out.push_back(e);
        } else if (type == 0x8) {
          time_high_ = uint64_t{w & 0x0FFFFFFF} << 6;
          have_time_high_ = true;
        } else if (type == 0xA) {
          ++stats_.triggers;
        } else if (type == 0xE || type == 0xF) {
          // OTHERS / CONTINUED: monitoring data, no events.
        } else {
          ++stats_.bad_records;
        }
      }
      in_.consume(used * 4);
    }
    return !out.empty();
  }

 private:
  uint64_t time_high_ = 0;
  bool have_time_high_ = false;
};

// EVT 3.0: decoded by the stateful packet decoder of codec.hpp, fed with chunks of whole words.
class Evt3Reader final : public RawReaderBase {
 public:
  explicit Evt3Reader(const std::filesystem::path& path)
      : RawReaderBase(path), decoder_(make_decoder(Encoding::Evt3, Resolution{})) {}

  bool read(std::vector<Event>& out, size_t max_events) override {
    out.clear();
    if (max_events == 0) return false;
    while (out.size() < max_events) {
      if (next_ == pending_.size()) {
        pending_.clear();
        next_ = 0;
        if (!decode_chunk()) break;
        continue;
      }
      const Event& e = pending_[next_++];
      if (filter_.accept(e)) out.push_back(e);
    }
    return !out.empty();
  }

 private:
  // Small chunks bound the pending buffer: one 16-bit vector word can expand to 12 events.
  static constexpr size_t kChunkBytes = 64 * 1024;

  bool decode_chunk() {
    if (in_.size() < 2 && !in_.refill()) {
      if (in_.size() != 0) {
        ++stats_.bad_records;  // half a word at the end of the file
        in_.consume(in_.size());
      }
      return false;
    }
    const size_t bytes = std::min(kChunkBytes, in_.size() & ~size_t{1});
    const DecodeStats ds = decoder_->decode(std::span<const uint8_t>(in_.data(), bytes), 0, pending_);
    in_.consume(bytes);
    stats_.out_of_range += ds.out_of_range;
    stats_.time_backwards += ds.time_backwards;
    stats_.bad_records += ds.bad_words + ds.no_time + ds.invalid;  // no_time: before the first TIME_HIGH
    stats_.triggers += ds.triggers;
    return true;
  }

  std::unique_ptr<PacketDecoder> decoder_;
  std::vector<Event> pending_;
  size_t next_ = 0;
};

}  // namespace

std::unique_ptr<EventReader> open_raw_reader(const std::filesystem::path& path) {
  // Parse the header once to pick the decoder; the chosen reader re-reads it (a few hundred bytes).
  BlockInput probe(path, 64 * 1024);
  const auto header = read_percent_header(probe);
  const RawHeaderFacts facts = parse_raw_header(probe.name(), header);
  if (facts.encoding == RawEncoding::Evt2) return std::make_unique<Evt2Reader>(path);
  return std::make_unique<Evt3Reader>(path);
}

}  // namespace evrace::events::detail
