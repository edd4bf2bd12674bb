#include "evrace/core/params.hpp"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace evrace::core {

namespace {

struct Entry {
  YAML::Node value;
  std::string source;  // file name or "-p override"
  bool shared;         // from "/**": a node may leave it unread
  mutable bool used;
};

std::string format_number(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) {
    return fmt::format("{}", static_cast<long long>(v));
  }
  return fmt::format("{}", v);
}

// One-line rendering of a value for error messages.
std::string show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(no value)";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

bool is_plain(const YAML::Node& node) { return node.Tag() != "!"; }  // "!" marks a quoted scalar

std::optional<bool> parse_bool(const std::string& s) {
  static const char* const yes[] = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
  static const char* const no[] = {"false", "False", "FALSE", "no", "No",
                                   "NO",    "off",   "Off",   "OFF"};
  for (const char* w : yes) {
    if (s == w) return true;
  }
  for (const char* w : no) {
    if (s == w) return false;
  }
  return std::nullopt;
}

std::optional<long long> parse_integer(const std::string& s) {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  long long v = 0;
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || first == last) return std::nullopt;
  return v;
}

std::optional<double> parse_double(const std::string& s) {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  double v = 0;
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last || first == last) return std::nullopt;
  return v;
}

bool matches_node(const std::string& key, std::string_view node) {
  return key == node || key == fmt::format("/{}", node) || key == fmt::format("/**/{}", node) ||
         (key.size() > node.size() + 1 && key.ends_with(node) &&
          key[key.size() - node.size() - 1] == '/' && key.front() == '/' &&
          key.find('*') == std::string::npos);  // "/ns/node"
}

}  // namespace

struct ParamFile::Impl {
  std::string source;
  std::string node;
  std::map<std::string, Entry, std::less<>> entries;

  std::string label(std::string_view key) const { return fmt::format("{}.{}", node, key); }

  [[noreturn]] void fail(const Entry& e, std::string_view key, std::string_view what) const {
    throw ParamError(fmt::format("{}: {} = {} {}", e.source, label(key), show(e.value), what));
  }

  const Entry* find(std::string_view key) const {
    auto it = entries.find(key);
    if (it == entries.end()) return nullptr;
    it->second.used = true;
    return &it->second;
  }

  void flatten(const YAML::Node& map, const std::string& prefix, const std::string& src,
               bool shared) {
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) {
        throw ParamError(fmt::format("{}: parameter names must be plain keys (under '{}')", src,
                                     prefix.empty() ? node : prefix));
      }
      std::string name = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
      if (kv.second.IsMap()) {
        flatten(kv.second, name, src, shared);
      } else {
        entries[name] = Entry{kv.second, src, shared, false};
      }
    }
  }

  template <typename T>
  bool get_integer(std::string_view key, T& out, const std::optional<Range>& range) const {
    const Entry* e = find(key);
    if (e == nullptr) return false;
    out = to_integer<T>(*e, key, e->value);
    check_range(*e, key, static_cast<double>(out), range);
    return true;
  }

  template <typename T>
  T to_integer(const Entry& e, std::string_view key, const YAML::Node& v) const {
    std::optional<long long> parsed;
    if (v.IsScalar() && is_plain(v)) parsed = parse_integer(v.Scalar());
    if (!parsed) fail(e, key, "has the wrong type (expected an integer)");
    if (*parsed < static_cast<long long>(std::numeric_limits<T>::min()) ||
        (*parsed > 0 && static_cast<unsigned long long>(*parsed) >
                            static_cast<unsigned long long>(std::numeric_limits<T>::max()))) {
      fail(e, key,
           fmt::format("does not fit the parameter's type [{}, {}]", std::numeric_limits<T>::min(),
                       std::numeric_limits<T>::max()));
    }
    return static_cast<T>(*parsed);
  }

  double to_double(const Entry& e, std::string_view key, const YAML::Node& v) const {
    std::optional<double> parsed;
    if (v.IsScalar() && is_plain(v)) parsed = parse_double(v.Scalar());
    if (!parsed) fail(e, key, "has the wrong type (expected a number)");
    if (!std::isfinite(*parsed)) fail(e, key, "is not a finite number");
    return *parsed;
  }

  std::string to_string(const Entry& e, std::string_view key, const YAML::Node& v) const {
    if (!v.IsScalar()) fail(e, key, "has the wrong type (expected a string)");
    const std::string& s = v.Scalar();
    if (is_plain(v) && (parse_bool(s) || parse_double(s))) {
      fail(e, key, "has the wrong type (expected a string; quote it to use it as text)");
    }
    return s;
  }

  void check_range(const Entry& e, std::string_view key, double value,
                   const std::optional<Range>& range) const {
    if (range && (value < range->min || value > range->max)) {
      fail(e, key,
           fmt::format("is out of range [{}, {}]", format_number(range->min),
                       format_number(range->max)));
    }
  }

  const YAML::Node& sequence(const Entry& e, std::string_view key) const {
    if (!e.value.IsSequence()) fail(e, key, "has the wrong type (expected a list)");
    return e.value;
  }
};

ParamFile::ParamFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ParamFile::ParamFile(ParamFile&&) noexcept = default;
ParamFile& ParamFile::operator=(ParamFile&&) noexcept = default;
ParamFile::~ParamFile() = default;

ParamFile ParamFile::load(const std::string& path, std::string_view node_name) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParamError(fmt::format("{}: cannot open parameter file", path));
  std::stringstream text;
  text << in.rdbuf();
  return from_string(text.str(), node_name, path);
}

ParamFile ParamFile::open(const std::string& path, std::string_view node_name,
                          const std::vector<std::string>& overrides) {
  ParamFile f = path.empty() ? empty(node_name) : load(path, node_name);
  f.apply_overrides(overrides);
  return f;
}

ParamFile ParamFile::empty(std::string_view node_name) {
  auto impl = std::make_unique<Impl>();
  impl->source = "(no parameter file)";
  impl->node = std::string(node_name);
  return ParamFile(std::move(impl));
}

ParamFile ParamFile::from_string(std::string_view yaml, std::string_view node_name,
                                 std::string_view source_name) {
  auto impl = std::make_unique<Impl>();
  impl->source = std::string(source_name);
  impl->node = std::string(node_name);
  const std::string& src = impl->source;

  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::ParserException& e) {
    // yaml-cpp marks are 0-based.
    throw ParamError(fmt::format("{}:{}:{}: YAML syntax error: {}", src, e.mark.line + 1,
                                 e.mark.column + 1, e.msg));
  }
  if (root.IsNull()) throw ParamError(fmt::format("{}: the parameter file is empty", src));
  if (!root.IsMap()) {
    throw ParamError(fmt::format(
        "{}: expected a map of node names at the top level (<node>: ros__parameters: ...)", src));
  }

  std::vector<std::string> found;
  std::optional<YAML::Node> wildcard;
  std::vector<YAML::Node> own;
  for (const auto& kv : root) {
    const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
    found.push_back(name);
    const bool is_wild = name == "/**";
    if (!is_wild && !matches_node(name, node_name)) continue;
    const YAML::Node section = kv.second;
    if (!section.IsMap() || !section["ros__parameters"] || section.size() != 1) {
      throw ParamError(
          fmt::format("{}: node '{}' must hold exactly one key, 'ros__parameters'", src, name));
    }
    const YAML::Node params = section["ros__parameters"];
    if (!params.IsMap() && !params.IsNull()) {
      throw ParamError(fmt::format("{}: '{}.ros__parameters' must be a map", src, name));
    }
    if (is_wild) {
      wildcard = params;
    } else {
      own.push_back(params);
    }
  }
  if (!wildcard && own.empty()) {
    std::string list;
    for (const auto& n : found) list += (list.empty() ? "" : ", ") + n;
    throw ParamError(
        fmt::format("{}: no parameters for node '{}' (the file has: {})", src, node_name, list));
  }
  if (wildcard && wildcard->IsMap()) impl->flatten(*wildcard, "", src, true);
  for (const auto& params : own) {
    if (params.IsMap()) impl->flatten(params, "", src, false);
  }
  return ParamFile(std::move(impl));
}

void ParamFile::apply_overrides(const std::vector<std::string>& overrides) {
  for (const auto& text : overrides) {
    const auto sep = text.find(":=");
    if (sep == std::string::npos || sep == 0) {
      throw ParamError(fmt::format("bad parameter override '{}' (expected key:=value)", text));
    }
    const std::string key = text.substr(0, sep);
    YAML::Node value;
    try {
      value = YAML::Load(text.substr(sep + 2));
    } catch (const YAML::ParserException& e) {
      throw ParamError(
          fmt::format("bad parameter override '{}': YAML syntax error: {}", text, e.msg));
    }
    if (value.IsMap()) {
      impl_->flatten(value, key, "-p override", false);  // -p nms:={iou: 0.3} sets nms.iou
    } else {
      impl_->entries[key] = Entry{value, "-p override", false, false};
    }
  }
}

bool ParamFile::get(std::string_view key, bool& out) {
  const Entry* e = impl_->find(key);
  if (e == nullptr) return false;
  std::optional<bool> parsed;
  if (e->value.IsScalar() && is_plain(e->value)) parsed = parse_bool(e->value.Scalar());
  if (!parsed) impl_->fail(*e, key, "has the wrong type (expected true or false)");
  out = *parsed;
  return true;
}

bool ParamFile::get(std::string_view key, int& out, std::optional<Range> range) {
  return impl_->get_integer(key, out, range);
}
bool ParamFile::get(std::string_view key, long& out, std::optional<Range> range) {
  return impl_->get_integer(key, out, range);
}
bool ParamFile::get(std::string_view key, unsigned& out, std::optional<Range> range) {
  return impl_->get_integer(key, out, range);
}
bool ParamFile::get(std::string_view key, unsigned long& out, std::optional<Range> range) {
  return impl_->get_integer(key, out, range);
}

bool ParamFile::get(std::string_view key, double& out, std::optional<Range> range) {
  const Entry* e = impl_->find(key);
  if (e == nullptr) return false;
  const double v = impl_->to_double(*e, key, e->value);
  impl_->check_range(*e, key, v, range);
  out = v;
  return true;
}

bool ParamFile::get(std::string_view key, float& out, std::optional<Range> range) {
  double v = out;
  if (!get(key, v, range)) return false;
  out = static_cast<float>(v);
  return true;
}

bool ParamFile::get(std::string_view key, std::string& out,
                    const std::vector<std::string>& allowed) {
  const Entry* e = impl_->find(key);
  if (e == nullptr) return false;
  std::string v = impl_->to_string(*e, key, e->value);
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == v;
      list += (list.empty() ? "" : ", ") + a;
    }
    if (!ok) impl_->fail(*e, key, fmt::format("is not one of: {}", list));
  }
  out = std::move(v);
  return true;
}

bool ParamFile::get(std::string_view key, std::vector<int>& out, std::optional<Range> range) {
  const Entry* e = impl_->find(key);
  if (e == nullptr) return false;
  std::vector<int> v;
  for (const auto& item : impl_->sequence(*e, key)) {
    v.push_back(impl_->to_integer<int>(*e, key, item));
    impl_->check_range(*e, key, v.back(), range);
  }
  out = std::move(v);
  return true;
}

bool ParamFile::get(std::string_view key, std::vector<long>& out, std::optional<Range> range) {
  const Entry* e = impl_->find(key);
  if (e == nullptr) return false;
  std::vector<long> v;
  for (const auto& item : impl_->sequence(*e, key)) {
    v.push_back(impl_->to_integer<long>(*e, key, item));
    impl_->check_range(*e, key, static_cast<double>(v.back()), range);
  }
  out = std::move(v);
  return true;
}

bool ParamFile::get(std::string_view key, std::vector<double>& out, std::optional<Range> range) {
  const Entry* e = impl_->find(key);
  if (e == nullptr) return false;
  std::vector<double> v;
  for (const auto& item : impl_->sequence(*e, key)) {
    v.push_back(impl_->to_double(*e, key, item));
    impl_->check_range(*e, key, v.back(), range);
  }
  out = std::move(v);
  return true;
}

bool ParamFile::get(std::string_view key, std::vector<std::string>& out) {
  const Entry* e = impl_->find(key);
  if (e == nullptr) return false;
  std::vector<std::string> v;
  for (const auto& item : impl_->sequence(*e, key)) v.push_back(impl_->to_string(*e, key, item));
  out = std::move(v);
  return true;
}

bool ParamFile::has(std::string_view key) const {
  return impl_->entries.find(key) != impl_->entries.end();
}

void ParamFile::finish() const {
  std::string msg;
  for (const auto& [key, e] : impl_->entries) {
    if (e.used || e.shared) continue;
    if (!msg.empty()) msg += "; ";
    msg += fmt::format("unknown parameter '{}' in {} (node {})", key, e.source, impl_->node);
  }
  if (!msg.empty()) throw ParamError(msg);
}

std::vector<std::string> ParamFile::unread_keys() const {
  std::vector<std::string> keys;
  for (const auto& [key, e] : impl_->entries) {
    if (!e.used && !e.shared) keys.push_back(key);
  }
  return keys;
}

const std::string& ParamFile::node_name() const { return impl_->node; }
const std::string& ParamFile::source() const { return impl_->source; }

}  // namespace evrace::core
