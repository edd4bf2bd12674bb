// Format detection for recordings: header first (it cannot lie about being binary), then extension.
#include <algorithm>
#include <cctype>

#include <fmt/core.h>

#include "file_input.hpp"

namespace evrace::events {

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Printable ASCII only, starting like a number or a comment: an RPG text file without extension.
bool looks_like_text(const uint8_t* data, size_t size) {
  if (size == 0) return false;
  const uint8_t first = data[0];
  if (!(first >= '0' && first <= '9') && first != '#' && first != ' ' && first != '.') return false;
  for (size_t i = 0; i < size; ++i) {
    const uint8_t c = data[i];
    if ((c < 0x20 || c > 0x7e) && c != '\t' && c != '\n' && c != '\r') return false;
  }
  return true;
}

std::string shown_bytes(const uint8_t* data, size_t size) {
  std::string out;
  for (size_t i = 0; i < std::min<size_t>(size, 16); ++i) out += fmt::format("{:02x} ", data[i]);
  if (!out.empty()) out.pop_back();
  return out.empty() ? "nothing (empty file)" : out;
}

}  // namespace

std::string_view format_name(FileFormat format) {
  switch (format) {
    case FileFormat::Dat: return "dat";
    case FileFormat::RawEvt2: return "raw-evt2";
    case FileFormat::RawEvt3: return "raw-evt3";
    case FileFormat::Text: return "text";
  }
  return "unknown";
}

std::unique_ptr<EventReader> open_reader(const std::filesystem::path& path) {
  detail::BlockInput probe(path, 64 * 1024);
  const std::string ext = lower_extension(path);
  probe.ensure(4096);
  if (probe.size() >= 2 && probe.data()[0] == '%') {
    const auto header = detail::read_percent_header(probe);
    std::string value;
    bool has_encoding = false;
    bool says_data_file = false;
    for (const auto& line : header) {
      if (detail::header_value(line, "evt", value) || detail::header_value(line, "format", value)) {
        has_encoding = true;
      }
      if (line.rfind("Data file containing", 0) == 0) says_data_file = true;
    }
    if (has_encoding || ext == ".raw") return detail::open_raw_reader(path);
    if (says_data_file || ext == ".dat") return detail::open_dat_reader(path);
    throw FormatError(fmt::format(
        "{}: unknown event file format: a '% ' header without an 'evt'/'format' line (.raw) or "
        "'Data file containing' line (.dat), and extension '{}'", path.string(), ext));
  }
  if (ext == ".dat") return detail::open_dat_reader(path);  // .dat without header lines
  if (ext == ".raw") {
    throw FormatError(fmt::format("{}: .raw file without a '% ' header (first bytes: {})",
                                  path.string(), shown_bytes(probe.data(), probe.size())));
  }
  if (ext == ".txt" || ext == ".csv" || looks_like_text(probe.data(), std::min<size_t>(probe.size(), 256))) {
    return detail::open_text_reader(path);
  }
  throw FormatError(fmt::format(
      "{}: unknown event file format (extension '{}', first bytes: {}); readable: Prophesee .dat, "
      ".raw (EVT 2.0/3.0), text 't x y p'", path.string(), ext, shown_bytes(probe.data(), probe.size())));
}

std::optional<FileFormat> writable_format(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".dat") return FileFormat::Dat;
  if (ext == ".txt") return FileFormat::Text;
  return std::nullopt;
}

std::unique_ptr<EventWriter> open_writer(const std::filesystem::path& path, Resolution resolution) {
  const auto format = writable_format(path);
  if (!format) {
    throw FormatError(fmt::format("{}: cannot write extension '{}': writable event formats are .dat and .txt",
                                  path.string(), lower_extension(path)));
  }
  if (*format == FileFormat::Dat) return detail::open_dat_writer(path, resolution);
  return detail::open_text_writer(path, resolution);
}

}  // namespace evrace::events
