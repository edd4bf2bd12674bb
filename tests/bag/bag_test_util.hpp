#pragma once
// Shared by the bag tests and the interop writer: a scratch folder, CDR helpers, deterministic
// sample messages of three types, and a writer of a small multi-topic MCAP capture.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "evrace/bag/mcap_types.hpp"
#include "evrace/bag/mcap_writer.hpp"

namespace evrace::bag::test {

// A fresh folder under the system temp dir, removed by the destructor.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

std::vector<uint8_t> read_bytes(const std::filesystem::path& path);
void write_bytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);

// CDR payloads (4-byte encapsulation + body) made with the generated PubSubTypes.
// i selects the values (deterministic); the events are real evt3 packets of 1 ms.
std::vector<uint8_t> event_packet_cdr(int i, int events_per_packet = 200);
std::vector<uint8_t> detections_cdr(int i);
std::vector<uint8_t> twist_cdr(int i);

inline constexpr const char* kEventsTopic = "/event_camera/events";
inline constexpr const char* kDetectionsTopic = "/detector/detections";
inline constexpr const char* kTwistTopic = "/controller/cmd_vel";

struct SampleCapture {
  uint64_t messages = 0;
  std::vector<uint64_t> per_topic;  // events, detections, twist
};

// Writes `packets` 1 ms event packets, a detection every 10th and a twist every 5th packet,
// log times from t0 = 1'700'000'000 s in ns. chunk_size small enough for several chunks.
SampleCapture write_sample_capture(const std::filesystem::path& path, Compression compression,
                                   int packets, uint64_t chunk_size_bytes = 64 * 1024);

inline constexpr uint64_t kSampleT0 = 1'700'000'000'000'000'000ull;

}  // namespace evrace::bag::test
