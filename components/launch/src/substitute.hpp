#pragma once
// `${name}` substitution of launch args in a process's strings (private to evrace_launch).

#include <string>
#include <utility>
#include <vector>

namespace evrace::launch {

using Args = std::vector<std::pair<std::string, std::string>>;

const std::string* find_arg(const Args& args, const std::string& name);  // nullptr if not declared
std::string arg_names(const Args& args);                                   // "a, b" or "none"

struct Substituter {
  const std::string& source;   // the file, for errors
  const std::string& process;  // the process, for errors
  const Args& args;

  // `${name}` -> the arg's value; `$${` -> a literal `${`; any other `$` is kept (for sh -c).
  // Throws std::runtime_error naming the file, the key, the process and the unknown name.
  std::string apply(const std::string& text, const std::string& key) const;
};

}  // namespace evrace::launch
