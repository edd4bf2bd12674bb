// Prophesee .raw reading: EVT 2.0 (decoded here) and EVT 3.0 (through the codec's evt3 decoder).
#include <gtest/gtest.h>

#include "evrace/events/files.hpp"
#include "test_file_support.hpp"

namespace evrace::events::test {
namespace {

uint32_t evt2_time_high(uint64_t t_us) { return 0x8u << 28 | static_cast<uint32_t>((t_us >> 6) & 0x0FFFFFFF); }
uint32_t evt2_cd(uint64_t t_us, uint32_t x, uint32_t y, uint32_t p) {
  return p << 28 | static_cast<uint32_t>(t_us & 0x3F) << 22 | x << 11 | y;
}

// An EVT 2.0 stream as a camera emits it: a TIME_HIGH word whenever the high bits change.
std::string evt2_words(const std::vector<Event>& events) {
  std::string s;
  uint64_t last_high = UINT64_MAX;
  for (const auto& e : events) {
    const auto t_us = static_cast<uint64_t>(e.t_ns / 1000);
    if ((t_us >> 6) != last_high) {
      put_u32(s, evt2_time_high(t_us));
      last_high = t_us >> 6;
    }
    put_u32(s, evt2_cd(t_us, e.x, e.y, e.p));
  }
  return s;
}

TEST(RawEvt2File, GivenEncodedEvents_WhenRead_ThenSameEventsAndGeometryFromHeader) {
  const auto path = scratch("rec.raw");
  const auto events = make_events(400000, 640, 480, 7000);  // > 1 MiB of words
  write_bytes(path, "% date 2024\n% format EVT2;height=480;width=640\n% end\n" + evt2_words(events));
  auto reader = open_reader(path);
  EXPECT_EQ(reader->info().format, FileFormat::RawEvt2);
  EXPECT_EQ(reader->info().resolution, (Resolution{640, 480}));
  EXPECT_EQ(reader->info().header.size(), 2u);  // "% end" closes the header, not a line of it
  EXPECT_EQ(read_all(*reader, 3333), events);
  EXPECT_EQ(reader->bytes_read(), std::filesystem::file_size(path));
}

TEST(RawEvt2File, GivenSpecialWords_WhenRead_ThenTriggersCountedOthersIgnoredUnknownCounted) {
  const auto path = scratch("words.raw");
  std::string s = "% evt 2.0\n% geometry 320x240\n";
  put_u32(s, evt2_cd(1, 1, 1, 1));       // before any TIME_HIGH: time unknown
  put_u32(s, evt2_time_high(128));
  put_u32(s, evt2_cd(130, 10, 20, 1));   // t = 128 + 2
  put_u32(s, 0xAu << 28 | 1);            // EXT_TRIGGER
  put_u32(s, 0xEu << 28);                // OTHERS
  put_u32(s, 0x5u << 28);                // not an EVT 2.0 type
  put_u32(s, evt2_cd(131, 319, 239, 0));
  put_u32(s, evt2_cd(131, 320, 0, 0));   // outside the declared geometry
  put_u32(s, evt2_time_high(64));        // time jumps back
  put_u32(s, evt2_cd(64, 1, 1, 0));
  write_bytes(path, s);
  auto reader = open_reader(path);
  EXPECT_EQ(reader->info().resolution, (Resolution{320, 240}));
  const auto events = read_all(*reader);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0], (Event{130000, 10, 20, 1}));
  EXPECT_EQ(events[1], (Event{131000, 319, 239, 0}));
  EXPECT_EQ(reader->stats().triggers, 1u);
  EXPECT_EQ(reader->stats().bad_records, 2u);  // the event before TIME_HIGH and the type-5 word
  EXPECT_EQ(reader->stats().out_of_range, 1u);
  EXPECT_EQ(reader->stats().time_backwards, 1u);
}

TEST(RawEvt2File, GivenStreamCutMidWord_WhenRead_ThenEventsKeptAndCutWordCounted) {
  const auto path = scratch("cut.raw");
  std::string s = "% evt 2.0\n";
  put_u32(s, evt2_time_high(0));
  put_u32(s, evt2_cd(5, 1, 2, 1));
  s += "\x01\x02";
  write_bytes(path, s);
  auto reader = open_reader(path);
  EXPECT_EQ(read_all(*reader).size(), 1u);
  EXPECT_EQ(reader->stats().bad_records, 1u);
}

TEST(RawFile, GivenUnsupportedEvtVersion_WhenOpened_ThenFormatErrorNamesIt) {
  const auto path = scratch("v4.raw");
  write_bytes(path, "% evt 4.0\n\x01\x02\x03\x04");
  expect_format_error([&] { open_reader(path); }, {path.string(), "'evt 4.0'"});
}

TEST(RawFile, GivenHeaderWithoutEncoding_WhenOpened_ThenFormatErrorSaysSo) {
  const auto path = scratch("noevt.raw");
  write_bytes(path, "% date 2024\n\x01\x02\x03\x04");
  expect_format_error([&] { open_reader(path); }, {path.string(), "no '% evt' or '% format' line"});
}

TEST(RawFile, GivenBadGeometry_WhenOpened_ThenFormatErrorNamesLine) {
  const auto path = scratch("geom.raw");
  write_bytes(path, "% evt 2.0\n% geometry 640by480\n");
  expect_format_error([&] { open_reader(path); }, {path.string(), "geometry 640by480"});
}

TEST(RawFile, GivenNoHeaderAtAll_WhenOpened_ThenFormatErrorShowsFirstBytes) {
  const auto path = scratch("bare.raw");
  write_bytes(path, std::string("\x70\x50\x00\x80", 4));
  expect_format_error([&] { open_reader(path); }, {path.string(), "without a '% ' header", "70 50 00 80"});
}

// EVT 3.0 words built by hand from the Prophesee EVT 3.0 layout (INTEROP.md), independent of
// the encoder: TIME_HIGH 0x8, TIME_LOW 0x6, ADDR_Y 0x0, ADDR_X 0x2, VECT_BASE_X 0x3, VECT_12 0x4.
TEST(RawEvt3File, GivenHandBuiltWords_WhenRead_ThenEventsDecoded) {
  const auto path = scratch("rec3.raw");
  std::string s = "% evt 3.0\n% format EVT3;height=720;width=1280\n% end\n";
  const uint32_t t_us = 0x12345;  // high 12 bits 0x12, low 12 bits 0x345
  put_u16(s, static_cast<uint16_t>(0x8000 | (t_us >> 12)));
  put_u16(s, static_cast<uint16_t>(0x6000 | (t_us & 0xFFF)));
  put_u16(s, 0x0000 | 100);                      // y = 100
  put_u16(s, 0x2000 | 1 << 11 | 200);            // x = 200, ON
  put_u16(s, 0x3000 | 0 << 11 | 300);            // vector base x = 300, OFF
  put_u16(s, 0x4000 | 0x005);                    // mask bits 0 and 2: x = 300, 302
  write_bytes(path, s);
  auto reader = open_reader(path);
  EXPECT_EQ(reader->info().format, FileFormat::RawEvt3);
  EXPECT_EQ(reader->info().resolution, (Resolution{1280, 720}));
  const auto events = read_all(*reader);
  ASSERT_EQ(events.size(), 3u);
  const int64_t t_ns = int64_t{t_us} * 1000;
  EXPECT_EQ(events[0], (Event{t_ns, 200, 100, 1}));
  EXPECT_EQ(events[1], (Event{t_ns, 300, 100, 0}));
  EXPECT_EQ(events[2], (Event{t_ns, 302, 100, 0}));
}

TEST(RawEvt3File, GivenOddTrailingByte_WhenRead_ThenEventsKeptAndByteCounted) {
  const auto path = scratch("odd3.raw");
  std::string s = "% evt 3.0\n";
  put_u16(s, 0x8000);
  put_u16(s, 0x6000 | 7);
  put_u16(s, 0x0000 | 1);
  put_u16(s, 0x2000 | 2);
  s += '\x01';
  write_bytes(path, s);
  auto reader = open_reader(path);
  const auto events = read_all(*reader);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0], (Event{7000, 2, 1, 0}));
  EXPECT_GE(reader->stats().bad_records, 1u);
}

TEST(RawEvt3File, GivenEventsBeforeFirstTimeHigh_WhenRead_ThenDroppedAndCounted) {
  const auto path = scratch("notime3.raw");
  std::string s = "% evt 3.0\n";
  put_u16(s, 0x0000 | 4);        // ADDR_Y
  put_u16(s, 0x2000 | 9);        // ADDR_X: no time known yet
  put_u16(s, 0x8000 | 1);        // TIME_HIGH: t = 4096 us
  put_u16(s, 0x6000);            // TIME_LOW 0
  put_u16(s, 0x2000 | 1 << 11 | 8);
  write_bytes(path, s);
  auto reader = open_reader(path);
  const auto events = read_all(*reader);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0], (Event{4096000, 8, 4, 1}));
  EXPECT_EQ(reader->stats().bad_records, 1u);
}

// Conformance: a real Prophesee Gen3 (640x480) EVT 2.0 recording. Expected values were derived
// once with an independent Python 3 script (struct.unpack('<I') per 32-bit word after the "% "
// lines; type = w >> 28; TIME_HIGH sets t bits 6-33 from w & 0x0FFFFFFF; CD t low bits from
// w >> 22 & 0x3F, x = w >> 11 & 0x7FF, y = w & 0x7FF): 164 header bytes (7 lines), 3126 TIME_HIGH
// words, 367855 ON + 171626 OFF = 539481 events, no other word types, x 60..599, y 18..475,
// t 1317888..1367888 us, time never goes backwards. The header has no geometry line; the
// plugin name hal_plugin_gen3_fx3 gives the Gen3 640x480 array.
TEST(RawEvt2Conformance, GivenExpelliarmusSample_WhenRead_ThenMatchesIndependentDecode) {
  const std::filesystem::path path = std::filesystem::path(EVRACE_SHARED_DATA_DIR) / "real" / "evt2_sample.raw";
  // Skip only outside this workplace (no shared folder); a missing file inside it is a failure.
  if (!std::filesystem::is_directory(path.parent_path())) GTEST_SKIP() << "shared data folder not found: " << path.parent_path();
  ASSERT_TRUE(std::filesystem::exists(path)) << "shared recording missing: " << path;
  auto reader = open_reader(path);
  EXPECT_EQ(reader->info().format, FileFormat::RawEvt2);
  EXPECT_EQ(reader->info().resolution, (Resolution{640, 480}));
  EXPECT_EQ(reader->info().data_offset, 164u);
  EXPECT_EQ(reader->info().header.size(), 7u);
  EXPECT_EQ(reader->info().header.back(), "evt 2.0");
  const auto events = read_all(*reader, 65536);
  ASSERT_EQ(events.size(), 539481u);
  size_t on = 0;
  uint16_t min_x = UINT16_MAX, max_x = 0, min_y = UINT16_MAX, max_y = 0;
  for (const auto& e : events) {
    on += e.p;
    min_x = std::min(min_x, e.x);
    max_x = std::max(max_x, e.x);
    min_y = std::min(min_y, e.y);
    max_y = std::max(max_y, e.y);
  }
  EXPECT_EQ(on, 367855u);
  EXPECT_EQ(min_x, 60);
  EXPECT_EQ(max_x, 599);
  EXPECT_EQ(min_y, 18);
  EXPECT_EQ(max_y, 475);
  EXPECT_EQ(events.front().t_ns, 1317888000);
  EXPECT_EQ(events.back().t_ns, 1367888000);
  const auto& stats = reader->stats();
  EXPECT_EQ(stats.out_of_range + stats.time_backwards + stats.bad_records + stats.triggers, 0u);
}

}  // namespace
}  // namespace evrace::events::test
