// Line plots (evrace/viz/plot.hpp): ticks, labels, rendering and PNG output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "evrace/viz/plot.hpp"

namespace evrace::viz {
namespace {

std::filesystem::path temp_png(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("evrace_test_plot_" + name + ".png");
}

TEST(NiceTicks, GivenUnitRange_WhenTicked_ThenStepsOfPointTwoFromZeroToOne) {
  const auto ticks = nice_ticks(0.0, 1.0, 5);
  ASSERT_EQ(ticks.size(), 6u);
  for (size_t i = 0; i < ticks.size(); ++i) EXPECT_NEAR(ticks[i], 0.2 * static_cast<double>(i), 1e-12);
}

TEST(NiceTicks, GivenOddRange_WhenTicked_ThenTicksAreInsideAndEvenlySpacedByNiceStep) {
  const auto ticks = nice_ticks(3.7, 981.0, 6);
  ASSERT_GE(ticks.size(), 3u);
  EXPECT_GE(ticks.front(), 3.7);
  EXPECT_LE(ticks.back(), 981.0);
  const double step = ticks[1] - ticks[0];
  EXPECT_DOUBLE_EQ(step, 200.0);
}

TEST(NiceTicks, GivenEmptyRange_WhenTicked_ThenThrows) {
  EXPECT_THROW(nice_ticks(1.0, 1.0), std::invalid_argument);
}

TEST(TickLabel, GivenStepsOfDifferentSizes_WhenLabelled_ThenDigitsFollowTheStep) {
  EXPECT_EQ(tick_label(0.25, 0.05), "0.25");
  EXPECT_EQ(tick_label(400.0, 200.0), "400");
  EXPECT_EQ(tick_label(0.5, 0.1), "0.5");
}

TEST(LinePlot, GivenTwoSeries_WhenRendered_ThenBothColoursAppearInsideThePlotArea) {
  Series a{"loss", {0, 1, 2, 3}, {4, 3, 2, 1}};
  Series b{"val", {0, 1, 2, 3}, {1, 2, 3, 4}};
  PlotOptions o;
  o.title = "t";
  o.x_label = "step";
  o.y_label = "loss";
  const auto pixels = render_line_plot({a, b}, o);
  ASSERT_EQ(pixels.size(), static_cast<size_t>(o.width * o.height * 3));
  // Palette colours 0 (BGR 178,114,0) and 1 (0,94,213) must both be drawn.
  int first = 0, second = 0;
  for (size_t i = 0; i < pixels.size(); i += 3) {
    if (pixels[i] == 178 && pixels[i + 1] == 114 && pixels[i + 2] == 0) ++first;
    if (pixels[i] == 0 && pixels[i + 1] == 94 && pixels[i + 2] == 213) ++second;
  }
  EXPECT_GT(first, 100);
  EXPECT_GT(second, 100);
}

TEST(LinePlot, GivenSeriesWithMismatchedLengths_WhenRendered_ThenThrowsNamingTheSeries) {
  Series a{"broken", {0, 1}, {1}};
  try {
    render_line_plot({a}, {});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("broken"), std::string::npos);
  }
}

TEST(LinePlot, GivenLogAxisAndNonPositiveValues_WhenRendered_ThenTheyAreSkipped) {
  Series a{"loss", {0, 1, 2}, {10.0, 0.0, 0.1}};
  PlotOptions o;
  o.log_y = true;
  EXPECT_NO_THROW(render_line_plot({a}, o));
}

TEST(LinePlot, GivenAPath_WhenWritten_ThenAPngOfTheRequestedSizeIsRead) {
  const auto path = temp_png("write");
  Series a{"pr", {0, 0.5, 1}, {1, 0.8, 0.2}};
  PlotOptions o;
  o.width = 640;
  o.height = 400;
  write_line_plot(path, {a}, o);
  const cv::Mat image = cv::imread(path.string());
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 400);
  std::filesystem::remove(path);
}

TEST(LinePlot, GivenAnUnwritableDirectory_WhenWritten_ThenThrowsNamingThePath) {
  Series a{"pr", {0, 1}, {1, 0}};
  try {
    write_line_plot("/nonexistent_dir_evrace/plot.png", {a}, {});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_evrace/plot.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace evrace::viz
