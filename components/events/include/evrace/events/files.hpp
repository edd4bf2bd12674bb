#pragma once
// Event recording files: Prophesee .dat (read/write), Prophesee .raw EVT 2.0/3.0 (read), RPG text
// (read/write). Readers stream with bounded memory; nothing loads a whole recording.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "evrace/events/event.hpp"

namespace evrace::events {

enum class FileFormat { Dat, RawEvt2, RawEvt3, Text };

std::string_view format_name(FileFormat format);  // "dat", "raw-evt2", "raw-evt3", "text"

struct RecordingInfo {
  FileFormat format = FileFormat::Dat;
  Resolution resolution;           // {0,0} when the file does not declare it (text)
  uint64_t file_bytes = 0;
  uint64_t data_offset = 0;        // first byte after the header
  std::vector<std::string> header; // header lines without the leading "% "
};

// Counts of input the reader skipped instead of failing (reported by `evrace info`).
struct ReadStats {
  uint64_t events = 0;
  uint64_t out_of_range = 0;
  uint64_t time_backwards = 0;
  uint64_t bad_records = 0;     // undecodable records/words (bad polarity, no time base, cut word)
  uint64_t triggers = 0;        // external trigger words seen (.raw); not events
};

class EventReader {
 public:
  virtual ~EventReader() = default;
  virtual const RecordingInfo& info() const = 0;
  // Replaces out with up to max_events next events; returns false once the file is exhausted
  // (out is then empty). Throws FormatError naming file and offset on corruption that cannot be
  // skipped (e.g. a truncated record in the middle of a .dat file).
  virtual bool read(std::vector<Event>& out, size_t max_events) = 0;
  virtual const ReadStats& stats() const = 0;
  virtual uint64_t bytes_read() const = 0;  // for progress bars
};

// Detects the format from the header/extension. Throws FormatError (naming the file) otherwise.
std::unique_ptr<EventReader> open_reader(const std::filesystem::path& path);

class EventWriter {
 public:
  virtual ~EventWriter() = default;
  virtual void write(std::span<const Event> events) = 0;  // throws FormatError on bad events
  virtual void close() = 0;                                // flushes; idempotent
};

// The writable format for an output path's extension (.dat, .txt), if any.
std::optional<FileFormat> writable_format(const std::filesystem::path& path);

// Writable formats: Dat and Text. The format is taken from the extension (.dat, .txt).
// The writer validates each event (time non-decreasing and representable, x/y inside a known
// resolution, p 0/1) and throws FormatError naming the file and the event index otherwise.
std::unique_ptr<EventWriter> open_writer(const std::filesystem::path& path, Resolution resolution);

}  // namespace evrace::events
