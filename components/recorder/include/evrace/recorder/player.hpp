#pragma once
// Plays a bag onto DDS (`evrace play`): a rosbag2 folder (mcap or sqlite3), a .mcap or a .db3.
// Every message's recorded CDR bytes are published unchanged through a raw type under the ROS
// type's DDS name, so types evrace does not know play too. Writer QoS: from the bag's
// offered_qos_profiles (reliable unless every recorded writer was best effort; the XML
// evrace_reliable_writer / evrace_sensor_writer profile adjusted to the offered durability and,
// when recorded, history depth); a topic without recorded profiles uses the XML profile named
// after the (remapped) topic, else evrace_reliable_writer.
//
// event_array_msgs/msg/EventArray (older event camera bags) has EventPacket's layout: by default
// it is published as event_camera_msgs/msg/EventPacket so evrace's driver consumers read it.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "evrace/bag/bag_reader.hpp"
#include "evrace/core/participant.hpp"

namespace eprosima::fastdds::dds {
class DataWriter;
}

namespace evrace::recorder {

struct PlayerOptions {
  double rate = 1.0;             // > 0; 2 = twice as fast
  bool afap = false;             // as fast as possible (reliable writers still block when full)
  bool loop = false;
  double start_offset_s = 0;     // skip this much log time from the bag's first message
  double duration_s = 0;         // play this much log time; 0 = to the end
  std::vector<std::string> topics;  // only these (bag names, before remapping); empty = all
  bool as_event_packet = true;   // publish EventArray as event_camera_msgs/msg/EventPacket
  double wait_for_matched_s = 0; // wait up to this long for a subscriber on every topic
};

struct PlayerCounters {
  uint64_t published = 0;
  uint64_t publish_failures = 0;  // write() refused (reliable history full past its blocking time)
  uint64_t loops = 0;
  double late_max_ms = 0;  // worst release delay behind the bag's timing
};

class Player {
 public:
  // Opens the bag and creates one writer per selected topic. Throws bag::BagError (unreadable
  // bag, unknown --topics entry), core::DdsError.
  Player(const std::filesystem::path& bag, PlayerOptions options, core::ParticipantOptions participant);
  ~Player();
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  // Plays until the end (or the duration; forever with loop) or until `stop` is set. Waits for
  // reliable writers' acknowledgments at the end (up to 5 s). Throws bag::BagError on corrupt data.
  PlayerCounters play(const std::atomic<bool>& stop);

  struct Output {
    std::string bag_topic;   // as recorded
    std::string topic;       // published (remapped) ROS name
    std::string type;        // published ROS type
    std::string profile;     // XML profile the QoS started from
    bool reliable = false;
    eprosima::fastdds::dds::DataWriter* writer = nullptr;
  };
  const std::vector<Output>& outputs() const { return outputs_; }

 private:
  bool selected(const std::string& bag_topic) const;
  void wait_for_matched();

  std::filesystem::path path_;
  PlayerOptions options_;
  std::unique_ptr<core::Participant> participant_;
  std::vector<Output> outputs_;
  std::map<std::string, size_t> output_by_topic_;  // bag topic -> outputs_ index
};

}  // namespace evrace::recorder

namespace evrace::core {
class ParamFile;
template <typename Config>
class ParamTable;
}

namespace evrace::recorder {

// Every player key with unit, range and description: what the loader checks, and the source of
// params/player.yaml and the README's table (`evrace params player`).
const core::ParamTable<PlayerOptions>& player_param_table();
// Node "player" of params/player.yaml; throws core::ParamError naming the key and value.
PlayerOptions load_player_options(core::ParamFile& file);
PlayerOptions load_player_options(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace evrace::recorder
