// Host selection and the text forms of a launch (`--dry-run`, quoted command lines).
#include <fmt/core.h>
#include <unistd.h>

#include <climits>
#include <stdexcept>

#include "evrace/launch/launch_file.hpp"

namespace evrace::launch {

std::vector<ProcessSpec> select_host(const LaunchDescription& desc, HostSelection selection) {
  std::vector<ProcessSpec> selected;
  for (const ProcessSpec& p : desc.processes) {
    const bool wanted = selection == HostSelection::kAll || p.host == Host::kAny ||
                        (selection == HostSelection::kDrone && p.host == Host::kDrone) ||
                        (selection == HostSelection::kGround && p.host == Host::kGround);
    if (wanted) selected.push_back(p);
  }
  return selected;
}

HostSelection parse_host_selection(const std::string& text) {
  if (text == "all") return HostSelection::kAll;
  if (text == "drone") return HostSelection::kDrone;
  if (text == "ground") return HostSelection::kGround;
  throw std::runtime_error(fmt::format("--host '{}': expected drone, ground or all", text));
}

const char* host_name(Host host) {
  switch (host) {
    case Host::kDrone: return "drone";
    case Host::kGround: return "ground";
    case Host::kAny: return "any";
  }
  return "any";
}

std::string self_executable() {
  char buffer[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return "evrace";  // no /proc: fall back to PATH
  return std::string(buffer, static_cast<size_t>(n));
}

std::string shell_quote(const std::string& word) {
  if (word.empty()) return "''";
  bool safe = true;
  for (char c : word) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
    if (!plain) safe = false;
  }
  if (safe) return word;
  std::string quoted = "'";
  for (char c : word) {
    if (c == '\'') quoted += "'\\''";  // close, escaped quote, reopen
    else quoted += c;
  }
  return quoted + "'";
}

std::string shell_join(const std::vector<std::string>& words) {
  std::string line;
  for (const std::string& w : words) line += (line.empty() ? "" : " ") + shell_quote(w);
  return line;
}

std::string describe(const std::vector<ProcessSpec>& processes) {
  std::string text;
  for (const ProcessSpec& p : processes) {
    text += fmt::format("{} (host {}{}", p.name, host_name(p.host), p.required ? ", required" : "");
    if (p.delay_s > 0.0) text += fmt::format(", delay {} s", p.delay_s);
    if (!p.cwd.empty()) text += fmt::format(", cwd {}", shell_quote(p.cwd));
    text += fmt::format(")\n  command: {}\n", shell_join(p.command));
    for (const auto& [name, value] : p.env) text += fmt::format("  env:     {}={}\n", name, shell_quote(value));
  }
  return text;
}

}  // namespace evrace::launch
