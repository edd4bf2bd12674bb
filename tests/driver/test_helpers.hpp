#pragma once
// Small helpers shared by the driver tests.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "evrace/driver/packetizer.hpp"
#include "evrace/events/codec.hpp"
#include "evrace/events/event.hpp"

namespace evrace::driver::test {

// Events at the given microsecond times, positions derived from the index.
inline std::vector<events::Event> events_at_us(const std::vector<int64_t>& times_us) {
  std::vector<events::Event> out;
  for (size_t i = 0; i < times_us.size(); ++i) {
    events::Event e;
    e.t_ns = times_us[i] * 1000;
    e.x = static_cast<uint16_t>(i % 240);
    e.y = static_cast<uint16_t>((i / 240) % 180);
    e.p = static_cast<uint8_t>(i % 2);
    out.push_back(e);
  }
  return out;
}

inline std::vector<events::Event> decode_all(const std::vector<Packet>& packets,
                                             events::Encoding encoding) {
  auto decoder = events::make_decoder(encoding, {240, 180});
  std::vector<events::Event> out;
  for (const Packet& p : packets) {
    decoder->decode(p.payload, p.time_base_ns, out);
  }
  return out;
}

// A fresh directory per test, removed by the destructor.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("evrace_driver_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  std::filesystem::path path_;
};

}  // namespace evrace::driver::test
