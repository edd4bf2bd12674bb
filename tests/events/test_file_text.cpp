// RPG text events "t x y p" (t in seconds).
#include <gtest/gtest.h>

#include "evrace/events/files.hpp"
#include "test_file_support.hpp"

namespace evrace::events::test {
namespace {

TEST(TextFile, GivenNanosecondEvents_WhenWrittenAndReadBack_ThenExact) {
  const auto path = scratch("events.txt");
  auto events = make_events(20000, 346, 260, 1);
  events.push_back({int64_t{3600} * 1'000'000'000 + 123456789, 1, 2, 1});
  auto writer = open_writer(path, {346, 260});
  writer->write(events);
  writer->close();
  auto reader = open_reader(path);
  EXPECT_EQ(reader->info().format, FileFormat::Text);
  EXPECT_EQ(read_all(*reader, 999), events);
  EXPECT_EQ(reader->bytes_read(), std::filesystem::file_size(path));
}

TEST(TextFile, GivenEvents_WhenWritten_ThenNineDecimalsPerLine) {
  const auto path = scratch("fmt.txt");
  auto writer = open_writer(path, {});
  writer->write(std::vector<Event>{{1000, 3, 4, 1}, {2'000'000'001, 5, 6, 0}});
  writer->close();
  EXPECT_EQ(read_bytes(path), "0.000001000 3 4 1\n2.000000001 5 6 0\n");
}

TEST(TextFile, GivenVariousSpellings_WhenRead_ThenTimesExactToTheMicrosecond) {
  const auto path = scratch("spell.txt");
  write_bytes(path,
              "# comment line\n"
              "240 180\n"
              "0.000001 1 2 1\n"
              "\n"
              "0.5\t3\t4\t0\r\n"
              "1 5 6 1\n"
              "1.0000015 7 8 -1\n"
              "2.5e-0 9 10 1");  // last line without newline
  auto reader = open_reader(path);
  EXPECT_EQ(reader->info().resolution, (Resolution{240, 180}));
  const auto events = read_all(*reader);
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[0], (Event{1000, 1, 2, 1}));
  EXPECT_EQ(events[1], (Event{500'000'000, 3, 4, 0}));
  EXPECT_EQ(events[2], (Event{1'000'000'000, 5, 6, 1}));
  EXPECT_EQ(events[3], (Event{1'000'001'500, 7, 8, 0}));
  EXPECT_EQ(events[4], (Event{2'500'000'000, 9, 10, 1}));
}

TEST(TextFile, GivenMalformedLine_WhenRead_ThenFormatErrorNamesFileLineAndText) {
  const auto path = scratch("bad.txt");
  write_bytes(path, "0.1 1 2 1\n0.2 1 2 1\n0.3 one 2 1\n");
  auto reader = open_reader(path);
  std::vector<Event> out;
  expect_format_error([&] { while (reader->read(out, 100)) {} },
                      {path.string() + ":3", "bad x", "'0.3 one 2 1'"});
}

TEST(TextFile, GivenWrongFieldCount_WhenRead_ThenFormatErrorCountsFields) {
  const auto path = scratch("fields.txt");
  write_bytes(path, "0.1 1 2\n");
  auto reader = open_reader(path);
  std::vector<Event> out;
  expect_format_error([&] { reader->read(out, 100); }, {path.string() + ":1", "found 3", "'0.1 1 2'"});
}

TEST(TextFile, GivenBadPolarityOrNegativeTime_WhenRead_ThenFormatError) {
  const auto pol = scratch("pol.txt");
  write_bytes(pol, "0.1 1 2 2\n");
  expect_format_error([&] { read_file(pol); }, {pol.string() + ":1", "bad polarity", "'0.1 1 2 2'"});
  const auto neg = scratch("neg.txt");
  write_bytes(neg, "-0.1 1 2 1\n");
  expect_format_error([&] { read_file(neg); }, {neg.string() + ":1", "bad time", "'-0.1 1 2 1'"});
}

TEST(TextFile, GivenTruncatedLastLine_WhenRead_ThenFormatErrorNamesTheLine) {
  const auto path = scratch("cut.txt");
  write_bytes(path, "0.1 1 2 1\n0.2 1 2 1\n0.3 1");
  expect_format_error([&] { read_file(path); }, {path.string() + ":3", "'0.3 1'"});
}

TEST(TextFile, GivenTimeBackwardsAndOutOfRange_WhenRead_ThenDroppedAndCounted) {
  const auto path = scratch("drops.txt");
  write_bytes(path, "10 10\n0.2 1 1 1\n0.1 1 1 1\n0.3 10 1 1\n0.4 9 9 0\n");
  auto reader = open_reader(path);
  EXPECT_EQ(read_all(*reader).size(), 2u);
  EXPECT_EQ(reader->stats().time_backwards, 1u);
  EXPECT_EQ(reader->stats().out_of_range, 1u);
}

TEST(TextFile, GivenBinaryGarbageWithTxtExtension_WhenRead_ThenFormatErrorNotCrash) {
  const auto path = scratch("garbage.txt");
  std::string s(10000, '\x07');
  write_bytes(path, s);
  expect_format_error([&] { read_file(path); }, {path.string() + ":1"});
}

TEST(TextFile, GivenEmptyFile_WhenRead_ThenNoEvents) {
  const auto path = scratch("empty.txt");
  write_bytes(path, "");
  EXPECT_TRUE(read_file(path).empty());
}

TEST(TextFile, GivenBadEventMidSpan_WhenWriteFailsAndFileClosed_ThenOnlyEarlierEventsInFile) {
  const auto path = scratch("partial.txt");
  auto writer = open_writer(path, {240, 180});
  auto events = make_events(100, 240, 180);
  events[70].p = 3;
  EXPECT_THROW(writer->write(events), FormatError);
  writer->close();
  const auto back = read_file(path);
  ASSERT_EQ(back.size(), 70u);
  EXPECT_EQ(back.back(), events[69]);
}

TEST(TextFile, GivenTimeGoingBackwards_WhenWritten_ThenFormatError) {
  const auto path = scratch("wb.txt");
  auto writer = open_writer(path, {});
  const std::vector<Event> events = {{5000, 1, 1, 1}, {4000, 1, 1, 1}};
  expect_format_error([&] { writer->write(events); }, {path.string(), "event #1", "goes backwards"});
}

}  // namespace
}  // namespace evrace::events::test
