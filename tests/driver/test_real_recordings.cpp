// The real recordings of shared/data played through the driver pipeline: every event the file
// reader yields comes back out of the packets unchanged, for both payload encodings.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>

#include "evrace/driver/driver_loop.hpp"
#include "evrace/driver/file_source.hpp"
#include "test_helpers.hpp"

#ifndef EVRACE_SHARED_DATA_DIR
#error "EVRACE_SHARED_DATA_DIR must be defined"
#endif

namespace evrace::driver {
namespace {

std::filesystem::path real(const char* name) {
  return std::filesystem::path(EVRACE_SHARED_DATA_DIR) / "real" / name;
}

std::vector<events::Event> read_all(EventSource& source) {
  std::vector<events::Event> all;
  std::vector<events::Event> part;
  while (source.read(part, 8192)) all.insert(all.end(), part.begin(), part.end());
  return all;
}

struct Case {
  const char* file;
  events::Resolution override_size;  // N-CARS .dat declares no size (ATIS 304x240)
  events::Encoding encoding;
};

class RealRecording : public ::testing::TestWithParam<Case> {};

TEST_P(RealRecording, GivenARealFile_WhenPlayedAsFastAsPossible_ThenDecodedPacketsEqualTheFile) {
  const Case c = GetParam();
  const auto path = real(c.file);
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << "shared recording " << path << " not present (set EVRACE_SHARED_DATA_DIR)";
  }
  FileSource reference(path, c.override_size);
  const auto expected = read_all(reference);
  ASSERT_FALSE(expected.empty());

  FileSource source(path, c.override_size);
  DriverLoopConfig config;
  config.packets.period_ns = 1'000'000;
  config.packets.encoding = c.encoding;
  config.mode = PaceMode::AsFastAsPossible;
  FakeClock clock;
  DriverLoop loop(source, config, clock);
  std::vector<Packet> packets;
  std::atomic<bool> stop{false};
  ASSERT_TRUE(loop.run([&](Packet& p, int64_t) { packets.push_back(p); }, stop));
  EXPECT_EQ(loop.counters().dropped_events.load(), 0U);
  for (size_t i = 0; i < packets.size(); ++i) ASSERT_EQ(packets[i].seq, i);

  auto decoder = events::make_decoder(c.encoding, source.resolution());
  std::vector<events::Event> decoded;
  events::DecodeStats stats;
  for (const Packet& p : packets) stats.add(decoder->decode(p.payload, p.time_base_ns, decoded));
  EXPECT_EQ(stats.bad_words + stats.out_of_range + stats.time_backwards, 0U);
  ASSERT_EQ(decoded.size(), expected.size());
  EXPECT_EQ(decoded, expected);
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, RealRecording,
    ::testing::Values(Case{"ncars_sample.dat", {304, 240}, events::Encoding::Evt3},
                      Case{"ncars_sample.dat", {304, 240}, events::Encoding::Mono},
                      Case{"evt2_sample.raw", {}, events::Encoding::Evt3},
                      Case{"evt2_sample.raw", {}, events::Encoding::Mono}),
    [](const ::testing::TestParamInfo<Case>& param_info) {
      std::string name = std::string(param_info.param.file) + "_" +
                         std::string(events::encoding_name(param_info.param.encoding));
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      return name;
    });

}  // namespace
}  // namespace evrace::driver
