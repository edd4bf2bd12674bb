// Prophesee .dat reading and writing.
#include <gtest/gtest.h>

#include "evrace/events/files.hpp"
#include "test_file_support.hpp"

namespace evrace::events::test {
namespace {

std::string dat_header(const std::string& lines, uint8_t type = 0, uint8_t size = 8) {
  std::string s = lines;
  s += static_cast<char>(type);
  s += static_cast<char>(size);
  return s;
}

void put_record(std::string& s, uint32_t t_us, uint32_t x, uint32_t y, uint32_t p) {
  put_u32(s, t_us);
  put_u32(s, x | y << 14 | p << 28);
}

TEST(DatFile, GivenEvents_WhenWrittenAndReadBack_ThenIdenticalWithResolution) {
  const auto path = scratch("rec_td.dat");
  const auto events = make_events(5000, 240, 180);
  auto writer = open_writer(path, {240, 180});
  writer->write(events);
  writer->close();
  writer->close();  // idempotent

  auto reader = open_reader(path);
  EXPECT_EQ(reader->info().format, FileFormat::Dat);
  EXPECT_EQ(reader->info().resolution, (Resolution{240, 180}));
  EXPECT_EQ(reader->info().header.size(), 4u);
  EXPECT_EQ(reader->info().header[2], "Height 180");
  EXPECT_EQ(reader->info().header[3], "Width 240");
  const auto back = read_all(*reader);
  EXPECT_EQ(back, events);
  EXPECT_EQ(reader->stats().events, events.size());
  EXPECT_EQ(reader->bytes_read(), std::filesystem::file_size(path));
  EXPECT_EQ(reader->info().data_offset + 8 * events.size(), std::filesystem::file_size(path));
}

TEST(DatFile, GivenManyEvents_WhenReadInSmallChunksAcrossBlocks_ThenSameEventsAsOneRead) {
  const auto path = scratch("big.dat");
  const auto events = make_events(300000, 640, 480);  // 2.4 MB: crosses the 1 MiB read blocks
  auto writer = open_writer(path, {640, 480});
  writer->write(std::span<const Event>(events).first(100000));
  writer->write(std::span<const Event>(events).subspan(100000));
  writer->close();
  EXPECT_EQ(read_file(path, 7777), events);
}

TEST(DatFile, GivenUnknownResolution_WhenWritten_ThenNoHeightWidthAndResolutionUnknown) {
  const auto path = scratch("nores.dat");
  auto writer = open_writer(path, {});
  writer->write(make_events(10, 5000, 5000));
  writer->close();
  auto reader = open_reader(path);
  EXPECT_FALSE(reader->info().resolution.known());
  for (const auto& line : reader->info().header) EXPECT_EQ(line.find("Width"), std::string::npos);
  EXPECT_EQ(read_all(*reader).size(), 10u);
}

TEST(DatFile, GivenWrittenFile_WhenBytesInspected_ThenGen1LayoutAndDeterministic) {
  const auto a = scratch("a.dat");
  const auto b = scratch("b.dat");
  const std::vector<Event> events = {{7000, 3, 5, 1}, {8000, 200, 100, 0}};
  for (const auto& path : {a, b}) {
    auto writer = open_writer(path, {240, 180});
    writer->write(events);
    writer->close();
  }
  const std::string bytes = read_bytes(a);
  EXPECT_EQ(bytes, read_bytes(b));
  std::string expected = dat_header("% Data file containing Event2D events.\n% Version 2\n% Height 180\n% Width 240\n");
  put_record(expected, 7, 3, 5, 1);
  put_record(expected, 8, 200, 100, 0);
  EXPECT_EQ(bytes, expected);
}

TEST(DatFile, GivenSubMicrosecondTimes_WhenWritten_ThenTruncatedToMicroseconds) {
  const auto path = scratch("subus.dat");
  auto writer = open_writer(path, {});
  writer->write(std::vector<Event>{{1999, 1, 1, 1}});
  writer->close();
  EXPECT_EQ(read_file(path).at(0).t_ns, 1000);
}

TEST(DatFile, GivenEventsOutsideDeclaredResolution_WhenRead_ThenDroppedAndCounted) {
  const auto path = scratch("range.dat");
  std::string s = dat_header("% Height 10\n% Width 20\n");
  put_record(s, 1, 19, 9, 1);
  put_record(s, 2, 20, 0, 1);  // x out of range
  put_record(s, 3, 0, 10, 0);  // y out of range
  put_record(s, 4, 0, 0, 0);
  write_bytes(path, s);
  auto reader = open_reader(path);
  const auto events = read_all(*reader);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].t_ns, 4000);
  EXPECT_EQ(reader->stats().out_of_range, 2u);
  EXPECT_EQ(reader->stats().events, 2u);
}

TEST(DatFile, GivenTimeGoingBackwards_WhenRead_ThenDroppedAndCounted) {
  const auto path = scratch("back.dat");
  std::string s = dat_header("% Version 2\n");
  put_record(s, 10, 1, 1, 1);
  put_record(s, 5, 1, 1, 1);  // backwards
  put_record(s, 10, 2, 2, 0);  // equal time is fine
  put_record(s, 11, 3, 3, 0);
  write_bytes(path, s);
  auto reader = open_reader(path);
  EXPECT_EQ(read_all(*reader).size(), 3u);
  EXPECT_EQ(reader->stats().time_backwards, 1u);
}

TEST(DatFile, GivenPolarityBitsBeyondOne_WhenRead_ThenCountedAsBadRecords) {
  const auto path = scratch("pol.dat");
  std::string s = dat_header("% Version 2\n");
  put_record(s, 1, 1, 1, 1);
  put_record(s, 2, 1, 1, 5);
  write_bytes(path, s);
  auto reader = open_reader(path);
  EXPECT_EQ(read_all(*reader).size(), 1u);
  EXPECT_EQ(reader->stats().bad_records, 1u);
}

TEST(DatFile, GivenTruncatedFinalRecord_WhenRead_ThenFormatErrorNamesFileAndOffset) {
  const auto path = scratch("cut.dat");
  std::string s = dat_header("% Version 2\n");  // 12 header bytes + 2 = records start at 14
  put_record(s, 1, 1, 1, 1);
  s += "abc";
  write_bytes(path, s);
  auto reader = open_reader(path);
  std::vector<Event> out;
  expect_format_error([&] { while (reader->read(out, 100)) {} },
                      {path.string(), "truncated record at offset 22", "3 trailing bytes"});
}

TEST(DatFile, GivenWrongEventSize_WhenOpened_ThenFormatErrorNamesOffsetAndValue) {
  const auto path = scratch("size.dat");
  write_bytes(path, dat_header("% Version 2\n", 0, 4));
  expect_format_error([&] { open_reader(path); }, {path.string(), "offset 13", "event size 4"});
}

TEST(DatFile, GivenUnsupportedEventType_WhenOpened_ThenFormatErrorNamesTheType) {
  const auto path = scratch("type.dat");
  write_bytes(path, dat_header("% Version 2\n", 3, 8));
  expect_format_error([&] { open_reader(path); }, {path.string(), "offset 12", "event type 3"});
}

TEST(DatFile, GivenHeaderOnly_WhenOpened_ThenFormatErrorSaysTypeBytesMissing) {
  const auto path = scratch("hdr.dat");
  write_bytes(path, "% Version 2\n");
  expect_format_error([&] { open_reader(path); }, {path.string(), "before the event type and size bytes"});
}

TEST(DatFile, GivenBadHeightValue_WhenOpened_ThenFormatErrorNamesKeyAndValue) {
  const auto path = scratch("height.dat");
  write_bytes(path, dat_header("% Height 18o\n% Width 240\n"));
  expect_format_error([&] { open_reader(path); }, {path.string(), "Height 18o"});
}

TEST(DatFile, GivenHeaderLineWithoutEnd_WhenOpened_ThenFormatError) {
  const auto path = scratch("unterminated.dat");
  write_bytes(path, "% Version 2");
  expect_format_error([&] { open_reader(path); }, {path.string(), "inside the header line"});
}

TEST(DatFile, GivenEventOutsideResolution_WhenWritten_ThenFormatErrorNamesEvent) {
  const auto path = scratch("w.dat");
  auto writer = open_writer(path, {240, 180});
  const std::vector<Event> events = {{1000, 1, 1, 1}, {2000, 240, 1, 1}};
  expect_format_error([&] { writer->write(events); }, {path.string(), "event #1", "x 240", "240x180"});
}

TEST(DatFile, GivenBadEventMidSpan_WhenWriteFailsAndFileClosed_ThenOnlyEarlierEventsInFile) {
  const auto path = scratch("partial.dat");
  auto writer = open_writer(path, {240, 180});
  auto events = make_events(100, 240, 180);
  events[60].x = 500;
  EXPECT_THROW(writer->write(events), FormatError);
  writer->close();
  const auto back = read_file(path);
  ASSERT_EQ(back.size(), 60u);
  EXPECT_EQ(back.back(), events[59]);
}

TEST(DatFile, GivenTimeGoingBackwards_WhenWritten_ThenFormatError) {
  const auto path = scratch("wb.dat");
  auto writer = open_writer(path, {});
  const std::vector<Event> events = {{5000, 1, 1, 1}, {4000, 1, 1, 1}};
  expect_format_error([&] { writer->write(events); }, {path.string(), "event #1", "4000 ns goes backwards"});
}

TEST(DatFile, GivenTimeBeyond32BitMicroseconds_WhenWritten_ThenFormatError) {
  const auto path = scratch("wt.dat");
  auto writer = open_writer(path, {});
  const std::vector<Event> events = {{int64_t{1} << 45, 1, 1, 1}};
  expect_format_error([&] { writer->write(events); }, {path.string(), "event #0", "32-bit microsecond"});
}

// Conformance: the N-CARS sample recorded by an ATIS sensor (Prophesee Event2D, 2017).
// Expected values were derived once with an independent Python 3 script that reads the file by
// the SPEC.md layout (header lines, 2 bytes, then struct.unpack('<II') per 8-byte record; x = bits
// 0-13, y = bits 14-27, p = bit 28): 2009 records, no trailing bytes, x 0..77, y 0..41, 1350 ON,
// t 0..99952 us, no time going backwards, no bits above 28 set.
TEST(DatFileConformance, GivenNcarsSample_WhenRead_ThenMatchesIndependentDecode) {
  const std::filesystem::path path = std::filesystem::path(EVRACE_SHARED_DATA_DIR) / "real" / "ncars_sample.dat";
  // Skip only outside this workplace (no shared folder); a missing file inside it is a failure.
  if (!std::filesystem::is_directory(path.parent_path())) GTEST_SKIP() << "shared data folder not found: " << path.parent_path();
  ASSERT_TRUE(std::filesystem::exists(path)) << "shared recording missing: " << path;
  auto reader = open_reader(path);
  const auto& info = reader->info();
  EXPECT_EQ(info.format, FileFormat::Dat);
  ASSERT_EQ(info.header.size(), 3u);
  EXPECT_EQ(info.header[0], "Data file containing N9Chronocam7Event2dE events.");
  EXPECT_EQ(info.header[1], "Version 2");
  EXPECT_EQ(info.header[2], "Date 2017-10-31 11:29:21");
  EXPECT_FALSE(info.resolution.known());  // no Height/Width lines in this 2017 file
  const auto events = read_all(*reader, 500);
  ASSERT_EQ(events.size(), 2009u);
  uint16_t max_x = 0, max_y = 0;
  size_t on = 0;
  for (const auto& e : events) {
    max_x = std::max(max_x, e.x);
    max_y = std::max(max_y, e.y);
    on += e.p;
  }
  EXPECT_EQ(max_x, 77);
  EXPECT_EQ(max_y, 41);
  EXPECT_EQ(on, 1350u);
  EXPECT_EQ(events.front(), (Event{0, 25, 8, 0}));
  EXPECT_EQ(events.back().t_ns, 99952000);
  EXPECT_EQ(reader->stats().time_backwards + reader->stats().bad_records + reader->stats().out_of_range, 0u);
}

}  // namespace
}  // namespace evrace::events::test
