#pragma once
// Minimal parsers for the two descriptions of a type, so tests can check they agree:
// ROS 2 .msg text and the rosidl-style IDL subset used in idl/.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace evrace::msgs::test {

// Types are spelled the .msg way: primitives ("uint8", "byte", "float64", "string", ...) or
// "pkg/Type" for nested messages.
struct FieldDef {
  std::string type;
  std::string name;
  bool is_array = false;
  std::optional<std::size_t> array_size;  // fixed size; nullopt = unbounded sequence
  std::string default_value;              // "" when none
};

struct ConstantDef {
  std::string type;
  std::string name;
  std::string value;
};

struct TypeDef {
  std::vector<FieldDef> fields;
  std::vector<ConstantDef> constants;
};

// Throws std::runtime_error naming the line for anything it does not understand.
TypeDef parse_msg(std::string_view text, std::string_view package);

// The struct `name` and its `name_Constants` module from an IDL file's text.
TypeDef parse_idl(std::string_view text, std::string_view name);

}  // namespace evrace::msgs::test
