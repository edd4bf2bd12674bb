#include "evrace/core/param_table.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace evrace::core {

namespace {

constexpr std::size_t kCommentColumn = 32;  // trailing comments line up here when the value fits
constexpr std::size_t kLineWidth = 100;     // longer comments continue on the next lines
constexpr char kKeepTogether = '\x01';      // a space that wrapping does not break at

// Compact bounds for comments: 1000000 -> 1e6, 64000000000 -> 6.4e10, 1.8e+19 -> 1.8e19.
std::string bound_text(double v) {
  if (v == 0) return "0";
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e18) {
    std::string digits = fmt::format("{}", static_cast<long long>(v));
    const std::size_t last = digits.find_last_not_of('0');
    const std::size_t zeros = digits.size() - 1 - last;
    if (zeros < 4) return digits;
    const std::size_t first = digits.front() == '-' ? 1 : 0;
    std::string mantissa = digits.substr(0, first + 1);
    if (last > first) mantissa += "." + digits.substr(first + 1, last - first);
    return fmt::format("{}e{}", mantissa, digits.size() - first - 1);
  }
  std::string s = fmt::format("{}", v);
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exponent = s.substr(e + 1);
  const bool negative = exponent.front() == '-';
  if (exponent.front() == '+' || negative) exponent.erase(0, 1);
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return s.substr(0, e + 1) + (negative ? "-" : "") + exponent;
}

std::string join(const Choices& items, std::string_view sep) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : std::string(sep)) + item;
  return out;
}

std::string comment_text(const ParamDoc& d) {
  std::string text = d.unit.empty() ? d.description : fmt::format("[{}] {}", d.unit, d.description);
  if (d.range) {
    text += fmt::format("; range{}{}..{}", kKeepTogether, bound_text(d.range->min),
                        bound_text(d.range->max));
  }
  if (!d.choices.empty()) text += "; " + join(d.choices, " | ");
  if (d.from_model) text += " (default: the model file's)";
  return text;
}

// `line` + "# comment", the comment aligned and wrapped at word boundaries.
void emit(std::string& out, const std::string& line, const std::string& comment) {
  if (comment.empty()) {
    out += line + "\n";
    return;
  }
  const std::size_t column = std::max(kCommentColumn, line.size() + 2);
  std::string current = line + std::string(column - line.size(), ' ') + "#";
  std::size_t pos = 0;
  bool first_word = true;
  while (pos < comment.size()) {
    std::size_t end = comment.find(' ', pos);
    if (end == std::string::npos) end = comment.size();
    std::string word = comment.substr(pos, end - pos);
    std::replace(word.begin(), word.end(), kKeepTogether, ' ');
    if (!first_word && current.size() + 1 + word.size() > kLineWidth) {
      out += current + "\n";
      current = std::string(column, ' ') + "#";
    }
    current += " " + word;
    first_word = false;
    pos = end + 1;
  }
  out += current + "\n";
}

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    parts.push_back(key.substr(start, dot - start));
    start = dot + 1;
  }
  parts.push_back(key.substr(start));
  return parts;
}

std::string prefix_of(const std::vector<std::string>& parts, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += (i == 0 ? "" : ".") + parts[i];
  return out;
}

// Plain YAML scalars that ParamFile reads back as this string; anything else is double-quoted.
bool plain_string_ok(const std::string& s) {
  if (s.empty()) return false;
  const unsigned char c0 = static_cast<unsigned char>(s.front());
  if (!(std::isalpha(c0) || s.front() == '/' || s.front() == '_')) return false;
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (!(std::isalnum(c) || ch == '/' || ch == '_' || ch == '.' || ch == '-')) return false;
  }
  std::string lower = s;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  static const std::set<std::string> words = {"true", "false", "yes", "no", "on",
                                              "off",  "null",  "y",   "n"};
  return words.count(lower) == 0;
}

}  // namespace

std::string param_value_text(double v) {
  std::string s = fmt::format("{}", v);
  // "1" would read back as an integer in ROS 2; keep doubles recognisable.
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string param_value_text(float v) {
  std::string s = fmt::format("{}", v);  // shortest text of the float, not of the widened double
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string param_value_text(const std::string& v) {
  if (plain_string_ok(v)) return v;
  std::string out = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string params_yaml(std::string_view node, std::string_view header,
                        const std::vector<ParamDoc>& docs,
                        const std::vector<std::pair<std::string, std::string>>& sections) {
  std::string out;
  std::size_t start = 0;
  while (start < header.size()) {
    std::size_t end = header.find('\n', start);
    if (end == std::string_view::npos) end = header.size();
    const std::string_view line = header.substr(start, end - start);
    out += line.empty() ? std::string("#\n") : fmt::format("# {}\n", line);
    start = end + 1;
  }
  out += fmt::format("{}:\n  ros__parameters:\n", node);

  std::vector<std::string> open;  // the nested maps the previous key was in
  std::set<std::string> closed;   // maps already left: reopening one would repeat its key
  for (const ParamDoc& d : docs) {
    const std::vector<std::string> parts = split_key(d.key);
    const std::size_t depth = parts.size() - 1;
    std::size_t common = 0;
    while (common < open.size() && common < depth && open[common] == parts[common]) ++common;
    for (std::size_t i = common; i < open.size(); ++i) closed.insert(prefix_of(open, i + 1));
    open.resize(common);
    for (std::size_t i = common; i < depth; ++i) {
      const std::string prefix = prefix_of(parts, i + 1);
      if (closed.count(prefix) > 0) {
        throw std::logic_error(fmt::format(
            "param table {}: the keys of '{}' are not contiguous (at {})", node, prefix, d.key));
      }
      std::string comment;
      for (const auto& [p, text] : sections) {
        if (p == prefix) comment = text;
      }
      emit(out, fmt::format("{}{}:", std::string(4 + 2 * i, ' '), parts[i]), comment);
      open.push_back(parts[i]);
    }
    const std::string indent(4 + 2 * depth, ' ');
    const std::string value = fmt::format("{}: {}", parts.back(), d.default_text);
    emit(out, d.from_model ? indent + "# " + value : indent + value, comment_text(d));
  }
  return out;
}

std::string params_markdown(const std::vector<ParamDoc>& docs) {
  const auto cell = [](std::string text) {
    std::string out;
    for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string out = "| key | default | unit | range | description |\n|---|---|---|---|---|\n";
  for (const ParamDoc& d : docs) {
    std::string range;
    if (d.range) range = fmt::format("{}..{}", bound_text(d.range->min), bound_text(d.range->max));
    for (const auto& c : d.choices) range += (range.empty() ? "" : ", ") + fmt::format("`{}`", c);
    std::string description = d.description;
    if (d.from_model) description += " (default: the model file's)";
    out += fmt::format("| `{}` | `{}` | {} | {} | {} |\n", d.key, d.default_text, cell(d.unit),
                       range, cell(description));
  }
  return out;
}

}  // namespace evrace::core
