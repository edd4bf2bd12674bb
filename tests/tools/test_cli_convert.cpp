// `evrace convert`: round trips between formats, time slices, overwrite rules and failures.
#include <fstream>

#include <gtest/gtest.h>

#include "evrace/events/boxes.hpp"
#include "evrace/events/files.hpp"
#include "test_cli_support.hpp"

namespace evrace::tools::test {
namespace {

std::filesystem::path write_dat(const std::filesystem::path& dir, const std::vector<events::Event>& events) {
  const auto path = dir / "in.dat";
  auto writer = events::open_writer(path, {240, 180});
  writer->write(events);
  writer->close();
  return path;
}

TEST(CliConvert, GivenDat_WhenConvertedToTextAndBack_ThenSameEvents) {
  const auto dir = scratch_dir();
  const auto events = sample_events(3000, 240, 180);
  const auto dat = write_dat(dir, events);
  auto r = run_evrace({"convert", dat.string(), (dir / "out.txt").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "3000 events written (dat -> text)")) << r.out;
  EXPECT_EQ(read_events(dir / "out.txt"), events);
  r = run_evrace({"convert", "--resolution", "240x180", (dir / "out.txt").string(), (dir / "back.dat").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_events(dir / "back.dat"), events);
  EXPECT_EQ(events::open_reader(dir / "back.dat")->info().resolution, (events::Resolution{240, 180}));
  EXPECT_FALSE(std::filesystem::exists(dir / "back.partial.dat"));
}

TEST(CliConvert, GivenStartAndDuration_WhenConverted_ThenOnlyThatSlice) {
  const auto dir = scratch_dir();
  const auto events = sample_events(1000, 240, 180);  // t = 10, 13, 16, ... us
  const auto dat = write_dat(dir, events);
  const auto r = run_evrace({"convert", "--start-us", "100", "--duration-us", "300", dat.string(),
                             (dir / "slice.dat").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<events::Event> expected;
  for (const auto& e : events) {
    if (e.t_ns >= 100000 && e.t_ns < 400000) expected.push_back(e);
  }
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(read_events(dir / "slice.dat"), expected);
}

TEST(CliConvert, GivenExistingOutput_WhenConvertedWithoutForce_ThenRefusedAndUntouched) {
  const auto dir = scratch_dir();
  const auto dat = write_dat(dir, sample_events(10, 240, 180));
  const auto out = dir / "out.txt";
  std::ofstream(out) << "keep me\n";
  auto r = run_evrace({"convert", dat.string(), out.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, out.string() + ": exists (use --force to overwrite)")) << r.err;
  std::ifstream f(out);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "keep me");
  r = run_evrace({"convert", "--force", dat.string(), out.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_events(out).size(), 10u);
}

TEST(CliConvert, GivenSameInputAndOutput_WhenForced_ThenRefused) {
  const auto dir = scratch_dir();
  const auto dat = write_dat(dir, sample_events(10, 240, 180));
  const auto r = run_evrace({"convert", "--force", dat.string(), dat.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "same file")) << r.err;
  EXPECT_EQ(read_events(dat).size(), 10u);
}

TEST(CliConvert, GivenUnwritableExtension_WhenConverted_ThenExit1ListsFormats) {
  const auto dir = scratch_dir();
  const auto dat = write_dat(dir, sample_events(10, 240, 180));
  const auto r = run_evrace({"convert", dat.string(), (dir / "out.raw").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "cannot write extension '.raw'")) << r.err;
}

TEST(CliConvert, GivenCorruptInput_WhenConverted_ThenExit1AndNoOutputLeft) {
  const auto dir = scratch_dir();
  const auto dat = write_dat(dir, sample_events(100, 240, 180));
  std::ofstream(dat, std::ios::app | std::ios::binary) << "abcde";
  const auto out = dir / "out.txt";
  const auto r = run_evrace({"convert", dat.string(), out.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "truncated record")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / "out.partial.txt"));
}

TEST(CliConvert, GivenEventsOutsideRequestedResolution_WhenConverted_ThenExit1NamesEvent) {
  const auto dir = scratch_dir();
  const auto dat = write_dat(dir, sample_events(100, 240, 180));
  const auto r = run_evrace({"convert", "--resolution", "100x100", dat.string(), (dir / "small.dat").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "outside the resolution 100x100")) << r.err;
}

TEST(CliConvert, GivenBadResolutionText_WhenConverted_ThenExit1Explains) {
  const auto dir = scratch_dir();
  const auto dat = write_dat(dir, sample_events(10, 240, 180));
  const auto r = run_evrace({"convert", "--resolution", "240by180", dat.string(), (dir / "o.dat").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "--resolution '240by180'")) << r.err;
}

TEST(CliConvert, GivenNegativeStartOrZeroDuration_WhenConverted_ThenExit1NamesOptionAndValue) {
  const auto dir = scratch_dir();
  const auto dat = write_dat(dir, sample_events(10, 240, 180));
  auto r = run_evrace({"convert", "--start-us", "-5", dat.string(), (dir / "o.dat").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "--start-us -5")) << r.err;
  r = run_evrace({"convert", "--duration-us", "0", dat.string(), (dir / "o.dat").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "--duration-us 0")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o.dat"));
  EXPECT_FALSE(std::filesystem::exists(dir / "o.partial.dat"));
}

TEST(CliConvert, GivenBoxes_WhenConvertedNpyToNpy_ThenSameBoxes) {
  const auto dir = scratch_dir();
  const std::vector<events::Box> boxes = {{100, 1, 2, 3, 4, 0, 0.5f, 1}, {200, 5, 6, 7, 8, 0, 1, 2}};
  events::write_boxes(dir / "a_bbox.npy", boxes);
  const auto r = run_evrace({"convert", (dir / "a_bbox.npy").string(), (dir / "b_bbox.npy").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(events::read_boxes(dir / "b_bbox.npy"), boxes);
}

TEST(CliConvert, GivenHelp_WhenConvert_ThenOptionsListed) {
  const auto r = run_evrace({"convert", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(contains(r.out, "--force")) << r.out;
  EXPECT_TRUE(contains(r.out, "--start-us")) << r.out;
}

}  // namespace
}  // namespace evrace::tools::test
