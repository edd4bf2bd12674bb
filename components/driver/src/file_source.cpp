#include "evrace/driver/file_source.hpp"

#include <fmt/core.h>

namespace evrace::driver {

FileSource::FileSource(std::filesystem::path path, events::Resolution resolution_override)
    : path_(std::move(path)), reader_(events::open_reader(path_)) {
  const events::Resolution declared = reader_->info().resolution;
  if (declared.known()) {
    if (resolution_override.known() && !(resolution_override == declared)) {
      throw events::FormatError(fmt::format(
          "{}: file declares {}x{} but {}x{} was requested", path_.string(), declared.width,
          declared.height, resolution_override.width, resolution_override.height));
    }
    resolution_ = declared;
  } else if (resolution_override.known()) {
    resolution_ = resolution_override;
  } else {
    throw events::FormatError(fmt::format(
        "{}: the file declares no sensor resolution; set sensor_width and sensor_height", path_.string()));
  }
}

bool FileSource::read(std::vector<events::Event>& out, size_t max_events) {
  if (!reader_->read(out, max_events)) {
    return false;
  }
  // Files without a declared size (text) are checked against the configured one here, so no
  // event outside the advertised width/height is ever published.
  if (!reader_->info().resolution.known()) {
    size_t kept = 0;
    for (const events::Event& e : out) {
      if (resolution_.contains(e)) {
        out[kept++] = e;
      }
    }
    dropped_out_of_range_ += out.size() - kept;
    out.resize(kept);
  }
  return true;
}

void FileSource::rewind() {
  const events::ReadStats& s = reader_->stats();
  skipped_before_reopen_ += s.out_of_range + s.time_backwards + s.bad_records;
  reader_ = events::open_reader(path_);
}

uint64_t FileSource::skipped_events() const {
  const events::ReadStats& s = reader_->stats();
  return skipped_before_reopen_ + s.out_of_range + s.time_backwards + s.bad_records +
         dropped_out_of_range_;
}

std::string FileSource::name() const {
  return fmt::format("file {} ({}, {}x{})", path_.filename().string(),
                     events::format_name(reader_->info().format), resolution_.width,
                     resolution_.height);
}

}  // namespace evrace::driver
