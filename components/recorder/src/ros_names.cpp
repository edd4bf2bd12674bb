#include "evrace/recorder/ros_names.hpp"

namespace evrace::recorder {

std::optional<std::string> ros_topic_from_dds(std::string_view dds_topic) {
  constexpr std::string_view prefix = "rt/";
  if (dds_topic.size() <= prefix.size() || dds_topic.substr(0, prefix.size()) != prefix) {
    return std::nullopt;
  }
  return "/" + std::string(dds_topic.substr(prefix.size()));
}

std::optional<std::string> ros_type_from_dds(std::string_view dds_type) {
  // pkg::msg::dds_::T_  (also srv/action interfaces use the same shape; only msg is a topic type)
  constexpr std::string_view middle = "::msg::dds_::";
  const size_t at = dds_type.find(middle);
  if (at == std::string_view::npos || at == 0) return std::nullopt;
  const std::string_view package = dds_type.substr(0, at);
  std::string_view name = dds_type.substr(at + middle.size());
  if (name.size() < 2 || name.back() != '_') return std::nullopt;
  name.remove_suffix(1);
  if (package.find(':') != std::string_view::npos || name.find(':') != std::string_view::npos) {
    return std::nullopt;
  }
  return std::string(package) + "/msg/" + std::string(name);
}

bool topic_selected(const std::string& topic, const std::vector<std::string>& topics,
                    const std::vector<std::string>& namespaces) {
  if (topics.empty() && namespaces.empty()) return true;
  for (const std::string& t : topics) {
    if (t == topic) return true;
  }
  for (std::string ns : namespaces) {
    while (ns.size() > 1 && ns.back() == '/') ns.pop_back();
    if (ns == "/") return true;
    if (topic.size() > ns.size() && topic.compare(0, ns.size(), ns) == 0 && topic[ns.size()] == '/') {
      return true;
    }
  }
  return false;
}

}  // namespace evrace::recorder
