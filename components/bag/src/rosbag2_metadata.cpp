#include "evrace/bag/rosbag2_metadata.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "evrace/bag/bag_error.hpp"

namespace evrace::bag {

std::string split_file_name(const std::string& bag_name, int index, const std::string& extension)
{
  return fmt::format("{}_{}.{}", bag_name, index, extension);
}

namespace {

void emit_ns(YAML::Emitter& out, const char* key, const char* inner, uint64_t ns)
{
  out << YAML::Key << key << YAML::Value << YAML::BeginMap << YAML::Key << inner << YAML::Value << ns
      << YAML::EndMap;
}

// Path-aware access: every error names the file and the full key.
class Reader {
 public:
  explicit Reader(const std::string& where) : where_(where) {}

  YAML::Node child(const YAML::Node& n, const std::string& path, const std::string& key) const
  {
    if (!n.IsMap()) {
      throw BagError(fmt::format("{}: {} is not a map", where_, path));
    }
    const YAML::Node c = n[key];
    if (!c) {
      throw BagError(fmt::format("{}: missing key {}{}", where_, path.empty() ? "" : path + ".", key));
    }
    return c;
  }

  template <class T>
  T value(const YAML::Node& n, const std::string& path, const std::string& key) const
  {
    const YAML::Node c = child(n, path, key);
    if (!c.IsScalar()) {
      throw BagError(fmt::format("{}: {}.{} is not a scalar", where_, path, key));
    }
    try {
      return c.as<T>();
    } catch (const YAML::Exception&) {
      throw BagError(fmt::format("{}: {}.{}: bad value \"{}\"", where_, path, key, c.Scalar()));
    }
  }

  YAML::Node list(const YAML::Node& n, const std::string& path, const std::string& key) const
  {
    const YAML::Node c = child(n, path, key);
    if (!c.IsSequence()) {
      throw BagError(fmt::format("{}: {}.{} is not a list", where_, path, key));
    }
    return c;
  }

 private:
  const std::string& where_;
};

}  // namespace

std::string metadata_to_yaml(const BagMetadata& m)
{
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "rosbag2_bagfile_information" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "version" << YAML::Value << m.version;
  out << YAML::Key << "storage_identifier" << YAML::Value << m.storage_identifier;
  out << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds"
      << YAML::Value << m.duration_ns << YAML::EndMap;
  emit_ns(out, "starting_time", "nanoseconds_since_epoch", m.starting_time_ns);
  out << YAML::Key << "message_count" << YAML::Value << m.message_count;
  out << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
  for (const TopicInfo& t : m.topics_with_message_count) {
    out << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << t.topic_metadata.name;
    out << YAML::Key << "type" << YAML::Value << t.topic_metadata.type;
    out << YAML::Key << "serialization_format" << YAML::Value << t.topic_metadata.serialization_format;
    // A double-quoted scalar, as rosbag2 writes it (the YAML text inside stays one value).
    out << YAML::Key << "offered_qos_profiles" << YAML::Value << YAML::DoubleQuoted
        << t.topic_metadata.offered_qos_profiles;
    out << YAML::EndMap;
    out << YAML::Key << "message_count" << YAML::Value << t.message_count << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "compression_format" << YAML::Value << YAML::DoubleQuoted << m.compression_format;
  out << YAML::Key << "compression_mode" << YAML::Value << YAML::DoubleQuoted << m.compression_mode;
  out << YAML::Key << "relative_file_paths" << YAML::Value << YAML::BeginSeq;
  for (const std::string& p : m.relative_file_paths) {
    out << p;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "files" << YAML::Value << YAML::BeginSeq;
  for (const FileInfo& f : m.files) {
    out << YAML::BeginMap << YAML::Key << "path" << YAML::Value << f.path;
    emit_ns(out, "starting_time", "nanoseconds_since_epoch", f.starting_time_ns);
    emit_ns(out, "duration", "nanoseconds", f.duration_ns);
    out << YAML::Key << "message_count" << YAML::Value << f.message_count << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

BagMetadata metadata_from_yaml(const std::string& yaml, const std::string& where)
{
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw BagError(fmt::format("{}: not valid YAML: {}", where, e.what()));
  }
  const Reader r(where);
  const std::string top = "rosbag2_bagfile_information";
  const YAML::Node info = r.child(root, "", top);
  BagMetadata m;
  m.version = r.value<int>(info, top, "version");
  if (m.version < 4) {
    throw BagError(fmt::format("{}: {}.version: {} is not supported (4 or later)", where, top, m.version));
  }
  m.storage_identifier = r.value<std::string>(info, top, "storage_identifier");
  const YAML::Node paths = r.list(info, top, "relative_file_paths");
  for (size_t i = 0; i < paths.size(); ++i) {
    if (!paths[i].IsScalar()) {
      throw BagError(fmt::format("{}: {}.relative_file_paths[{}] is not a string", where, top, i));
    }
    m.relative_file_paths.push_back(paths[i].as<std::string>());
  }
  m.duration_ns = r.value<uint64_t>(r.child(info, top, "duration"), top + ".duration", "nanoseconds");
  m.starting_time_ns = r.value<uint64_t>(r.child(info, top, "starting_time"), top + ".starting_time",
                                         "nanoseconds_since_epoch");
  m.message_count = r.value<uint64_t>(info, top, "message_count");
  const YAML::Node topics = r.list(info, top, "topics_with_message_count");
  for (size_t i = 0; i < topics.size(); ++i) {
    const std::string path = fmt::format("{}.topics_with_message_count[{}]", top, i);
    const std::string tm_path = path + ".topic_metadata";
    const YAML::Node tm = r.child(topics[i], path, "topic_metadata");
    TopicInfo t;
    t.topic_metadata.name = r.value<std::string>(tm, tm_path, "name");
    t.topic_metadata.type = r.value<std::string>(tm, tm_path, "type");
    t.topic_metadata.serialization_format = r.value<std::string>(tm, tm_path, "serialization_format");
    if (tm["offered_qos_profiles"]) {
      t.topic_metadata.offered_qos_profiles = r.value<std::string>(tm, tm_path, "offered_qos_profiles");
    }
    t.message_count = r.value<uint64_t>(topics[i], path, "message_count");
    m.topics_with_message_count.push_back(std::move(t));
  }
  if (info["compression_format"]) {
    m.compression_format = r.value<std::string>(info, top, "compression_format");
  }
  if (info["compression_mode"]) {
    m.compression_mode = r.value<std::string>(info, top, "compression_mode");
  }
  if (m.version >= 5 && info["files"]) {
    const YAML::Node files = r.list(info, top, "files");
    for (size_t i = 0; i < files.size(); ++i) {
      const std::string path = fmt::format("{}.files[{}]", top, i);
      FileInfo f;
      f.path = r.value<std::string>(files[i], path, "path");
      f.starting_time_ns = r.value<uint64_t>(r.child(files[i], path, "starting_time"),
                                             path + ".starting_time", "nanoseconds_since_epoch");
      f.duration_ns = r.value<uint64_t>(r.child(files[i], path, "duration"), path + ".duration",
                                        "nanoseconds");
      f.message_count = r.value<uint64_t>(files[i], path, "message_count");
      m.files.push_back(std::move(f));
    }
  }
  return m;
}

void write_metadata(const std::filesystem::path& folder, const BagMetadata& metadata)
{
  const std::filesystem::path file = folder / kMetadataFileName;
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << metadata_to_yaml(metadata);
    out.flush();
    if (!out) {
      throw BagError(fmt::format("{}: cannot write", tmp.string()));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    throw BagError(fmt::format("{}: cannot rename {} to it: {}", file.string(), tmp.string(), ec.message()));
  }
}

BagMetadata read_metadata(const std::filesystem::path& folder)
{
  const std::filesystem::path file = folder / kMetadataFileName;
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw BagError(fmt::format("{}: missing: not a rosbag2 folder (no {} in {})", file.string(),
                               kMetadataFileName, folder.string()));
  }
  std::stringstream text;
  text << in.rdbuf();
  return metadata_from_yaml(text.str(), file.string());
}

}  // namespace evrace::bag
