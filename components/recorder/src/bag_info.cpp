#include "evrace/recorder/bag_info.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <ctime>
#include <map>

#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/mcap_metadata.hpp"
#include "evrace/bag/mcap_reader.hpp"
#include "evrace/bag/mcap_recover.hpp"
#include "evrace/bag/sqlite_reader.hpp"

namespace evrace::recorder {

namespace fs = std::filesystem;

namespace {

bool has_extension(const fs::path& p, const char* ext) { return p.extension() == ext; }

void add_mcap_compression(const fs::path& file, BagInfo& info) {
  bag::McapIndexedReader reader(file);
  for (const bag::McapChunkIndex& c : reader.summary().chunk_indexes) {
    info.chunk_compression.insert(c.compression.empty() ? "none" : c.compression);
  }
}

bag::BagMetadata metadata_from_db3(const fs::path& file) {
  bag::Db3Reader db(file);
  bag::BagMetadata m;
  m.version = 5;
  m.storage_identifier = "sqlite3";
  m.relative_file_paths = {file.filename().string()};
  std::map<int64_t, uint64_t> counts;
  bag::Db3Message msg;
  uint64_t first = 0;
  uint64_t last = 0;
  while (db.next(msg)) {
    const auto t = static_cast<uint64_t>(msg.timestamp_ns);
    if (m.message_count == 0 || t < first) first = t;
    last = std::max(last, t);
    ++m.message_count;
    ++counts[msg.topic_id];
  }
  for (const bag::Db3Topic& t : db.topics()) {
    m.topics_with_message_count.push_back(
        {{t.name, t.type, t.serialization_format, t.offered_qos_profiles}, counts[t.id]});
  }
  m.starting_time_ns = first;
  m.duration_ns = m.message_count ? last - first : 0;
  m.files.push_back({m.relative_file_paths[0], first, m.duration_ns, m.message_count});
  return m;
}

std::string format_time(uint64_t ns) {
  const auto secs = static_cast<std::time_t>(ns / 1'000'000'000ULL);
  std::tm local{};
  localtime_r(&secs, &local);
  char text[64];
  std::strftime(text, sizeof text, "%b %e %Y %H:%M:%S", &local);
  return fmt::format("{}.{:09} ({}.{:09})", text, ns % 1'000'000'000ULL, ns / 1'000'000'000ULL,
                     ns % 1'000'000'000ULL);
}

std::string format_size(uint64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024 && u < 4) {
    v /= 1024;
    ++u;
  }
  return u == 0 ? fmt::format("{} B", bytes) : fmt::format("{:.1f} {}", v, units[u]);
}

}  // namespace

BagInfo read_bag_info(const fs::path& path) {
  BagInfo info;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    info.metadata = bag::read_metadata(path);
    for (const std::string& f : info.metadata.relative_file_paths) {
      const fs::path file = path / f;
      info.files.push_back(f);
      info.size_bytes += fs::file_size(file, ec);
      if (ec) throw bag::BagError(fmt::format("{}: listed in metadata.yaml but cannot be read: {}", file.string(), ec.message()));
      if (has_extension(file, ".mcap")) add_mcap_compression(file, info);
    }
    return info;
  }
  if (!fs::exists(path, ec)) throw bag::BagError(fmt::format("{}: no such bag, .mcap or .db3", path.string()));
  info.files.push_back(path.filename().string());
  info.size_bytes = fs::file_size(path, ec);
  if (has_extension(path, ".mcap")) {
    const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
    info.metadata = bag::metadata_from_mcap_files(folder, {path.filename().string()});
    add_mcap_compression(path, info);
  } else if (has_extension(path, ".db3")) {
    info.metadata = metadata_from_db3(path);
  } else {
    throw bag::BagError(fmt::format("{}: not a bag folder, .mcap or .db3", path.string()));
  }
  return info;
}

std::string format_bag_info(const BagInfo& info) {
  const bag::BagMetadata& m = info.metadata;
  std::string out;
  for (size_t i = 0; i < info.files.size(); ++i) {
    out += fmt::format("{:<19}{}\n", i == 0 ? "Files:" : "", info.files[i]);
  }
  out += fmt::format("{:<19}{}\n", "Bag size:", format_size(info.size_bytes));
  out += fmt::format("{:<19}{}\n", "Storage id:", m.storage_identifier);
  out += fmt::format("{:<19}{}.{:09}s\n", "Duration:", m.duration_ns / 1'000'000'000ULL, m.duration_ns % 1'000'000'000ULL);
  out += fmt::format("{:<19}{}\n", "Start:", format_time(m.starting_time_ns));
  out += fmt::format("{:<19}{}\n", "End:", format_time(m.starting_time_ns + m.duration_ns));
  out += fmt::format("{:<19}{}\n", "Messages:", m.message_count);
  std::string compression;
  for (const std::string& c : info.chunk_compression) compression += (compression.empty() ? "" : ", ") + c;
  if (!m.compression_format.empty()) compression += fmt::format(" (file: {} {})", m.compression_format, m.compression_mode);
  out += fmt::format("{:<19}{}\n", "Compression:", compression.empty() ? "none" : compression);
  if (m.topics_with_message_count.empty()) out += "Topic information: \n";
  for (size_t i = 0; i < m.topics_with_message_count.size(); ++i) {
    const bag::TopicInfo& t = m.topics_with_message_count[i];
    out += fmt::format("{:<19}Topic: {} | Type: {} | Count: {} | Serialization Format: {}\n",
                       i == 0 ? "Topic information:" : "", t.topic_metadata.name, t.topic_metadata.type,
                       t.message_count, t.topic_metadata.serialization_format);
  }
  return out;
}

RecoverReport recover_bag(const fs::path& path) {
  RecoverReport report;
  std::error_code ec;
  std::vector<std::string> files;
  fs::path folder;
  if (fs::is_directory(path, ec)) {
    folder = path;
    if (fs::exists(path / bag::kMetadataFileName)) {
      files = bag::read_metadata(path).relative_file_paths;
    } else {
      for (const auto& entry : fs::directory_iterator(path)) {
        if (entry.path().extension() == ".mcap") files.push_back(entry.path().filename().string());
      }
      std::sort(files.begin(), files.end());
    }
    if (files.empty()) throw bag::BagError(fmt::format("{}: no .mcap files to recover", path.string()));
  } else if (has_extension(path, ".mcap")) {
    files = {path.filename().string()};
    folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  } else {
    throw bag::BagError(fmt::format("{}: not a bag folder or .mcap file (recover handles MCAP only)", path.string()));
  }
  for (const std::string& f : files) {
    const bag::RecoverResult r = bag::recover_mcap_in_place(folder / f);
    report.messages += r.messages;
    report.lines.push_back(
        r.input_was_complete
            ? fmt::format("{}: complete, {} messages in {} chunks (re-indexed)", f, r.messages, r.chunks)
            : fmt::format("{}: kept {} messages in {} chunks ({} of {} bytes); stopped: {}", f, r.messages,
                          r.chunks, r.input_bytes_used, r.input_bytes, r.stop_reason));
  }
  if (fs::is_directory(path, ec)) {
    bag::write_metadata(folder, bag::metadata_from_mcap_files(folder, files));
    report.lines.push_back(fmt::format("{}: metadata.yaml rewritten", (folder / bag::kMetadataFileName).string()));
  }
  return report;
}

}  // namespace evrace::recorder
