// The recurrent state across windows: carried within a sequence, reset (observably: the same
// results as a fresh pipeline) after a time jump, a resolution change, a seq gap; bit-identical
// results for 1 and 2 threads.
#include <gtest/gtest.h>

#include "detector_test_util.hpp"
#include "evrace/detector/detection_pipeline.hpp"
#include "evrace/detector/packet_intake.hpp"

namespace evrace::detector {
namespace {

using test::random_events;
using test::test_config;
using test::tiny_model;
constexpr events::Resolution kSensor{60, 50};

void expect_same_detections(const WindowResult& a, const WindowResult& b) {
  ASSERT_FALSE(a.outputs.empty());
  EXPECT_EQ(a.outputs, b.outputs);  // bit for bit
  ASSERT_FALSE(a.detections.empty());
  ASSERT_EQ(a.detections.size(), b.detections.size());
  for (size_t i = 0; i < a.detections.size(); ++i) {
    EXPECT_EQ(a.detections[i].x, b.detections[i].x);
    EXPECT_EQ(a.detections[i].y, b.detections[i].y);
    EXPECT_EQ(a.detections[i].w, b.detections[i].w);
    EXPECT_EQ(a.detections[i].h, b.detections[i].h);
    EXPECT_EQ(a.detections[i].score, b.detections[i].score);
  }
}

bool same_scores(const WindowResult& a, const WindowResult& b) {
  if (a.detections.size() != b.detections.size()) return false;
  for (size_t i = 0; i < a.detections.size(); ++i) {
    if (a.detections[i].score != b.detections[i].score) return false;
  }
  return a.outputs == b.outputs;
}

std::unique_ptr<DetectorModel> model_for_test(int threads = 1, const std::string& arch = "recurrent_detector") {
  auto model = tiny_model(1, threads, arch);
  test::bias_output(*model, nn::Box{16, 11, 20, 30}, 0.7);
  return model;
}

// Results of a fresh model + pipeline over `events` (one sequence).
std::vector<WindowResult> fresh_run(const std::vector<events::Event>& ev, events::Resolution sensor,
                                    int threads = 1) {
  auto model = model_for_test(threads);
  DetectionPipeline p(*model, test_config(), 0.0);
  return p.push(ev, sensor);
}

TEST(DetectionPipeline, GivenTwoWindows_WhenStateCarried_ThenSecondDiffersFromAFreshStart) {
  // The check the reset tests rely on: the state does change the output.
  const auto ev = random_events(2000, 60, 50, 1);
  const auto carried = fresh_run(ev, kSensor);
  ASSERT_EQ(carried.size(), 2u);
  const auto second_alone = fresh_run({ev.begin() + 1000, ev.end()}, kSensor);
  ASSERT_EQ(second_alone.size(), 1u);
  ASSERT_FALSE(carried[1].detections.empty());
  EXPECT_FALSE(same_scores(carried[1], second_alone[0]));
  EXPECT_TRUE(carried[0].state_reset);
  EXPECT_FALSE(carried[1].state_reset);
}

TEST(DetectionPipeline, GivenTimeJump_WhenNextWindowRuns_ThenResultsEqualAFreshPipeline) {
  auto ev = random_events(1000, 60, 50, 2);
  const auto after = random_events(2000, 60, 50, 3, 5'000'000);  // 5 s later
  ev.insert(ev.end(), after.begin(), after.end());
  const auto results = fresh_run(ev, kSensor);
  ASSERT_EQ(results.size(), 3u);
  const auto fresh = fresh_run(after, kSensor);
  ASSERT_EQ(fresh.size(), 2u);
  EXPECT_TRUE(results[1].state_reset);
  expect_same_detections(results[1], fresh[0]);
  expect_same_detections(results[2], fresh[1]);  // and the sequence goes on from there
}

TEST(DetectionPipeline, GivenResolutionChange_WhenNextWindowRuns_ThenResultsEqualAFreshPipeline) {
  auto model = model_for_test();
  DetectionPipeline p(*model, test_config(), 0.0);
  ASSERT_EQ(p.push(random_events(1000, 60, 50, 4), kSensor).size(), 1u);
  const auto other = random_events(1000, 40, 40, 5, 1000);
  const auto r = p.push(other, {40, 40});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].state_reset);
  EXPECT_EQ(r[0].sensor, (events::Resolution{40, 40}));
  expect_same_detections(r[0], fresh_run(other, {40, 40})[0]);
}

TEST(DetectionPipeline, GivenSeqGapInPackets_WhenNextWindowRuns_ThenResultsEqualAFreshPipeline) {
  auto model = model_for_test();
  WindowInference inference(*model, events::PlaneMapping::Mode::Pad, decode_options(test_config(), 0.0));
  PacketIntake intake(1000, test_config().max_gap_ns());
  const auto ev = random_events(3000, 60, 50, 6);
  std::vector<WindowJob> jobs;
  // Packets of 250 events, seq 0..11; packet 5 is lost (events 1250..1499).
  for (uint64_t seq = 0; seq < 12; ++seq) {
    if (seq == 5) continue;
    const std::vector<events::Event> part(ev.begin() + 250 * seq, ev.begin() + 250 * (seq + 1));
    intake.on_packet(test::make_packet(part, kSensor, seq, 1'000'000), jobs);
  }
  EXPECT_EQ(intake.counters().seq_gaps, 1u);
  ASSERT_EQ(jobs.size(), 2u);  // window 0 (0..999), then the gap dropped 1000..1249, window from 1500
  EXPECT_EQ(jobs[1].first_t_ns, ev[1500].t_ns);
  EXPECT_TRUE(jobs[1].reset_before);
  inference.run(jobs[0]);
  const WindowResult after_gap = inference.run(jobs[1]);
  EXPECT_TRUE(after_gap.state_reset);
  expect_same_detections(after_gap, fresh_run({ev.begin() + 1500, ev.begin() + 2500}, kSensor)[0]);
}

TEST(DetectionPipeline, GivenSameInput_WhenRunWithOneAndTwoThreads_ThenBitIdentical) {
  const auto ev = random_events(3000, 60, 50, 7);
  const auto one = fresh_run(ev, kSensor, 1);
  const auto two = fresh_run(ev, kSensor, 2);
  ASSERT_EQ(one.size(), 3u);
  ASSERT_EQ(two.size(), 3u);
  for (size_t i = 0; i < one.size(); ++i) expect_same_detections(one[i], two[i]);
}

TEST(DetectionPipeline, GivenSparseVgg_WhenRun_ThenNoStateAndWindowsIndependent) {
  auto model = model_for_test(1, "sparse_vgg");
  EXPECT_FALSE(model->recurrent());
  DetectionPipeline p(*model, test_config(), 0.0);
  const auto ev = random_events(2000, 60, 50, 8);
  const auto both = p.push(ev, kSensor);
  ASSERT_EQ(both.size(), 2u);
  auto model2 = model_for_test(1, "sparse_vgg");
  DetectionPipeline p2(*model2, test_config(), 0.0);
  const auto second = p2.push({ev.begin() + 1000, ev.end()}, kSensor);
  expect_same_detections(both[1], second[0]);
}

TEST(DetectionPipeline, GivenReset_WhenPushedAgain_ThenLikeFresh) {
  auto model = model_for_test();
  DetectionPipeline p(*model, test_config(), 0.0);
  const auto ev = random_events(1000, 60, 50, 9);
  const auto first = p.push(ev, kSensor);
  p.reset();
  auto shifted = random_events(1000, 60, 50, 9, 1000);
  const auto again = p.push(shifted, kSensor);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_TRUE(again[0].state_reset);
  expect_same_detections(again[0], first[0]);  // same pixels, same fresh state
}

}  // namespace
}  // namespace evrace::detector
