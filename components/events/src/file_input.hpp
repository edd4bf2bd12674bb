#pragma once
// Internal helpers shared by the recording-file readers and writers (not installed, not public).

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "evrace/events/event.hpp"
#include "evrace/events/files.hpp"

namespace evrace::events::detail {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// Reads a file in fixed blocks and exposes the not-yet-consumed bytes as one contiguous range,
// so decoders can parse whole records/words/lines and leave a partial one for the next block.
// Memory stays at about one block whatever the file size.
class BlockInput {
 public:
  static constexpr size_t kDefaultBlockBytes = size_t{1} << 20;

  explicit BlockInput(const std::filesystem::path& path, size_t block_bytes = kDefaultBlockBytes);

  const std::string& name() const { return name_; }
  uint64_t file_bytes() const { return file_bytes_; }
  uint64_t offset() const { return consumed_; }  // file offset of data()[0]
  const uint8_t* data() const { return buffer_.data() + begin_; }
  size_t size() const { return end_ - begin_; }
  void consume(size_t n) {
    begin_ += n;
    consumed_ += n;
  }
  // Keeps the unconsumed tail and appends up to one block. Returns false when no byte was added
  // (end of file). Throws FormatError on a read error.
  bool refill();
  // Makes at least n bytes available if the file has them; returns whether it does.
  bool ensure(size_t n);

 private:
  std::string name_;
  FilePtr file_;
  uint64_t file_bytes_ = 0;
  uint64_t consumed_ = 0;
  size_t block_bytes_;
  std::vector<uint8_t> buffer_;
  size_t begin_ = 0;
  size_t end_ = 0;
};

// Reads the leading "% ..." ASCII header lines (Prophesee .dat and .raw), returns them without
// the "% " prefix and consumes them. Stops before the first byte that is not '%', or after a
// "% end" line (newer .raw files), so binary data that happens to start with '%' is not eaten.
std::vector<std::string> read_percent_header(BlockInput& in);

// Value of a "key value" / "key=value" header entry, if the line starts with key.
bool header_value(const std::string& line, const std::string& key, std::string& value);

// Drops events outside the declared resolution and events whose time goes backwards, counting
// each in the reader's stats. The first accepted event sets the time reference.
class EventFilter {
 public:
  explicit EventFilter(ReadStats& stats) : stats_(stats) {}
  void set_resolution(Resolution resolution) { resolution_ = resolution; }
  bool accept(const Event& e) {
    if (resolution_.known() && !resolution_.contains(e)) {
      ++stats_.out_of_range;
      return false;
    }
    if (e.t_ns < last_t_ns_) {
      ++stats_.time_backwards;
      return false;
    }
    last_t_ns_ = e.t_ns;
    ++stats_.events;
    return true;
  }

 private:
  Resolution resolution_;
  ReadStats& stats_;
  int64_t last_t_ns_ = INT64_MIN;
};

// The checks every recording writer makes before an event goes out: time never goes backwards,
// polarity is 0/1, x and y fit the format (max_coordinate) and the declared resolution, if known.
// problem() is empty when the event can be written, else the message (file, event #, values);
// accepted() records a written event.
class WriteCheck {
 public:
  WriteCheck(std::string name, Resolution resolution, uint32_t max_coordinate = UINT16_MAX)
      : name_(std::move(name)), resolution_(resolution), max_coordinate_(max_coordinate) {}
  std::string problem(const Event& e) const;
  void accepted(const Event& e) {
    last_t_ns_ = e.t_ns;
    ++written_;
  }
  uint64_t written() const { return written_; }

 private:
  std::string name_;
  Resolution resolution_;
  uint32_t max_coordinate_;
  int64_t last_t_ns_ = 0;
  uint64_t written_ = 0;
};

// Buffered binary/text output with error checking; close() flushes and reports failures.
class BlockOutput {
 public:
  explicit BlockOutput(const std::filesystem::path& path);
  const std::string& name() const { return name_; }
  void append(const void* bytes, size_t n);
  void append(const std::string& text) { append(text.data(), text.size()); }
  // n writable bytes at the end of the buffer (filled by the caller, no per-byte push_back).
  uint8_t* grow(size_t n) {
    const size_t old = buffer_.size();
    buffer_.resize(old + n);
    return buffer_.data() + old;
  }
  void drop_tail(size_t n) { buffer_.resize(buffer_.size() - std::min(n, buffer_.size())); }
  void flush_if_full() {
    if (buffer_.size() >= BlockInput::kDefaultBlockBytes) flush();
  }
  void close();  // idempotent; throws FormatError when the data could not be written
  bool closed() const { return !file_; }

 private:
  void flush();
  std::string name_;
  FilePtr file_;
  std::vector<uint8_t> buffer_;
};

std::unique_ptr<EventReader> open_dat_reader(const std::filesystem::path& path);
std::unique_ptr<EventReader> open_raw_reader(const std::filesystem::path& path);
std::unique_ptr<EventReader> open_text_reader(const std::filesystem::path& path);
std::unique_ptr<EventWriter> open_dat_writer(const std::filesystem::path& path, Resolution resolution);
std::unique_ptr<EventWriter> open_text_writer(const std::filesystem::path& path, Resolution resolution);

}  // namespace evrace::events::detail
