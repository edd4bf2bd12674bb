#include <gtest/gtest.h>

#include <fstream>

#include "evrace/driver/driver_loop.hpp"
#include "evrace/driver/file_source.hpp"
#include "evrace/events/files.hpp"
#include "test_helpers.hpp"

namespace evrace::driver {
namespace {

using test::TempDir;

std::vector<events::Event> sample_events() {
  std::vector<events::Event> out;
  for (int i = 0; i < 2500; ++i) {
    events::Event e;
    e.t_ns = int64_t{1000} * (100 + 3 * i);
    e.x = static_cast<uint16_t>((7 * i) % 240);
    e.y = static_cast<uint16_t>((11 * i) % 180);
    e.p = static_cast<uint8_t>((i / 3) % 2);
    out.push_back(e);
  }
  return out;
}

std::filesystem::path write_recording(const TempDir& dir, const std::string& name,
                                      const std::vector<events::Event>& events) {
  const auto path = dir.path() / name;
  auto writer = events::open_writer(path, {240, 180});
  writer->write(events);
  writer->close();
  return path;
}

std::vector<events::Event> read_all(EventSource& source) {
  std::vector<events::Event> all;
  std::vector<events::Event> part;
  while (source.read(part, 1000)) {
    all.insert(all.end(), part.begin(), part.end());
  }
  return all;
}

TEST(FileSource, GivenADatFile_WhenReadAndRewound_ThenTheSameEventsComeTwice) {
  TempDir dir;
  const auto events = sample_events();
  FileSource source(write_recording(dir, "gate_td.dat", events));
  EXPECT_EQ(source.resolution(), (events::Resolution{240, 180}));
  EXPECT_NE(source.name().find("gate_td.dat"), std::string::npos);
  EXPECT_EQ(read_all(source), events);
  source.rewind();
  EXPECT_EQ(read_all(source), events);
}

TEST(FileSource, GivenATextFileWithoutResolution_WhenNoSizeIsGiven_ThenFormatErrorNamesTheFile) {
  TempDir dir;
  const auto path = write_recording(dir, "events.txt", sample_events());
  try {
    FileSource source(path);
    FAIL() << "expected FormatError";
  } catch (const events::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("events.txt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sensor_width"), std::string::npos) << e.what();
  }
}

TEST(FileSource, GivenATextFileAndASmallerSize_WhenRead_ThenOutsideEventsAreDroppedAndCounted) {
  TempDir dir;
  const auto events = sample_events();
  FileSource source(write_recording(dir, "events.txt", events), {120, 90});
  const auto got = read_all(source);
  size_t inside = 0;
  for (const events::Event& e : events) {
    inside += (e.x < 120 && e.y < 90) ? 1 : 0;
  }
  EXPECT_EQ(got.size(), inside);
  EXPECT_EQ(source.dropped_out_of_range(), events.size() - inside);
  EXPECT_EQ(source.skipped_events(), events.size() - inside);
  for (const events::Event& e : got) {
    EXPECT_LT(e.x, 120);
    EXPECT_LT(e.y, 90);
  }
}

TEST(FileSource, GivenADatFileAndAConflictingSize_WhenOpened_ThenFormatError) {
  TempDir dir;
  const auto path = write_recording(dir, "gate_td.dat", sample_events());
  EXPECT_THROW(FileSource(path, {640, 480}), events::FormatError);
}

TEST(FileSource, GivenLoopOn_WhenTheDriverPlaysTheFileTwice_ThenTheSecondPassIsTheFileShifted) {
  TempDir dir;
  const auto events = sample_events();  // 100 us .. 7597 us
  FileSource source(write_recording(dir, "gate_td.dat", events));
  DriverLoopConfig config;
  config.packets.period_ns = 1'000'000;
  config.packets.encoding = events::Encoding::Mono;
  config.mode = PaceMode::AsFastAsPossible;
  config.loop = true;
  FakeClock clock;
  DriverLoop loop(source, config, clock);
  std::vector<Packet> packets;
  std::atomic<bool> stop{false};
  loop.run(
      [&](Packet& p, int64_t) {
        packets.push_back(p);
        if (packets.size() == 16) stop = true;  // 8 packets per pass
      },
      stop);
  const auto decoded = test::decode_all(packets, events::Encoding::Mono);
  ASSERT_EQ(decoded.size(), 2 * events.size());
  const int64_t shift = 8'000'000;  // 7.5 ms of data rounded up to whole 1 ms periods
  for (size_t i = 0; i < events.size(); ++i) {
    ASSERT_EQ(decoded[i], events[i]);
    events::Event shifted = events[i];
    shifted.t_ns += shift;
    ASSERT_EQ(decoded[events.size() + i], shifted) << i;
  }
  EXPECT_EQ(loop.counters().loops.load(), 2U);
}

TEST(FileSource, GivenAMissingFile_WhenOpened_ThenFormatErrorNamesIt) {
  try {
    FileSource source("/nonexistent/evrace/missing_td.dat");
    FAIL() << "expected FormatError";
  } catch (const events::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("missing_td.dat"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evrace::driver
