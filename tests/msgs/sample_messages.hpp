#pragma once
// One sample message per evrace message type, every field set to a non-default value, with
// its CDR bytes (via the generated PubSubType) and its field values as JSON for the node peer.
// JSON conventions: int64/uint64 as decimal strings (exact beyond 2^53), non-finite floats as
// "NaN"/"Infinity"/"-Infinity", uint8[]/byte[] as arrays of numbers.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace evrace::msgs::test {

struct TypeCase {
  std::string ros_type;  // "pkg/msg/Type"
  std::string label;     // unique file-name-safe label ("pkg__Type", plus a variant suffix)
  std::string dds_name;  // the name the generated PubSubType registers
  std::function<std::vector<std::uint8_t>()> sample_cdr;
  std::function<nlohmann::json()> sample_json;
  // Deserialise sample_cdr() and check value and re-serialised bytes; "" when all agree.
  std::function<std::string()> round_trip_error;
  // Deserialise a payload; false when the PubSubType rejects it.
  std::function<bool(const std::vector<std::uint8_t>&)> accepts;
};

// Every generated type once, in ros2_type_names() order, then extra variants (e.g. NaN setpoints).
const std::vector<TypeCase>& all_type_cases();

}  // namespace evrace::msgs::test
