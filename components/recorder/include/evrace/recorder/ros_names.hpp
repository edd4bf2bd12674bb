#pragma once
// DDS names back to ROS names, for what discovery reports (INTEROP.md): topic "rt/a/b" -> "/a/b",
// type "pkg::msg::dds_::T_" -> "pkg/msg/T". Anything else (services "rq/", "rr/", plain DDS
// topics such as ros_discovery_info, non-ROS type names) is not a ROS topic: nullopt.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace evrace::recorder {

std::optional<std::string> ros_topic_from_dds(std::string_view dds_topic);
std::optional<std::string> ros_type_from_dds(std::string_view dds_type);

// True when `topic` (a ROS name) is selected by the lists: exact names in `topics`, or any name
// under one of `namespaces` ("/fmu" selects "/fmu/out/x", not "/fmux"). Both empty: everything.
bool topic_selected(const std::string& topic, const std::vector<std::string>& topics,
                    const std::vector<std::string>& namespaces);

}  // namespace evrace::recorder
