#include "evrace/launch/launch_file.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "substitute.hpp"

namespace evrace::launch {

namespace {

// One-line rendering of a value for error messages, cut short (a whole list can be the value).
std::string show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(no value)";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Emitter emitter;
  emitter.SetMapFormat(YAML::Flow);  // nested values too, on one line
  emitter.SetSeqFormat(YAML::Flow);
  emitter << node;
  std::string text = emitter.c_str();
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
  return text.size() <= 80 ? text : text.substr(0, 77) + "...";
}

bool is_quoted(const YAML::Node& node) { return node.Tag() == "!"; }

bool valid_process_name(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

bool valid_identifier(const std::string& name) {  // arg and environment variable names
  if (name.empty() || (name[0] >= '0' && name[0] <= '9')) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

// Reads one file's YAML tree; every error names the file, the key path and the value.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const YAML::Node& value, const std::string& what) const {
    const bool has_line = value.IsDefined() && value.Mark().line >= 0;
    const std::string where = has_line ? fmt::format("{}:{}", source_, value.Mark().line + 1) : source_;
    throw std::runtime_error(fmt::format("{}: {} = {}: {}", where, key, show(value), what));
  }

  [[noreturn]] void fail_missing(const std::string& key, const std::string& what) const {
    throw std::runtime_error(fmt::format("{}: {} is missing: {}", source_, key, what));
  }

  void check_keys(const YAML::Node& map, const std::string& key, const std::set<std::string>& allowed) const {
    for (const auto& kv : map) {
      const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : show(kv.first);
      if (allowed.count(name) == 0) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        const std::string path = key.empty() ? name : key + "." + name;
        fail(path, kv.second, fmt::format("unknown key (allowed here: {})", list));
      }
    }
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, node, "expected a string");
    return node.Scalar();
  }

  bool boolean(const YAML::Node& node, const std::string& key) const {
    bool value = false;
    if (!node.IsScalar() || is_quoted(node) || !YAML::convert<bool>::decode(node, value)) {
      fail(key, node, "expected true or false");
    }
    return value;
  }

  double seconds(const YAML::Node& node, const std::string& key) const {
    double value = 0.0;
    if (!node.IsScalar() || is_quoted(node) || !YAML::convert<double>::decode(node, value) ||
        !std::isfinite(value)) {
      fail(key, node, "expected a number of seconds");
    }
    if (value < 0.0) fail(key, node, "must not be negative");
    return value;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

YAML::Node parse_yaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error(fmt::format("{}: cannot read launch file ({})", path, std::strerror(errno)));
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return YAML::Load(buffer.str());
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(fmt::format("{}:{}:{}: YAML syntax error: {}", path, e.mark.line + 1,
                                         e.mark.column + 1, e.msg));
  }
}

Args read_args(const Reader& r, const YAML::Node& node, const std::map<std::string, std::string>& overrides) {
  Args args;
  if (node.IsDefined() && !node.IsNull()) {
    if (!node.IsMap()) r.fail("launch.args", node, "expected a map of name: default value");
    for (const auto& kv : node) {
      const std::string name = r.text(kv.first, "launch.args");
      const std::string key = "launch.args." + name;
      if (!valid_identifier(name)) r.fail(key, kv.first, "an arg name is letters, digits and '_'");
      const auto given = overrides.find(name);
      if (kv.second.IsNull()) {  // no default: the caller must give it
        if (given == overrides.end()) {
          r.fail(key, kv.second, fmt::format("no default: give it with --arg {}=VALUE", name));
        }
        args.emplace_back(name, given->second);
        continue;
      }
      const std::string value = r.text(kv.second, key);
      args.emplace_back(name, given == overrides.end() ? value : given->second);
    }
  }
  for (const auto& [name, value] : overrides) {
    if (find_arg(args, name) == nullptr) {
      throw std::runtime_error(fmt::format("{}: --arg {}={}: '{}' is not declared in launch.args (declared: {})",
                                           r.source(), name, value, name, arg_names(args)));
    }
  }
  return args;
}

ProcessSpec read_process(const Reader& r, const YAML::Node& node, const std::string& key, const Args& args,
                         const std::string& evrace_executable) {
  if (!node.IsMap()) r.fail(key, node, "expected a map with name and command");
  r.check_keys(node, key, {"name", "host", "command", "required", "env", "delay_s", "cwd"});
  ProcessSpec spec;
  if (!node["name"].IsDefined()) r.fail_missing(key + ".name", "every process needs a name");
  spec.name = r.text(node["name"], key + ".name");
  if (!valid_process_name(spec.name)) r.fail(key + ".name", node["name"], "a name is [a-z0-9_-]+");
  const Substituter sub{r.source(), spec.name, args};

  if (const YAML::Node host = node["host"]; host.IsDefined()) {
    const std::string h = r.text(host, key + ".host");
    if (h == "drone") spec.host = Host::kDrone;
    else if (h == "ground") spec.host = Host::kGround;
    else if (h == "any") spec.host = Host::kAny;
    else r.fail(key + ".host", host, "must be drone, ground or any");
  }

  const YAML::Node command = node["command"];
  if (!command.IsDefined()) r.fail_missing(key + ".command", fmt::format("process '{}' needs a command", spec.name));
  if (!command.IsSequence()) r.fail(key + ".command", command, "expected a list of words, e.g. [evrace, echo]");
  if (command.size() == 0) r.fail(key + ".command", command, "the command is empty");
  for (size_t i = 0; i < command.size(); ++i) {
    const std::string word_key = fmt::format("{}.command[{}]", key, i);
    if (!command[i].IsScalar()) r.fail(word_key, command[i], "expected a word (string or number)");
    spec.command.push_back(sub.apply(command[i].Scalar(), word_key));
  }
  // `evrace` is this executable, so a launch works from a build tree without evrace on PATH.
  if (spec.command[0] == "evrace") spec.command[0] = evrace_executable;

  if (const YAML::Node required = node["required"]; required.IsDefined()) {
    spec.required = r.boolean(required, key + ".required");
  }
  if (const YAML::Node env = node["env"]; env.IsDefined() && !env.IsNull()) {
    if (!env.IsMap()) r.fail(key + ".env", env, "expected a map of NAME: value");
    for (const auto& kv : env) {
      const std::string name = r.text(kv.first, key + ".env");
      const std::string var_key = key + ".env." + name;
      if (!valid_identifier(name)) r.fail(var_key, kv.first, "a variable name is letters, digits and '_'");
      spec.env.emplace_back(name, sub.apply(r.text(kv.second, var_key), var_key));
    }
  }
  if (const YAML::Node delay = node["delay_s"]; delay.IsDefined()) {
    spec.delay_s = r.seconds(delay, key + ".delay_s");
  }
  if (const YAML::Node cwd = node["cwd"]; cwd.IsDefined()) {
    spec.cwd = sub.apply(r.text(cwd, key + ".cwd"), key + ".cwd");
    if (spec.cwd.empty()) r.fail(key + ".cwd", cwd, "empty directory");
  }
  return spec;
}

}  // namespace

LaunchDescription load_launch_file(const std::string& path, const LoadOptions& options) {
  const Reader r(path);
  const YAML::Node root = parse_yaml(path);
  if (!root.IsMap()) r.fail("(top level)", root, "expected a map with the key 'launch'");
  r.check_keys(root, "", {"launch"});
  const YAML::Node launch = root["launch"];
  if (!launch.IsDefined()) r.fail_missing("launch", "a bringup file starts with 'launch:'");
  if (launch.IsSequence()) {
    r.fail("launch", launch,
           "expected a map with description, args and processes (the list goes under launch.processes)");
  }
  if (!launch.IsMap()) r.fail("launch", launch, "expected a map with description, args and processes");
  r.check_keys(launch, "launch", {"description", "args", "processes"});

  LaunchDescription desc;
  desc.source = path;
  if (const YAML::Node d = launch["description"]; d.IsDefined()) desc.description = r.text(d, "launch.description");
  desc.args = read_args(r, launch["args"], options.overrides);

  const YAML::Node processes = launch["processes"];
  if (!processes.IsDefined()) r.fail_missing("launch.processes", "the list of processes to run");
  if (!processes.IsSequence() || processes.size() == 0) {
    r.fail("launch.processes", processes, "expected a non-empty list of processes");
  }
  const std::string exe = options.evrace_executable.empty() ? self_executable() : options.evrace_executable;
  std::map<std::string, std::string> seen;  // name -> key of its first entry
  for (size_t i = 0; i < processes.size(); ++i) {
    const std::string key = fmt::format("launch.processes[{}]", i);
    ProcessSpec spec = read_process(r, processes[i], key, desc.args, exe);
    const auto [it, inserted] = seen.emplace(spec.name, key);
    if (!inserted) r.fail(key + ".name", processes[i]["name"], fmt::format("duplicate name (also {})", it->second));
    desc.processes.push_back(std::move(spec));
  }
  return desc;
}

std::pair<std::string, std::string> parse_arg_override(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::runtime_error(fmt::format("--arg '{}': expected NAME=VALUE", text));
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace evrace::launch
