#include "msg_definition.hpp"

#include <regex>
#include <stdexcept>

namespace evrace::msgs::test {
namespace {

std::string trim(std::string_view s)
{
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) {
    return "";
  }
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

bool is_msg_primitive(const std::string& t)
{
  static const std::vector<std::string> kPrimitives{
      "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
      "int32", "uint32", "int64", "uint64", "string", "wstring"};
  for (const auto& p : kPrimitives) {
    if (p == t) {
      return true;
    }
  }
  return false;
}

std::string msg_type(const std::string& t, std::string_view package)
{
  if (is_msg_primitive(t) || t.find('/') != std::string::npos) {
    return t;
  }
  return std::string(package) + "/" + t;
}

std::string idl_type(const std::string& t)
{
  static const std::vector<std::pair<std::string, std::string>> kMap{
      {"boolean", "bool"}, {"octet", "byte"}, {"float", "float32"}, {"double", "float64"},
      {"int8", "int8"}, {"uint8", "uint8"}, {"int16", "int16"}, {"uint16", "uint16"},
      {"int32", "int32"}, {"uint32", "uint32"}, {"int64", "int64"}, {"uint64", "uint64"},
      {"string", "string"}};
  for (const auto& [idl, msg] : kMap) {
    if (t == idl) {
      return msg;
    }
  }
  static const std::regex kScoped{R"(^(\w+)::msg::(\w+)$)"};
  std::smatch m;
  if (std::regex_match(t, m, kScoped)) {
    return m[1].str() + "/" + m[2].str();
  }
  throw std::runtime_error("IDL type not understood: \"" + t + "\"");
}

// Text between "<keyword> <name> {" and its matching "}".
std::optional<std::string> block(const std::string& text, const std::string& keyword, std::string_view name)
{
  const std::regex open{keyword + R"(\s+)" + std::string(name) + R"(\s*\{)"};
  std::smatch m;
  if (!std::regex_search(text, m, open)) {
    return std::nullopt;
  }
  const auto start = static_cast<std::size_t>(m.position(0) + m.length(0));
  int depth = 1;
  for (std::size_t i = start; i < text.size(); ++i) {
    if (text[i] == '{') {
      ++depth;
    } else if (text[i] == '}' && --depth == 0) {
      return text.substr(start, i - start);
    }
  }
  throw std::runtime_error("unbalanced braces after " + keyword + " " + std::string(name));
}

}  // namespace

TypeDef parse_msg(std::string_view text, std::string_view package)
{
  static const std::regex kType{R"(^([A-Za-z0-9_/]+)(\[(<=)?(\d*)\])?$)"};
  TypeDef def;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos <= text.size()) {
    auto end = text.find('\n', pos);
    if (end == std::string_view::npos) {
      end = text.size();
    }
    std::string line(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) {
      line.resize(hash);
    }
    line = trim(line);
    if (line.empty()) {
      continue;
    }
    const auto space = line.find_first_of(" \t");
    if (space == std::string::npos) {
      throw std::runtime_error("line " + std::to_string(line_no) + ": no field name in \"" + line + "\"");
    }
    const std::string type_token = line.substr(0, space);
    const std::string rest = trim(line.substr(space));
    std::smatch m;
    if (!std::regex_match(type_token, m, kType) || m[3].matched) {
      throw std::runtime_error("line " + std::to_string(line_no) + ": type not understood: \"" + type_token + "\"");
    }
    const std::string type = msg_type(m[1].str(), package);
    const auto eq = rest.find('=');
    if (eq != std::string::npos) {
      def.constants.push_back({type, trim(rest.substr(0, eq)), trim(rest.substr(eq + 1))});
      continue;
    }
    FieldDef f;
    f.type = type;
    const auto name_end = rest.find_first_of(" \t");
    f.name = rest.substr(0, name_end);
    f.default_value = name_end == std::string::npos ? "" : trim(rest.substr(name_end));
    f.is_array = m[2].matched;
    if (f.is_array && m[4].length() > 0) {
      f.array_size = std::stoul(m[4].str());
    }
    def.fields.push_back(f);
  }
  return def;
}

TypeDef parse_idl(std::string_view raw_text, std::string_view name)
{
  // Drop // comments and preprocessor lines.
  std::string text;
  std::size_t pos = 0;
  while (pos < raw_text.size()) {
    auto end = raw_text.find('\n', pos);
    if (end == std::string_view::npos) {
      end = raw_text.size();
    }
    std::string line(raw_text.substr(pos, end - pos));
    pos = end + 1;
    const auto comment = line.find("//");
    if (comment != std::string::npos) {
      line.resize(comment);
    }
    if (trim(line).rfind('#', 0) == 0) {
      continue;
    }
    text += line + "\n";
  }

  TypeDef def;
  const auto body = block(text, "struct", name);
  if (!body) {
    throw std::runtime_error("IDL has no struct " + std::string(name));
  }
  static const std::regex kField{
      R"(^((?:@\w+\s*\([^)]*\)\s*)*)(sequence\s*<\s*([\w:]+)\s*>|[\w:]+)\s+(\w+)\s*(?:\[\s*(\d+)\s*\])?$)"};
  static const std::regex kDefault{R"(@default\s*\(\s*value\s*=\s*([^)]*)\))"};
  std::size_t start = 0;
  while (true) {
    const auto semi = body->find(';', start);
    if (semi == std::string::npos) {
      if (!trim(body->substr(start)).empty()) {
        throw std::runtime_error("IDL struct " + std::string(name) + ": trailing text without ';'");
      }
      break;
    }
    const std::string statement = trim(body->substr(start, semi - start));
    start = semi + 1;
    std::smatch m;
    if (!std::regex_match(statement, m, kField)) {
      throw std::runtime_error("IDL struct " + std::string(name) + ": member not understood: \"" + statement + "\"");
    }
    FieldDef f;
    const bool is_sequence = m[3].matched;
    f.type = idl_type(is_sequence ? m[3].str() : m[2].str());
    f.name = m[4].str();
    if (!f.name.empty() && f.name.front() == '_') {
      f.name.erase(0, 1);  // IDL escaped identifier
    }
    f.is_array = is_sequence || m[5].matched;
    if (m[5].matched) {
      f.array_size = std::stoul(m[5].str());
    }
    const std::string annotations = m[1].str();
    std::smatch d;
    if (std::regex_search(annotations, d, kDefault)) {
      f.default_value = trim(d[1].str());
    }
    def.fields.push_back(f);
  }

  if (const auto constants = block(text, "module", std::string(name) + "_Constants")) {
    static const std::regex kConst{R"(const\s+(\w+)\s+(\w+)\s*=\s*([^;]+);)"};
    for (std::sregex_iterator it(constants->begin(), constants->end(), kConst), last; it != last; ++it) {
      def.constants.push_back({idl_type((*it)[1].str()), (*it)[2].str(), trim((*it)[3].str())});
    }
  }
  return def;
}

}  // namespace evrace::msgs::test
