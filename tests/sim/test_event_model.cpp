#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "event_test_support.hpp"

namespace evrace::sim {
namespace {

using test::ideal_config;
using test::uniform_image;

constexpr uint32_t kW = 8, kH = 4;
constexpr size_t kN = kW * kH;

// Log-intensity ramp: I(t) = I0 exp(rate * t), sampled every step_ns until end_ns.
std::vector<events::Event> run_ramp(EventModel& m, double i0, double rate_per_s, int64_t step_ns,
                                    int64_t end_ns, int64_t hold_until_ns = 0) {
  std::vector<events::Event> out;
  auto image = uniform_image(kN, i0);
  m.reset(image.data(), 0);
  for (int64_t t = step_ns; t <= std::max(end_ns, hold_until_ns); t += step_ns) {
    const double tt = static_cast<double>(std::min(t, end_ns)) * 1e-9;
    image = uniform_image(kN, i0 * std::exp(rate_per_s * tt));
    m.step(image.data(), t, out);
  }
  return out;
}

std::vector<events::Event> pixel_events(const std::vector<events::Event>& ev, uint16_t x, uint16_t y) {
  std::vector<events::Event> out;
  for (const auto& e : ev) {
    if (e.x == x && e.y == y) out.push_back(e);
  }
  return out;
}

TEST(EventModel, GivenLogRampOfFourAndAHalfThresholdsThenFourOnEventsAtInterpolatedTimes) {
  EventModel m(kW, kH, ideal_config(), 1);
  // +1.1 log units over 10 ms in 1 ms samples; C = 0.25: crossings at 2.2727.. ms * k.
  const auto ev = run_ramp(m, 50, 110, 1'000'000, 10'000'000);
  ASSERT_EQ(ev.size(), 4 * kN);
  const auto px = pixel_events(ev, 3, 2);
  ASSERT_EQ(px.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(px[static_cast<size_t>(k)].p, 1);
    EXPECT_NEAR(static_cast<double>(px[static_cast<size_t>(k)].t_ns), (k + 1) * 0.25 / 110 * 1e9, 1000)
        << "event " << k;
  }
}

TEST(EventModel, GivenTheSameRampInOneSampleThenTheSameEventsSpreadOverTheInterval) {
  EventModel m(kW, kH, ideal_config(), 1);
  const auto ev = run_ramp(m, 50, 110, 10'000'000, 10'000'000);
  const auto px = pixel_events(ev, 0, 0);
  ASSERT_EQ(px.size(), 4u);
  // Linear interpolation of the log over the single interval: k * 0.25 / 1.1 * 10 ms.
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(static_cast<double>(px[static_cast<size_t>(k)].t_ns), (k + 1) * 0.25 / 1.1 * 1e7, 1000);
  }
}

TEST(EventModel, GivenDarkeningRampThenOnlyOffEvents) {
  EventModel m(kW, kH, ideal_config(), 1);
  const auto ev = run_ramp(m, 100, -110, 1'000'000, 10'000'000);
  ASSERT_EQ(ev.size(), 4 * kN);
  for (const auto& e : ev) EXPECT_EQ(e.p, 0);
}

TEST(EventModel, GivenRefractoryLongerThanTheEventSpacingThenEventsWaitAndSomeAreLost) {
  EventModelConfig c = ideal_config();
  c.refractory_s = 4e-3;
  EventModel m(kW, kH, c, 1);
  // Crossings every 2.5 ms (0.25 at 100 /s) for 10 ms, then the light holds.
  const auto ev = run_ramp(m, 50, 100, 500'000, 10'000'000, 20'000'000);
  const auto px = pixel_events(ev, 5, 1);
  ASSERT_GE(px.size(), 2u);
  EXPECT_NEAR(static_cast<double>(px[0].t_ns), 2.5e6, 1000);
  // The second crossing (5 ms) waits for the end of the refractory period (2.5 + 4 = 6.5 ms).
  EXPECT_NEAR(static_cast<double>(px[1].t_ns), 6.5e6, 1000);
  for (size_t k = 1; k < px.size(); ++k) {
    EXPECT_GE(px[k].t_ns - px[k - 1].t_ns, 4'000'000 - 1);
  }
  EXPECT_LT(px.size(), 4u);  // without refractory: 4
}

TEST(EventModel, GivenMismatchSigmaThenThresholdsSpreadAroundTheNominal) {
  EventModelConfig c = ideal_config();
  c.threshold_sigma = 0.03;
  EventModel m(100, 100, c, 9);
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < 10000; ++i) {
    sum += m.threshold_on_at(i);
    sum2 += m.threshold_on_at(i) * m.threshold_on_at(i);
  }
  const double mean = sum / 1e4, sd = std::sqrt(sum2 / 1e4 - mean * mean);
  EXPECT_NEAR(mean, 0.25, 0.002);
  EXPECT_NEAR(sd, 0.03, 0.002);
}

TEST(EventModel, GivenLinLogResponseThenLogAboveAndLinearTangentBelow) {
  EventModel m(kW, kH, ideal_config(), 1);  // lin_log_dn = 5
  EXPECT_NEAR(m.log_response(100), std::log(100.0), 1e-6);
  EXPECT_NEAR(m.log_response(5), std::log(5.0), 1e-6);
  EXPECT_NEAR(m.log_response(0), std::log(5.0) - 1.0, 1e-6);
  EXPECT_NEAR(m.log_response(2.5), std::log(5.0) - 0.5, 1e-6);
}

TEST(EventModel, GivenBrightnessStepInDimLightThenThePhotoreceptorRespondsLater) {
  EventModelConfig c = ideal_config();
  c.cutoff_hz = 300;  // bright: tau = 0.53 ms; at 1/10 of cutoff_bright_dn: 5.3 ms
  auto first_event_ns = [&](double level) {
    EventModel m(kW, kH, c, 1);
    auto image = uniform_image(kN, level);
    m.reset(image.data(), 0);
    image = uniform_image(kN, 2 * level);  // +0.69 log: 2 ON events once settled
    std::vector<events::Event> out;
    for (int64_t t = 100'000; t <= 50'000'000 && out.empty(); t += 100'000) m.step(image.data(), t, out);
    return out.empty() ? INT64_MAX : out.front().t_ns;
  };
  const int64_t bright = first_event_ns(200);
  const int64_t dim = first_event_ns(10);
  EXPECT_LT(bright, 1'000'000);
  EXPECT_GT(dim, 4 * bright);
}

TEST(EventModel, GivenSampleTimeNotIncreasingThenClearError) {
  EventModel m(kW, kH, ideal_config(), 1);
  auto image = uniform_image(kN, 50);
  m.reset(image.data(), 1000);
  std::vector<events::Event> out;
  EXPECT_THROW(m.step(image.data(), 1000, out), std::invalid_argument);
}

TEST(EventModel, GivenParameterOutOfRangeThenErrorNamesIt) {
  EventModelConfig c;
  c.threshold_on = 5;
  try {
    EventModel m(kW, kH, c, 1);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("threshold_on = 5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evrace::sim
