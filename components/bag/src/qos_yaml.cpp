#include "evrace/bag/qos_yaml.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "evrace/bag/bag_error.hpp"

namespace evrace::bag {

bool operator==(const OfferedQos& a, const OfferedQos& b)
{
  return a.history == b.history && a.depth == b.depth && a.reliability == b.reliability &&
         a.durability == b.durability;
}

namespace {

// rmw's "infinite" duration as rosbag2 writes it.
void emit_infinite(YAML::Emitter& out, const char* key)
{
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "sec" << YAML::Value << 2147483647;
  out << YAML::Key << "nsec" << YAML::Value << 4294967295u;
  out << YAML::EndMap;
}

int enum_value(const YAML::Node& profile, const char* key, int lo, int hi, const std::string& where,
               size_t index)
{
  const YAML::Node v = profile[key];
  if (!v) {
    throw BagError(fmt::format("{}: offered_qos_profiles[{}]: missing key \"{}\"", where, index, key));
  }
  int value = 0;
  try {
    value = v.as<int>();
  } catch (const YAML::Exception&) {
    throw BagError(fmt::format("{}: offered_qos_profiles[{}].{}: \"{}\" is not an integer", where,
                               index, key, v.Scalar()));
  }
  if (value < lo || value > hi) {
    throw BagError(fmt::format("{}: offered_qos_profiles[{}].{}: value {} is not supported (allowed "
                               "{}..{})",
                               where, index, key, value, lo, hi));
  }
  return value;
}

}  // namespace

std::string offered_qos_yaml(const std::vector<OfferedQos>& profiles)
{
  if (profiles.empty()) {
    return "";
  }
  YAML::Emitter out;
  out << YAML::BeginSeq;
  for (const OfferedQos& q : profiles) {
    out << YAML::BeginMap;
    out << YAML::Key << "history" << YAML::Value << static_cast<int>(q.history);
    out << YAML::Key << "depth" << YAML::Value << q.depth;
    out << YAML::Key << "reliability" << YAML::Value << static_cast<int>(q.reliability);
    out << YAML::Key << "durability" << YAML::Value << static_cast<int>(q.durability);
    emit_infinite(out, "deadline");
    emit_infinite(out, "lifespan");
    out << YAML::Key << "liveliness" << YAML::Value << 1;  // automatic
    emit_infinite(out, "liveliness_lease_duration");
    out << YAML::Key << "avoid_ros_namespace_conventions" << YAML::Value << false;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  return std::string(out.c_str()) + "\n";
}

std::vector<OfferedQos> parse_offered_qos_yaml(const std::string& yaml, const std::string& where)
{
  std::vector<OfferedQos> result;
  if (yaml.find_first_not_of(" \t\r\n") == std::string::npos) {
    return result;
  }
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw BagError(fmt::format("{}: offered_qos_profiles is not YAML: {}", where, e.what()));
  }
  if (!root.IsSequence()) {
    throw BagError(fmt::format("{}: offered_qos_profiles is not a YAML list", where));
  }
  for (size_t i = 0; i < root.size(); ++i) {
    const YAML::Node p = root[i];
    if (!p.IsMap()) {
      throw BagError(fmt::format("{}: offered_qos_profiles[{}] is not a map", where, i));
    }
    OfferedQos q;
    q.history = static_cast<History>(enum_value(p, "history", 0, 3, where, i));
    q.depth = static_cast<uint32_t>(enum_value(p, "depth", 0, 1 << 30, where, i));
    q.reliability = static_cast<Reliability>(enum_value(p, "reliability", 0, 4, where, i));
    q.durability = static_cast<Durability>(enum_value(p, "durability", 0, 4, where, i));
    result.push_back(q);
  }
  return result;
}

}  // namespace evrace::bag
