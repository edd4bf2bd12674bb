#include "evrace/core/topic_names.hpp"

#include <fmt/core.h>

namespace evrace::core {

namespace {

bool is_alpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_char(char c) { return is_alpha(c) || is_digit(c) || c == '_'; }

[[noreturn]] void bad(std::string_view what, std::string_view name, std::string_view rule) {
  throw TopicNameError(fmt::format("invalid {} '{}': {}", what, name, rule));
}

// Shared rules of topic names and namespaces, on the part after an optional leading "~".
void check_tokens(std::string_view what, std::string_view full, std::string_view body) {
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    if (c == '/') {
      if (i + 1 < body.size() && body[i + 1] == '/') bad(what, full, "contains '//'");
      continue;
    }
    if (!is_name_char(c)) {
      bad(what, full,
          fmt::format("character '{}' at {} is not allowed (use [A-Za-z0-9_/])", c,
                      i + (full.size() - body.size())));
    }
    if (is_digit(c) && (i == 0 || body[i - 1] == '/')) {
      bad(what, full, "a name token must not start with a digit");
    }
  }
}

std::string join(std::string_view ns, std::string_view rest) {
  if (ns == "/") return fmt::format("/{}", rest);
  return fmt::format("{}/{}", ns, rest);
}

}  // namespace

void validate_topic_name(std::string_view name) {
  if (name.empty()) bad("topic name", name, "it is empty");
  std::string_view body = name;
  if (name.front() == '~') {
    if (name.size() > 1 && name[1] != '/') bad("topic name", name, "'~' must be followed by '/'");
    body = name.substr(1);
    if (body.empty()) return;
  }
  if (body.size() > 1 && body.back() == '/') bad("topic name", name, "it ends with '/'");
  if (body == "/" && name.front() != '~') bad("topic name", name, "'/' alone is not a topic");
  check_tokens("topic name", name, body);
}

void validate_namespace(std::string_view ns) {
  if (ns.empty() || ns.front() != '/') bad("namespace", ns, "it must start with '/'");
  if (ns.size() > 1 && ns.back() == '/') bad("namespace", ns, "it ends with '/'");
  check_tokens("namespace", ns, ns);
}

void validate_node_name(std::string_view node) {
  if (node.empty()) bad("node name", node, "it is empty");
  if (!is_alpha(node.front()) && node.front() != '_') {
    bad("node name", node, "it must start with a letter or '_'");
  }
  for (char c : node) {
    if (!is_name_char(c)) bad("node name", node, fmt::format("character '{}' is not allowed", c));
  }
}

std::string to_dds_topic(std::string_view ros_name) {
  if (ros_name.empty() || ros_name.front() != '/') {
    bad("topic name", ros_name, "a DDS topic needs a fully qualified name (starting with '/')");
  }
  return fmt::format("rt{}", ros_name);
}

TopicNames::TopicNames(std::string node_name, std::string ns,
                       const std::vector<std::string>& remaps)
    : node_(std::move(node_name)), ns_(std::move(ns)) {
  validate_node_name(node_);
  validate_namespace(ns_);
  for (const auto& rule : remaps) {
    const auto sep = rule.find(":=");
    if (sep == std::string::npos || sep == 0 || sep + 2 == rule.size()) {
      throw TopicNameError(fmt::format("invalid remapping rule '{}': expected from:=to", rule));
    }
    remaps_.emplace_back(expand(rule.substr(0, sep)), expand(rule.substr(sep + 2)));
  }
}

std::string TopicNames::expand(std::string_view name) const {
  validate_topic_name(name);
  if (name.front() == '/') return std::string(name);
  if (name.front() == '~') {
    const std::string private_ns = join(ns_, node_);
    return name.size() == 1 ? private_ns : private_ns + std::string(name.substr(1));
  }
  return join(ns_, name);
}

std::string TopicNames::resolve(std::string_view name) const {
  std::string full = expand(name);
  for (const auto& [from, to] : remaps_) {
    if (full == from) return to;  // first matching rule wins, as in ROS
  }
  return full;
}

}  // namespace evrace::core
