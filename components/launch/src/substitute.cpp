#include "substitute.hpp"

#include <fmt/core.h>

#include <stdexcept>

namespace evrace::launch {

const std::string* find_arg(const Args& args, const std::string& name) {
  for (const auto& [n, value] : args) {
    if (n == name) return &value;
  }
  return nullptr;
}

std::string arg_names(const Args& args) {
  std::string names;
  for (const auto& arg : args) names += (names.empty() ? "" : ", ") + arg.first;
  return names.empty() ? "none" : names;
}

std::string Substituter::apply(const std::string& text, const std::string& key) const {
  std::string result;
  size_t i = 0;
  while (i < text.size()) {
    if (text.compare(i, 3, "$${") == 0) {
      result += "${";
      i += 3;
      continue;
    }
    if (text.compare(i, 2, "${") != 0) {
      result += text[i++];
      continue;
    }
    const size_t close = text.find('}', i + 2);
    if (close == std::string::npos) {
      throw std::runtime_error(fmt::format(
          "{}: {} = '{}': process '{}': unterminated '${{' (write $${{ for a literal one)", source, key, text,
          process));
    }
    const std::string name = text.substr(i + 2, close - i - 2);
    const std::string* value = find_arg(args, name);
    if (value == nullptr) {
      throw std::runtime_error(fmt::format("{}: {} = '{}': process '{}' uses unknown arg '{}' (declared: {})", source,
                                           key, text, process, name, arg_names(args)));
    }
    result += *value;
    i = close + 1;
  }
  return result;
}

}  // namespace evrace::launch
