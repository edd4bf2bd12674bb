// RPG text events (Event Camera Dataset / rpg_e2vid): one event per line "t x y p", t in seconds,
// p 0/1. Optional first line "width height" (rpg_e2vid); lines starting with '#' are comments.
#include <charconv>
#include <cmath>
#include <cstring>

#include <fmt/core.h>

#include "file_input.hpp"

namespace evrace::events::detail {

namespace {

constexpr size_t kMaxLine = 4096;
constexpr int64_t kNanosPerSecond = 1'000'000'000;

bool is_space(char c) { return c == ' ' || c == '\t' || c == ','; }

// Splits a line into at most 5 fields (one more than needed, to detect extra fields).
size_t split_fields(std::string_view line, std::string_view* fields) {
  size_t n = 0;
  size_t i = 0;
  while (i < line.size() && n < 5) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i == line.size()) break;
    const size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    fields[n++] = line.substr(start, i - start);
  }
  return n;
}

template <typename T>
bool parse_int(std::string_view s, T& value) {
  const auto* end = s.data() + s.size();
  const auto result = std::from_chars(s.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

// Seconds as decimal text to integer nanoseconds without going through binary floating point,
// so that "0.000001" is exactly 1000 ns. Scientific notation falls back to double.
bool parse_seconds(std::string_view s, int64_t& t_ns) {
  if (s.empty() || s[0] == '-') return false;
  if (s.find_first_of("eE") != std::string_view::npos) {
    double v = 0;
    const auto result = std::from_chars(s.data(), s.data() + s.size(), v);
    if (result.ec != std::errc() || result.ptr != s.data() + s.size() || !(v >= 0) || v > 9.2e9) return false;
    t_ns = std::llround(v * 1e9);
    return true;
  }
  const size_t dot = s.find('.');
  const std::string_view whole = s.substr(0, dot);
  int64_t seconds = 0;
  if (!whole.empty() && (!parse_int(whole, seconds) || seconds > 9'000'000'000)) return false;
  int64_t frac_ns = 0;
  if (dot != std::string_view::npos) {
    const std::string_view frac = s.substr(dot + 1);
    if (whole.empty() && frac.empty()) return false;
    int64_t scale = kNanosPerSecond / 10;
    for (size_t i = 0; i < frac.size(); ++i) {
      const char c = frac[i];
      if (c < '0' || c > '9') return false;
      if (i < 9) {
        frac_ns += (c - '0') * scale;
        scale /= 10;
      } else if (i == 9 && c >= '5') {
        frac_ns += 1;  // round to the nearest nanosecond
      }
    }
  } else if (whole.empty()) {
    return false;
  }
  t_ns = seconds * kNanosPerSecond + frac_ns;
  return true;
}

class TextReader final : public EventReader {
 public:
  explicit TextReader(const std::filesystem::path& path) : in_(path), filter_(stats_) {
    info_.format = FileFormat::Text;
    info_.file_bytes = in_.file_bytes();
    read_resolution_line();
    info_.data_offset = in_.offset();
    filter_.set_resolution(info_.resolution);
  }

  const RecordingInfo& info() const override { return info_; }
  const ReadStats& stats() const override { return stats_; }
  uint64_t bytes_read() const override { return in_.offset(); }

  bool read(std::vector<Event>& out, size_t max_events) override {
    out.clear();
    std::string_view line;
    while (out.size() < max_events && next_line(line)) {
      if (skip_line(line)) continue;
      Event e;
      parse_event(line, e);
      if (filter_.accept(e)) out.push_back(e);
    }
    return !out.empty();
  }

 private:
  static bool skip_line(std::string_view line) {
    size_t i = 0;
    while (i < line.size() && is_space(line[i])) ++i;
    return i == line.size() || line[i] == '#';
  }

  // The next line without its terminator; false at end of file. Counts lines for messages.
  bool next_line(std::string_view& line) {
    if (consume_pending_ > 0) {
      in_.consume(consume_pending_);
      consume_pending_ = 0;
    }
    for (;;) {
      const auto* start = reinterpret_cast<const char*>(in_.data());
      const auto* nl = static_cast<const char*>(std::memchr(start, '\n', in_.size()));
      if (nl) {
        size_t length = static_cast<size_t>(nl - start);
        consume_pending_ = length + 1;
        if (length > 0 && start[length - 1] == '\r') --length;
        line = std::string_view(start, length);
        ++line_number_;
        line_offset_ = in_.offset();
        check_length(line.size());
        return true;
      }
      check_length(in_.size());
      if (!in_.refill()) {
        if (in_.size() == 0) return false;
        // Last line without a newline.
        consume_pending_ = in_.size();
        line = std::string_view(reinterpret_cast<const char*>(in_.data()), in_.size());
        ++line_number_;
        line_offset_ = in_.offset();
        return true;
      }
    }
  }

  void check_length(size_t length) const {
    if (length > kMaxLine) {
      throw FormatError(fmt::format("{}:{}: line longer than {} bytes (not a text event file?)",
                                    in_.name(), line_number_ + 1, kMaxLine));
    }
  }

  [[noreturn]] void fail(std::string_view line, std::string_view why) const {
    std::string shown(line.substr(0, 80));
    for (char& c : shown) {
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    }
    throw FormatError(fmt::format("{}:{}: {}: '{}'", in_.name(), line_number_, why, shown));
  }

  void parse_event(std::string_view line, Event& e) const {
    std::string_view f[5];
    const size_t n = split_fields(line, f);
    if (n != 4) fail(line, fmt::format("expected 4 fields 't x y p', found {}", n));
    if (!parse_seconds(f[0], e.t_ns)) fail(line, "bad time (expected seconds >= 0)");
    if (!parse_int(f[1], e.x)) fail(line, "bad x (expected an integer 0..65535)");
    if (!parse_int(f[2], e.y)) fail(line, "bad y (expected an integer 0..65535)");
    int polarity = 0;
    if (!parse_int(f[3], polarity) || polarity < -1 || polarity > 1) {
      fail(line, "bad polarity (expected 0 or 1)");
    }
    e.p = polarity == 1 ? 1 : 0;  // -1 (some tools) means OFF like 0
  }

  void read_resolution_line() {
    std::string_view line;
    while (next_line(line)) {
      if (skip_line(line)) continue;
      std::string_view f[5];
      uint32_t width = 0;
      uint32_t height = 0;
      if (split_fields(line, f) == 2 && parse_int(f[0], width) && parse_int(f[1], height)) {
        if (width == 0 || height == 0 || width > 65536 || height > 65536) {
          fail(line, "bad resolution line (expected 'width height')");
        }
        info_.resolution = {width, height};
        info_.header.push_back(std::string(line));
      } else {
        // An event line: hand it back to read() by not consuming it.
        consume_pending_ = 0;
        --line_number_;
      }
      return;
    }
  }

  BlockInput in_;
  RecordingInfo info_;
  ReadStats stats_;
  EventFilter filter_;
  size_t consume_pending_ = 0;
  uint64_t line_number_ = 0;
  uint64_t line_offset_ = 0;
};

class TextWriter final : public EventWriter {
 public:
  TextWriter(const std::filesystem::path& path, Resolution resolution)
      : out_(path), check_(out_.name(), resolution) {}

  ~TextWriter() override {
    try {
      close();
    } catch (const std::exception&) {
      // A destructor must not throw; callers that care call close() themselves.
    }
  }

  void write(std::span<const Event> events) override {
    if (out_.closed()) throw FormatError(fmt::format("{}: write after close", out_.name()));
    // Longest line: 11-digit seconds '.' 9 digits, two 5-digit coordinates, polarity, separators.
    constexpr size_t kMaxLineBytes = 40;
    constexpr size_t kSlice = 16 * 1024;
    for (size_t begin = 0; begin < events.size(); begin += kSlice) {
      const auto slice = events.subspan(begin, std::min(kSlice, events.size() - begin));
      char* const start = reinterpret_cast<char*>(out_.grow(slice.size() * kMaxLineBytes));
      char* p = start;
      for (const Event& e : slice) {
        if (const auto problem = check(e); !problem.empty()) {
          out_.drop_tail(slice.size() * kMaxLineBytes - static_cast<size_t>(p - start));
          throw FormatError(problem);
        }
        // Nine decimals: nanosecond exact, so a text round trip loses nothing.
        p = std::to_chars(p, p + 20, e.t_ns / kNanosPerSecond).ptr;
        *p++ = '.';
        int64_t frac = e.t_ns % kNanosPerSecond;
        for (int d = 8; d >= 0; --d) {
          p[d] = static_cast<char>('0' + frac % 10);
          frac /= 10;
        }
        p += 9;
        *p++ = ' ';
        p = std::to_chars(p, p + 5, e.x).ptr;
        *p++ = ' ';
        p = std::to_chars(p, p + 5, e.y).ptr;
        *p++ = ' ';
        *p++ = static_cast<char>('0' + e.p);
        *p++ = '\n';
        check_.accepted(e);
      }
      out_.drop_tail(slice.size() * kMaxLineBytes - static_cast<size_t>(p - start));
      out_.flush_if_full();
    }
  }

  void close() override { out_.close(); }

 private:
  // Empty when the event can be written, else the error message.
  std::string check(const Event& e) const {
    if (e.t_ns < 0) {
      return fmt::format("{}: event #{}: negative time {} ns", out_.name(), check_.written(), e.t_ns);
    }
    return check_.problem(e);
  }

  BlockOutput out_;
  WriteCheck check_;
};

}  // namespace

std::unique_ptr<EventReader> open_text_reader(const std::filesystem::path& path) {
  return std::make_unique<TextReader>(path);
}

std::unique_ptr<EventWriter> open_text_writer(const std::filesystem::path& path, Resolution resolution) {
  return std::make_unique<TextWriter>(path, resolution);
}

}  // namespace evrace::events::detail
