#include "evrace/msgs/schemas.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <functional>
#include <set>
#include <stdexcept>

#include "embedded_msg_texts.hpp"

namespace evrace::msgs {
namespace {

constexpr std::string_view kEventArrayAlias = "event_array_msgs/msg/EventArray";
constexpr std::string_view kEventPacket = "event_camera_msgs/msg/EventPacket";

struct TypeName {
  std::string_view package;
  std::string_view name;
};

bool is_identifier(std::string_view s)
{
  if (s.empty() || std::isalpha(static_cast<unsigned char>(s.front())) == 0) {
    return false;
  }
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  });
}

// "pkg/msg/T" or "pkg/T"; nullopt for anything else.
std::optional<TypeName> split_type(std::string_view ros_type)
{
  const auto first = ros_type.find('/');
  if (first == std::string_view::npos) {
    return std::nullopt;
  }
  TypeName t{ros_type.substr(0, first), ros_type.substr(first + 1)};
  const auto second = t.name.find('/');
  if (second != std::string_view::npos) {
    if (t.name.substr(0, second) != "msg") {
      return std::nullopt;
    }
    t.name = t.name.substr(second + 1);
  }
  if (!is_identifier(t.package) || !is_identifier(t.name)) {
    return std::nullopt;
  }
  return t;
}

std::string canonical(const TypeName& t)
{
  return std::string(t.package) + "/msg/" + std::string(t.name);
}

bool is_primitive(std::string_view type)
{
  static constexpr std::array<std::string_view, 15> kPrimitives{
      "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16",
      "uint16", "int32", "uint32", "int64", "uint64", "string", "wstring"};
  return std::find(kPrimitives.begin(), kPrimitives.end(), type) != kPrimitives.end();
}

bool is_type_char(char c)
{
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '/';
}

bool is_space(char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

}  // namespace

std::optional<std::string_view> ros2msg_text(std::string_view ros_type)
{
  const auto t = split_type(ros_type);
  if (!t) {
    return std::nullopt;
  }
  std::string key = canonical(*t);
  if (key == kEventArrayAlias) {
    key = kEventPacket;
  }
  for (const auto& entry : detail::embedded_msg_texts()) {
    if (entry.ros_type == key) {
      return entry.text;
    }
  }
  return std::nullopt;
}

// Same rule as rosbag2's .msg dependency scan: the first word of each line (an optional
// [..] array suffix allowed) followed by white space is a field or constant type.
std::vector<std::string> ros2msg_dependencies(std::string_view msg_text, std::string_view package)
{
  std::set<std::string> deps;
  std::size_t pos = 0;
  while (pos < msg_text.size()) {
    auto end = msg_text.find('\n', pos);
    if (end == std::string_view::npos) {
      end = msg_text.size();
    }
    // Include the newline: it counts as the white space after a lone word.
    std::string_view line = msg_text.substr(pos, std::min(end + 1, msg_text.size()) - pos);
    pos = end + 1;

    std::size_t i = 0;
    while (i < line.size() && is_space(line[i])) {
      ++i;
    }
    const std::size_t word_start = i;
    while (i < line.size() && is_type_char(line[i])) {
      ++i;
    }
    if (i == word_start) {
      continue;
    }
    const std::string_view type = line.substr(word_start, i - word_start);
    if (i < line.size() && line[i] == '[') {
      const auto close = line.find(']', i);
      if (close == std::string_view::npos) {
        continue;
      }
      i = close + 1;
    }
    if (i >= line.size() || !is_space(line[i]) || is_primitive(type)) {
      continue;
    }
    if (type.find('/') == std::string_view::npos) {
      deps.insert(std::string(package) + "/" + std::string(type));
    } else {
      deps.insert(std::string(type));
    }
  }
  return {deps.begin(), deps.end()};
}

std::string ros2msg_schema(std::string_view ros_type)
{
  const auto root = ros2msg_text(ros_type);
  if (!root) {
    throw std::invalid_argument("ros2msg_schema: unknown message type \"" + std::string(ros_type) + "\"");
  }
  const std::string separator(80, '=');
  std::set<std::string> seen;
  std::function<std::string(std::string_view, std::string_view)> append =
      [&](std::string_view type, std::string_view text) {
        std::string out(text);
        const auto t = split_type(type);
        for (const auto& dep : ros2msg_dependencies(text, t->package)) {
          if (!seen.insert(dep).second) {
            continue;
          }
          const auto dep_text = ros2msg_text(dep);
          if (!dep_text) {
            throw std::invalid_argument("ros2msg_schema: " + std::string(type) +
                                        " refers to unknown message type \"" + dep + "\"");
          }
          out += "\n" + separator + "\nMSG: " + dep + "\n";
          out += append(dep, *dep_text);
        }
        return out;
      };
  return append(ros_type, *root);
}

std::vector<std::string> ros2_type_names()
{
  std::vector<std::string> names;
  for (const auto& entry : detail::embedded_msg_texts()) {
    names.emplace_back(entry.ros_type);
  }
  return names;
}

std::string dds_type_name(std::string_view ros_type)
{
  const auto t = split_type(ros_type);
  if (!t) {
    throw std::invalid_argument("dds_type_name: \"" + std::string(ros_type) +
                                "\" is not a ROS 2 message type name (pkg/msg/Type)");
  }
  return std::string(t->package) + "::msg::dds_::" + std::string(t->name) + "_";
}

}  // namespace evrace::msgs
