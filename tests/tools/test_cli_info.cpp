// `evrace info`: text and JSON output, --verbose, and clear errors for bad files.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "evrace/events/boxes.hpp"
#include "evrace/events/files.hpp"
#include "test_cli_support.hpp"

namespace evrace::tools::test {
namespace {

std::filesystem::path write_dat(const std::filesystem::path& dir, size_t n) {
  const auto path = dir / "rec_td.dat";
  auto writer = events::open_writer(path, {240, 180});
  writer->write(sample_events(n, 240, 180));
  writer->close();
  return path;
}

TEST(CliInfo, GivenDatFile_WhenInfo_ThenFormatResolutionCountsAndTimes) {
  const auto path = write_dat(scratch_dir(), 1000);
  const auto r = run_evrace({"info", path.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "format       dat")) << r.out;
  EXPECT_TRUE(contains(r.out, "resolution   240x180")) << r.out;
  EXPECT_TRUE(contains(r.out, "events       1000")) << r.out;
  EXPECT_TRUE(contains(r.out, "ON 33.4% / OFF 66.6% (334 / 666)")) << r.out;
  EXPECT_TRUE(contains(r.out, "t first      10 us")) << r.out;
  EXPECT_TRUE(contains(r.out, "t last       3007 us")) << r.out;
  EXPECT_TRUE(contains(r.out, "dropped      0")) << r.out;
  EXPECT_FALSE(contains(r.out, "Height 180"));  // header only with --verbose
  EXPECT_TRUE(r.err.empty()) << r.err;          // no progress bar on a pipe
}

TEST(CliInfo, GivenVerbose_WhenInfo_ThenHeaderLinesShown) {
  const auto path = write_dat(scratch_dir(), 10);
  const auto r = run_evrace({"info", "--verbose", path.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "% Height 180")) << r.out;
  EXPECT_TRUE(contains(r.out, "% Version 2")) << r.out;
}

TEST(CliInfo, GivenJson_WhenInfoOnTwoFiles_ThenOneObjectPerLine) {
  const auto dir = scratch_dir();
  const auto dat = write_dat(dir, 1000);
  const auto txt = dir / "events.txt";
  auto writer = events::open_writer(txt, {});
  writer->write(sample_events(5, 240, 180));
  writer->close();
  const auto r = run_evrace({"info", "--json", dat.string(), txt.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const size_t nl = r.out.find('\n');
  ASSERT_NE(nl, std::string::npos);
  const auto a = nlohmann::json::parse(r.out.substr(0, nl));
  const auto b = nlohmann::json::parse(r.out.substr(nl + 1));
  EXPECT_EQ(a["format"], "dat");
  EXPECT_EQ(a["events"], 1000);
  EXPECT_EQ(a["on"], 334);
  EXPECT_EQ(a["width"], 240);
  EXPECT_EQ(a["t_first_ns"], 10000);
  EXPECT_EQ(a["t_last_ns"], 3007000);
  EXPECT_EQ(a["dropped"]["out_of_range"], 0);
  EXPECT_NEAR(a["rate_mev_s"].get<double>(), 1000.0 / 2997e-6 * 1e-6, 1e-9);  // events / (t_last - t_first)
  EXPECT_EQ(b["format"], "text");
  EXPECT_EQ(b["events"], 5);
}

TEST(CliInfo, GivenForcedProgress_WhenInfo_ThenBarOnStderrEndsWithNewline) {
  const auto path = write_dat(scratch_dir(), 100);
  const auto r = run_evrace({"info", "--progress", path.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "scanning rec_td.dat")) << r.err;
  EXPECT_TRUE(contains(r.err, "100%")) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n');
}

TEST(CliInfo, GivenDroppedEvents_WhenInfo_ThenCountsReported) {
  const auto path = scratch_dir() / "drops.txt";
  std::ofstream(path) << "10 10\n0.2 1 1 1\n0.1 1 1 1\n0.3 10 1 1\n";
  const auto r = run_evrace({"info", "--json", path.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["events"], 1);
  EXPECT_EQ(j["dropped"]["time_backwards"], 1);
  EXPECT_EQ(j["dropped"]["out_of_range"], 1);
}

TEST(CliInfo, GivenMissingFile_WhenInfo_ThenExit1WithErrorNamingFile) {
  const auto path = scratch_dir() / "nope.dat";
  const auto r = run_evrace({"info", path.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "evrace: error: " + path.string() + ": cannot open")) << r.err;
}

TEST(CliInfo, GivenTruncatedDat_WhenInfo_ThenExit1WithOffset) {
  const auto path = write_dat(scratch_dir(), 10);
  std::ofstream(path, std::ios::app | std::ios::binary) << "xyz";
  const auto r = run_evrace({"info", path.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "truncated record at offset")) << r.err;
  EXPECT_TRUE(contains(r.err, path.string())) << r.err;
}

TEST(CliInfo, GivenUnknownFormat_WhenInfo_ThenExit1SaysUnknown) {
  const auto path = scratch_dir() / "image.png";
  std::ofstream(path, std::ios::binary) << "\x89PNG\r\n\x1a\n";
  const auto r = run_evrace({"info", path.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "unknown event file format")) << r.err;
}

TEST(CliInfo, GivenBoxesNpy_WhenInfo_ThenBoxCountTimesAndClasses) {
  const auto path = scratch_dir() / "rec_bbox.npy";
  events::write_boxes(path, std::vector<events::Box>{{100, 1, 2, 3, 4, 0, 1, 0}, {300, 1, 2, 3, 4, 0, 1, 1}});
  const auto r = run_evrace({"info", path.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "boxes        2")) << r.out;
  EXPECT_TRUE(contains(r.out, "t last       300 us")) << r.out;
  EXPECT_TRUE(contains(r.out, "class 0      2")) << r.out;
}

TEST(CliInfo, GivenHelp_WhenInfo_ThenOptionsListed) {
  const auto r = run_evrace({"info", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(contains(r.out, "--json")) << r.out;
  EXPECT_TRUE(contains(r.out, "--verbose")) << r.out;
}

TEST(CliInfo, GivenRealNcarsSample_WhenInfoJson_ThenIndependentFacts) {
  const auto path = std::filesystem::path(EVRACE_SHARED_DATA_DIR) / "real" / "ncars_sample.dat";
  // Skip only outside this workplace (no shared folder); a missing file inside it is a failure.
  if (!std::filesystem::is_directory(path.parent_path())) GTEST_SKIP() << "shared data folder not found: " << path.parent_path();
  ASSERT_TRUE(std::filesystem::exists(path)) << "shared recording missing: " << path;
  const auto r = run_evrace({"info", "--json", path.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["events"], 2009);  // see tests/events/test_file_dat.cpp for how this was derived
  EXPECT_EQ(j["on"], 1350);
  EXPECT_EQ(j["width"], 0);
}

}  // namespace
}  // namespace evrace::tools::test
