// ProgressBar: line content, forced/never modes, and a clean finish.
#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "progress.hpp"

namespace evrace::tools {
namespace {

std::string captured(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buffer[1024];
  size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, f)) > 0) s.append(buffer, got);
  return s;
}

TEST(ProgressBar, GivenHalfDoneBytes_WhenRendered_ThenPercentAmountsRateAndEta) {
  const auto line = ProgressBar::render("reading", 512 * 1024, 1024 * 1024, ProgressBar::Unit::Bytes, "", 2.0);
  EXPECT_NE(line.find("reading ["), std::string::npos) << line;
  EXPECT_NE(line.find(" 50% 512.0 KiB / 1.0 MiB"), std::string::npos) << line;
  EXPECT_NE(line.find("256.0 KiB/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA 0:02"), std::string::npos) << line;
  EXPECT_NE(line.find("############............"), std::string::npos) << line;
}

TEST(ProgressBar, GivenUnknownTotalItems_WhenRendered_ThenCountAndRateWithoutPercent) {
  const auto line = ProgressBar::render("driving", 2'500'000, 0, ProgressBar::Unit::Items, "events", 1.0);
  EXPECT_EQ(line.find('%'), std::string::npos) << line;
  EXPECT_NE(line.find("2.50 M events 2.50 M events/s"), std::string::npos) << line;
}

TEST(ProgressBar, GivenForcedMode_WhenUpdatedAndFinished_ThenCarriageReturnLinesAndFinalNewline) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressBar bar("job", 100, ProgressBar::Unit::Items, ProgressBar::Mode::Always, f, "steps");
    EXPECT_TRUE(bar.enabled());
    for (int i = 1; i <= 100; ++i) bar.update(static_cast<uint64_t>(i));  // throttled: few redraws
    bar.finish();
    bar.finish();  // idempotent
  }
  const std::string out = captured(f);
  std::fclose(f);
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front(), '\r');
  EXPECT_EQ(out.back(), '\n');
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1);
  EXPECT_LE(std::count(out.begin(), out.end(), '\r'), 3);  // first draw + final draw (+1 if slow)
  EXPECT_NE(out.find("100% 100 / 100 steps"), std::string::npos) << out;
}

TEST(ProgressBar, GivenNeverOrNonTerminalAuto_WhenUpdated_ThenNothingWritten) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressBar never("job", 10, ProgressBar::Unit::Bytes, ProgressBar::Mode::Never, f);
    never.update(5);
    ProgressBar automatic("job", 10, ProgressBar::Unit::Bytes, ProgressBar::Mode::Auto, f);  // a file, not a TTY
    EXPECT_FALSE(automatic.enabled());
    automatic.update(5);
  }
  EXPECT_TRUE(captured(f).empty());
  std::fclose(f);
}

TEST(ProgressMode, GivenFlags_WhenParsed_ThenNeverWinsOverForce) {
  EXPECT_EQ(progress_mode(false, false), ProgressBar::Mode::Auto);
  EXPECT_EQ(progress_mode(true, false), ProgressBar::Mode::Always);
  EXPECT_EQ(progress_mode(true, true), ProgressBar::Mode::Never);
}

}  // namespace
}  // namespace evrace::tools
