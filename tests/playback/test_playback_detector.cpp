// Playback test of the detector: the driver's golden event capture played into DetectorNode
// (tiny seeded network, lossless window queue), its detections compared with the golden
// detections capture; boxes and scores within tolerances, stamps exactly (they derive from the
// replayed packet stamps, not from the host clock).
#include <unistd.h>

#include <gtest/gtest.h>

#include "bag_test_util.hpp"
#include "capture_compare.hpp"
#include "detector_chain.hpp"

namespace evrace::playback {
namespace {

using bag::test::TempDir;
const std::filesystem::path kGoldenDir(EVRACE_PLAYBACK_GOLDEN_DIR);

core::ParticipantOptions participant() {
  core::ParticipantOptions o;
  o.node_name = "playback_detector_test";
  o.domain_id = 1 + static_cast<int>((::getpid() + 61) % 230);
  o.profiles_file = EVRACE_QOS_FILE;
  return o;
}

TEST(PlaybackDetector, GivenDriverGoldenEvents_WhenDetectorReplayed_ThenDetectionsEqualGoldenWithinTolerance) {
  core::set_intraprocess_delivery(false);
  TempDir dir("pb_detector");
  const uint64_t n = record_detector_capture(kGoldenDir / "driver_synthetic_evt3", dir / "out", participant());
  core::set_intraprocess_delivery(true);
  EXPECT_GT(n, 5u);
  FieldTolerances tol;
  tol.stamp_ns = 0;
  tol.box_px = 1e-3;     // other compilers / -march builds may round differently
  tol.score_abs = 1e-4;
  const Comparison c = compare_captures(dir / "out", kGoldenDir / "detector_tiny_synthetic", tol);
  EXPECT_TRUE(c.equal) << c.first_difference;
  EXPECT_EQ(c.messages_compared, n);
}

}  // namespace
}  // namespace evrace::playback
