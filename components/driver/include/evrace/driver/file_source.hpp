#pragma once
// EventSource over a recording file (.dat, .raw EVT 2.0/3.0, RPG .txt), streamed with bounded memory.

#include <cstdint>
#include <filesystem>
#include <memory>

#include "evrace/driver/event_source.hpp"
#include "evrace/events/files.hpp"

namespace evrace::driver {

class FileSource : public EventSource {
 public:
  // resolution_override is used when the file declares none (text files) and must then be given;
  // when the file declares one, a different non-zero override is an error. Throws
  // events::FormatError naming the file.
  explicit FileSource(std::filesystem::path path, events::Resolution resolution_override = {});

  events::Resolution resolution() const override { return resolution_; }
  bool read(std::vector<events::Event>& out, size_t max_events) override;
  void rewind() override;  // re-opens the file
  std::string name() const override;
  uint64_t skipped_events() const override;

  const events::RecordingInfo& info() const { return reader_->info(); }
  // What the reader skipped since the last (re)open.
  const events::ReadStats& read_stats() const { return reader_->stats(); }
  // Events of a file without declared size that fell outside the configured one (all opens).
  uint64_t dropped_out_of_range() const { return dropped_out_of_range_; }

 private:
  std::filesystem::path path_;
  events::Resolution resolution_;
  std::unique_ptr<events::EventReader> reader_;
  uint64_t dropped_out_of_range_ = 0;
  uint64_t skipped_before_reopen_ = 0;  // reader counts of earlier passes
};

}  // namespace evrace::driver
