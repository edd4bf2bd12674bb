#include "evrace/bag/mcap_recover.hpp"

#include <fmt/format.h>

#include <limits>
#include <map>

#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/mcap_reader.hpp"
#include "evrace/bag/mcap_writer.hpp"

namespace evrace::bag {
namespace {

Compression parse_compression(const std::string& name)
{
  if (name == "zstd") return Compression::Zstd;
  if (name == "lz4") return Compression::Lz4;
  return Compression::None;
}

}  // namespace

RecoverResult recover_mcap(const std::filesystem::path& input, const std::filesystem::path& output)
{
  if (std::filesystem::exists(output) && std::filesystem::equivalent(input, output)) {
    throw BagError(fmt::format("{}: recover output is the input file; use recover_mcap_in_place",
                               input.string()));
  }
  McapStreamReader reader(input);
  RecoverResult result;
  result.input_bytes = std::filesystem::file_size(input);

  std::unique_ptr<McapWriter> writer;
  std::map<uint16_t, uint16_t> channel_map;  // input id -> output id
  auto open_writer = [&] {
    McapWriterOptions options;
    options.compression = parse_compression(reader.first_chunk_compression().value_or(""));
    options.chunk_size_bytes = std::numeric_limits<uint64_t>::max();  // the input decides
    options.sync_chunks = false;
    options.profile = reader.header().profile;
    options.library = reader.header().library.empty() ? "evrace_bag recover"
                                                      : reader.header().library + " (recovered)";
    writer = std::make_unique<McapWriter>(output, options);
  };
  auto map_channel = [&](uint16_t id) {
    auto it = channel_map.find(id);
    if (it != channel_map.end()) {
      return it->second;
    }
    const McapChannel& c = reader.channels().at(id);
    uint16_t schema = 0;
    if (c.schema_id != 0) {
      const McapSchema& s = reader.schemas().at(c.schema_id);
      schema = writer->add_schema(s.name, s.encoding, s.data);
    }
    const uint16_t out = writer->add_channel(schema, c.topic, c.message_encoding, c.metadata);
    channel_map[id] = out;
    return out;
  };

  McapMessage m;
  size_t next_chunk_end = 0;
  try {
    while (reader.next(m)) {
      if (!writer) {
        open_writer();
      }
      writer->write(map_channel(m.channel_id), m.log_time_ns, m.publish_time_ns, m.data, m.sequence);
      ++result.messages;
      const auto& ends = reader.chunk_message_ends();
      while (next_chunk_end < ends.size() && ends[next_chunk_end] <= result.messages) {
        writer->flush_chunk();
        ++next_chunk_end;
      }
    }
    result.input_was_complete = reader.end().complete;
    result.stop_reason = reader.end().reason;
    result.input_bytes_used = reader.end().offset;
  } catch (const BagError& e) {
    result.stop_reason = e.what();
    result.input_bytes_used = reader.record_offset();
  }
  if (!writer) {
    open_writer();
  }
  for (const auto& [id, c] : reader.channels()) {
    map_channel(id);  // channels without messages are kept too
  }
  writer->close();
  result.chunks = writer->statistics().chunk_count;
  return result;
}

RecoverResult recover_mcap_in_place(const std::filesystem::path& path)
{
  std::filesystem::path tmp = path;
  tmp += ".recovering";
  RecoverResult r;
  try {
    r = recover_mcap(path, tmp);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    throw BagError(fmt::format("{}: cannot replace with the recovered copy {}: {}", path.string(),
                               tmp.string(), ec.message()));
  }
  return r;
}

}  // namespace evrace::bag
