// Format detection and the errors for files that are no event recording.
#include <gtest/gtest.h>

#include "evrace/events/files.hpp"
#include "test_file_support.hpp"

namespace evrace::events::test {
namespace {

TEST(OpenReader, GivenMissingFile_WhenOpened_ThenFormatErrorNamesFile) {
  const auto path = scratch("missing.dat");
  expect_format_error([&] { open_reader(path); }, {path.string(), "cannot open"});
}

TEST(OpenReader, GivenDirectory_WhenOpened_ThenFormatError) {
  const auto path = scratch("dir.dat");
  std::filesystem::create_directories(path);
  expect_format_error([&] { open_reader(path); }, {path.string(), "directory"});
}

TEST(OpenReader, GivenBinaryWithUnknownExtension_WhenOpened_ThenFormatErrorShowsExtensionAndBytes) {
  const auto path = scratch("blob.bin");
  write_bytes(path, std::string("\x89PNG\r\n", 6));
  expect_format_error([&] { open_reader(path); },
                      {path.string(), "unknown event file format", "'.bin'", "89 50 4e 47"});
}

TEST(OpenReader, GivenDatHeaderWithOtherExtension_WhenOpened_ThenDetectedAsDat) {
  const auto path = scratch("recording.bin");
  const auto dat = scratch("x.dat");
  auto writer = open_writer(dat, {10, 10});
  writer->write(std::vector<Event>{{1000, 1, 1, 1}});
  writer->close();
  std::filesystem::copy_file(dat, path);
  EXPECT_EQ(open_reader(path)->info().format, FileFormat::Dat);
}

TEST(OpenReader, GivenPercentHeaderThatIsNeitherDatNorRaw_WhenOpened_ThenFormatError) {
  const auto path = scratch("notes.log");
  write_bytes(path, "% hello\n% world\n");
  expect_format_error([&] { open_reader(path); }, {path.string(), "unknown event file format", "'.log'"});
}

TEST(OpenReader, GivenTextWithoutExtension_WhenOpened_ThenDetectedAsText) {
  const auto path = scratch("events");
  write_bytes(path, "0.1 1 2 1\n");
  EXPECT_EQ(open_reader(path)->info().format, FileFormat::Text);
}

TEST(OpenWriter, GivenUnwritableExtension_WhenOpened_ThenFormatErrorListsWritableFormats) {
  const auto path = scratch("out.raw");
  expect_format_error([&] { open_writer(path, {}); }, {path.string(), "'.raw'", ".dat and .txt"});
  EXPECT_FALSE(writable_format(path).has_value());
  EXPECT_EQ(writable_format("a/b.DAT"), FileFormat::Dat);
  EXPECT_EQ(writable_format("a/b.txt"), FileFormat::Text);
}

TEST(OpenWriter, GivenMissingDirectory_WhenOpened_ThenFormatErrorNamesPath) {
  const auto path = scratch("nodir") / "x" / "out.dat";
  expect_format_error([&] { open_writer(path, {}); }, {path.string(), "cannot create"});
}

TEST(FormatName, GivenEachFormat_WhenNamed_ThenStableNames) {
  EXPECT_EQ(format_name(FileFormat::Dat), "dat");
  EXPECT_EQ(format_name(FileFormat::RawEvt2), "raw-evt2");
  EXPECT_EQ(format_name(FileFormat::RawEvt3), "raw-evt3");
  EXPECT_EQ(format_name(FileFormat::Text), "text");
}

}  // namespace
}  // namespace evrace::events::test
