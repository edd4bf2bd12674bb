#pragma once
// Helpers for the recording-file tests: scratch files and error-message checks.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "evrace/events/event.hpp"
#include "evrace/events/files.hpp"

namespace evrace::events::test {

// A fresh path in the gtest temp dir, unique per test.
inline std::filesystem::path scratch(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::path(::testing::TempDir()) /
             (std::string("evrace_files_") + info->test_suite_name() + "_" + info->name());
  std::filesystem::create_directories(dir);
  auto path = dir / name;
  std::filesystem::remove(path);
  return path;
}

inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

inline void put_u32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
}

inline void put_u16(std::string& s, uint16_t v) {
  s += static_cast<char>(v & 0xFF);
  s += static_cast<char>(v >> 8);
}

// Runs fn, expects a FormatError whose message contains every fragment.
inline void expect_format_error(const std::function<void()>& fn, std::initializer_list<std::string> fragments) {
  try {
    fn();
    ADD_FAILURE() << "expected a FormatError";
  } catch (const FormatError& e) {
    const std::string message = e.what();
    for (const auto& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos) << "message '" << message << "' lacks '" << fragment << "'";
    }
  }
}

inline std::vector<Event> read_all(EventReader& reader, size_t chunk = 100000) {
  std::vector<Event> all;
  std::vector<Event> part;
  while (reader.read(part, chunk)) {
    EXPECT_LE(part.size(), chunk);
    all.insert(all.end(), part.begin(), part.end());
  }
  EXPECT_TRUE(part.empty());
  return all;
}

inline std::vector<Event> read_file(const std::filesystem::path& path, size_t chunk = 100000) {
  auto reader = open_reader(path);
  return read_all(*reader, chunk);
}

// Deterministic events, non-decreasing time in whole microseconds, inside width x height.
inline std::vector<Event> make_events(size_t n, uint32_t width, uint32_t height, int64_t step_ns = 1000) {
  std::vector<Event> events(n);
  uint64_t state = 12345;
  int64_t t = 5000;
  for (size_t i = 0; i < n; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    t += static_cast<int64_t>((state >> 60) % 3) * step_ns;
    events[i].t_ns = t;
    events[i].x = static_cast<uint16_t>((state >> 20) % width);
    events[i].y = static_cast<uint16_t>((state >> 40) % height);
    events[i].p = static_cast<uint8_t>((state >> 33) & 1);
  }
  return events;
}

}  // namespace evrace::events::test
