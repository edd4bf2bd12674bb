#pragma once
// ROS 2 names: resolution against a namespace and node name, validation, remapping, and the DDS
// topic name ("rt" + the ROS name) that ROS 2 peers expect.
//
//   TopicNames names("driver", "/drone1", {"events:=/cam0/events"});
//   names.resolve("events")      -> "/cam0/events"   (remapped)
//   names.resolve("status")      -> "/drone1/status" (relative)
//   names.resolve("~/stats")     -> "/drone1/driver/stats" (private)
//   names.dds_topic("/x")        -> "rt/x"

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace evrace::core {

class TopicNameError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Throws TopicNameError naming the bad name and the broken rule.
// A topic name: non-empty; characters [A-Za-z0-9_/] plus a leading "~" only as "~" or "~/...";
// no "//", no trailing "/"; no token starts with a digit.
void validate_topic_name(std::string_view name);
// A namespace: absolute ("/" or "/a/b"), same characters, no trailing "/" except the root.
void validate_namespace(std::string_view ns);
// A node name: [A-Za-z_][A-Za-z0-9_]*.
void validate_node_name(std::string_view node);

// The DDS topic for an absolute ROS name: "/a/b" -> "rt/a/b".
std::string to_dds_topic(std::string_view ros_name);

class TopicNames {
 public:
  // remaps: "from:=to"; both sides are resolved like topic names before matching.
  explicit TopicNames(std::string node_name, std::string ns = "/",
                      const std::vector<std::string>& remaps = {});

  // Fully qualified ROS name after remapping.
  std::string resolve(std::string_view name) const;
  // The same without remapping (what `from` of a rule is compared with).
  std::string expand(std::string_view name) const;
  std::string dds_topic(std::string_view name) const { return to_dds_topic(resolve(name)); }

  const std::string& node_name() const { return node_; }
  const std::string& ns() const { return ns_; }

 private:
  std::string node_;
  std::string ns_;
  std::vector<std::pair<std::string, std::string>> remaps_;  // expanded from -> expanded to
};

}  // namespace evrace::core
