#pragma once
// ROS 2 message definition texts (.msg syntax) of every evrace message type, for bag schemas
// and for peers that decode CDR from the definition (MCAP "ros2msg" encoding).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace evrace::msgs {

// The type's own .msg text ("event_camera_msgs/msg/EventPacket" or "event_camera_msgs/EventPacket"),
// or nullopt for an unknown type. "event_array_msgs/msg/EventArray" (older bags) is an alias of
// EventPacket.
std::optional<std::string_view> ros2msg_text(std::string_view ros_type);

// The complete MCAP ros2msg schema as ros2 bag writes it: the type's own text, then for each
// dependency (depth first, each sorted by name, each once) "\n", a line of 80 '=', a line
// "MSG: pkg/Type" and that type's text. Throws std::invalid_argument for an unknown type.
std::string ros2msg_schema(std::string_view ros_type);

// Every generated type, as "pkg/msg/Type", in a fixed order (aliases not included).
std::vector<std::string> ros2_type_names();

// "pkg/msg/T" (or "pkg/T") -> "pkg::msg::dds_::T_", the DDS type name ROS 2 uses.
// Throws std::invalid_argument when the name is not of that form.
std::string dds_type_name(std::string_view ros_type);

// Message types a .msg text refers to, as written with the package filled in ("pkg/Type"),
// sorted and unique; primitive types are left out. package is the text's own package.
std::vector<std::string> ros2msg_dependencies(std::string_view msg_text, std::string_view package);

}  // namespace evrace::msgs
