#pragma once
// The offered_qos_profiles text that rosbag2 stores per topic (MCAP channel metadata and
// metadata.yaml): a YAML list of QoS profiles with numeric rmw enums
// (reliability 1 reliable / 2 best_effort, durability 1 transient_local / 2 volatile,
// history 1 keep_last / 2 keep_all; deadline, lifespan and lease "infinite").

#include <cstdint>
#include <string>
#include <vector>

namespace evrace::bag {

// rmw values; 0 system default, 3 unknown (what ROS 2 discovery reports for a peer's history),
// 4 best available (Iron and later) occur in real bags and are kept as they are.
enum class Reliability : int { SystemDefault = 0, Reliable = 1, BestEffort = 2, Unknown = 3, BestAvailable = 4 };
enum class Durability : int { SystemDefault = 0, TransientLocal = 1, Volatile = 2, Unknown = 3, BestAvailable = 4 };
enum class History : int { SystemDefault = 0, KeepLast = 1, KeepAll = 2, Unknown = 3 };

struct OfferedQos {
  History history = History::KeepLast;
  uint32_t depth = 10;
  Reliability reliability = Reliability::Reliable;
  Durability durability = Durability::Volatile;
};

bool operator==(const OfferedQos& a, const OfferedQos& b);

std::string offered_qos_yaml(const std::vector<OfferedQos>& profiles);

// Parses the text (an empty string is an empty list). Enum values outside the ones above, missing
// keys and non-YAML text are errors that name `where`, the key and the value.
std::vector<OfferedQos> parse_offered_qos_yaml(const std::string& yaml, const std::string& where);

}  // namespace evrace::bag
