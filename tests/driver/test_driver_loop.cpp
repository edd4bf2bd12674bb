#include <gtest/gtest.h>

#include "evrace/driver/driver_loop.hpp"
#include "evrace/driver/synthetic_source.hpp"
#include "test_helpers.hpp"

namespace evrace::driver {
namespace {

// An in-memory source, to test the loop without files.
class VectorSource : public EventSource {
 public:
  explicit VectorSource(std::vector<events::Event> events) : events_(std::move(events)) {}
  events::Resolution resolution() const override { return {240, 180}; }
  bool read(std::vector<events::Event>& out, size_t max_events) override {
    out.clear();
    if (next_ >= events_.size()) return false;
    const size_t n = std::min(max_events, events_.size() - next_);
    out.assign(events_.begin() + static_cast<long>(next_), events_.begin() + static_cast<long>(next_ + n));
    next_ += n;
    return true;
  }
  void rewind() override {
    next_ = 0;
    ++rewinds;
  }
  std::string name() const override { return "vector"; }
  int rewinds = 0;

 private:
  std::vector<events::Event> events_;
  size_t next_ = 0;
};

struct Sent {
  Packet packet;
  int64_t stamp_ns;
  int64_t sent_at_ns;
};

DriverLoopConfig mono_1ms(PaceMode mode) {
  DriverLoopConfig c;
  c.packets.period_ns = 1'000'000;
  c.packets.events_per_packet = 0;
  c.packets.encoding = events::Encoding::Mono;
  c.mode = mode;
  c.read_chunk_events = 100;
  return c;
}

TEST(DriverLoop, GivenRealTime_WhenRun_ThenPacketsLeaveAtWindowEndsStampedWithFirstEventTime) {
  VectorSource source(test::events_at_us({2000, 2100, 2999, 3000, 5500}));
  FakeClock clock(1'000'000'000);
  DriverLoop loop(source, mono_1ms(PaceMode::RealTime), clock);
  std::vector<Sent> sent;
  std::atomic<bool> stop{false};
  EXPECT_TRUE(loop.run([&](Packet& p, int64_t stamp) { sent.push_back({p, stamp, clock.now_ns()}); }, stop));
  ASSERT_EQ(sent.size(), 3U);
  // Sensor 2000 us is anchored at host 1 s.
  EXPECT_EQ(sent[0].stamp_ns, 1'000'000'000);
  EXPECT_EQ(sent[0].sent_at_ns, 1'001'000'000);  // window [2, 3) ms complete at 3 ms
  EXPECT_EQ(sent[1].stamp_ns, 1'001'000'000);
  EXPECT_EQ(sent[1].sent_at_ns, 1'002'000'000);
  EXPECT_EQ(sent[2].stamp_ns, 1'003'500'000);
  EXPECT_EQ(sent[2].sent_at_ns, 1'003'500'000);  // last packet: flushed at its last event
  for (size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(sent[i].packet.seq, i);
  }
  EXPECT_EQ(loop.counters().packets.load(), 3U);
  EXPECT_EQ(loop.counters().events.load(), 5U);
}

TEST(DriverLoop, GivenLoop_WhenTheSourceEnds_ThenItRestartsWithTimeContinuingForward) {
  std::vector<int64_t> times;
  for (int64_t t = 0; t < 5000; t += 10) times.push_back(t);  // 5 ms, 500 events
  VectorSource source(test::events_at_us(times));
  FakeClock clock;
  DriverLoopConfig config = mono_1ms(PaceMode::AsFastAsPossible);
  config.loop = true;
  DriverLoop loop(source, config, clock);
  std::vector<Packet> packets;
  std::atomic<bool> stop{false};
  EXPECT_FALSE(loop.run(
      [&](Packet& p, int64_t) {
        packets.push_back(p);
        if (packets.size() == 16) stop = true;
      },
      stop));
  ASSERT_EQ(packets.size(), 16U);
  EXPECT_EQ(source.rewinds, 3);
  EXPECT_EQ(loop.counters().loops.load(), 3U);
  const auto decoded = test::decode_all(packets, events::Encoding::Mono);
  ASSERT_EQ(decoded.size(), 16U * 100U);
  for (size_t i = 1; i < decoded.size(); ++i) {
    ASSERT_GT(decoded[i].t_ns, decoded[i - 1].t_ns) << "at " << i;
  }
  // the second pass is shifted by whole periods: it starts at 5 ms, cut like the first
  EXPECT_EQ(decoded[500].t_ns, 5000 * 1000);
  for (const Packet& p : packets) {
    EXPECT_EQ(p.event_count, 100U);
  }
  EXPECT_EQ(loop.counters().dropped_events.load(), 0U);
}

TEST(DriverLoop, GivenAnEmptySourceAndLoop_WhenRun_ThenItEndsInsteadOfSpinning) {
  VectorSource source({});
  FakeClock clock;
  DriverLoopConfig config = mono_1ms(PaceMode::RealTime);
  config.loop = true;
  DriverLoop loop(source, config, clock);
  std::atomic<bool> stop{false};
  int packets = 0;
  EXPECT_TRUE(loop.run([&](Packet&, int64_t) { ++packets; }, stop));
  EXPECT_EQ(packets, 0);
}

TEST(DriverLoop, GivenAScaledRate_WhenRun_ThenTheHostDurationIsSensorDurationOverRate) {
  SyntheticConfig synthetic;
  synthetic.duration_s = 0.1;
  SyntheticSource source(synthetic);
  FakeClock clock(0);
  DriverLoopConfig config = mono_1ms(PaceMode::Scaled);
  config.rate = 10.0;
  config.packets.encoding = events::Encoding::Evt3;
  DriverLoop loop(source, config, clock);
  std::atomic<bool> stop{false};
  uint64_t events = 0;
  uint64_t packets = 0;
  EXPECT_TRUE(loop.run([&](Packet& p, int64_t) { events += p.event_count; ++packets; }, stop));
  EXPECT_EQ(events, 150'000U);
  EXPECT_EQ(packets, 100U);
  EXPECT_NEAR(static_cast<double>(clock.now_ns()), 0.1e9 / 10.0, 0.2e6);
}

// A source that fails after its first chunk, as a reader does on a corrupt record.
class FailingSource : public VectorSource {
 public:
  FailingSource() : VectorSource(test::events_at_us({1, 2, 3})) {}
  bool read(std::vector<events::Event>& out, size_t max_events) override {
    if (calls_++ > 0) throw events::FormatError("bad_td.dat: offset 123: truncated record");
    return VectorSource::read(out, max_events);
  }

 private:
  int calls_ = 0;
};

TEST(DriverLoop, GivenASourceThatFailsMidway_WhenRun_ThenItsFormatErrorPropagates) {
  FailingSource source;
  FakeClock clock;
  DriverLoop loop(source, mono_1ms(PaceMode::AsFastAsPossible), clock);
  std::atomic<bool> stop{false};
  EXPECT_THROW(loop.run([](Packet&, int64_t) {}, stop), events::FormatError);
}

}  // namespace
}  // namespace evrace::driver
