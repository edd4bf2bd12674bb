#include "evrace/bag/mcap_metadata.hpp"

#include <algorithm>
#include <limits>

#include "evrace/bag/mcap_reader.hpp"

namespace evrace::bag {

BagMetadata metadata_from_mcap_files(const std::filesystem::path& folder,
                                     const std::vector<std::string>& relative_files)
{
  BagMetadata m;
  m.version = 5;
  m.storage_identifier = "mcap";
  m.relative_file_paths = relative_files;
  uint64_t start = std::numeric_limits<uint64_t>::max();
  uint64_t end = 0;
  for (const std::string& rel : relative_files) {
    const McapIndexedReader reader(folder / rel);
    const McapSummary& s = reader.summary();
    const McapStatistics& st = s.statistics;
    FileInfo f;
    f.path = rel;
    f.message_count = st.message_count;
    if (st.message_count > 0) {
      f.starting_time_ns = st.message_start_time_ns;
      f.duration_ns = st.message_end_time_ns - st.message_start_time_ns;
      start = std::min(start, st.message_start_time_ns);
      end = std::max(end, st.message_end_time_ns);
    }
    m.files.push_back(f);
    m.message_count += st.message_count;
    for (const auto& [id, c] : s.channels) {
      auto it = std::find_if(m.topics_with_message_count.begin(), m.topics_with_message_count.end(),
                             [&](const TopicInfo& t) { return t.topic_metadata.name == c.topic; });
      if (it == m.topics_with_message_count.end()) {
        TopicInfo t;
        t.topic_metadata.name = c.topic;
        auto schema = s.schemas.find(c.schema_id);
        t.topic_metadata.type = schema == s.schemas.end() ? "" : schema->second.name;
        t.topic_metadata.serialization_format = c.message_encoding;
        auto q = c.metadata.find("offered_qos_profiles");
        t.topic_metadata.offered_qos_profiles = q == c.metadata.end() ? "" : q->second;
        m.topics_with_message_count.push_back(t);
        it = m.topics_with_message_count.end() - 1;
      }
      auto n = st.channel_message_counts.find(id);
      it->message_count += n == st.channel_message_counts.end() ? 0 : n->second;
    }
  }
  if (m.message_count > 0) {
    m.starting_time_ns = start;
    m.duration_ns = end - start;
  }
  return m;
}

}  // namespace evrace::bag
