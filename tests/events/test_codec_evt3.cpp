// evt3 decoder: every word type by hand, state across buffers, wrap, corrupt input; encoder
// round trips.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "evrace/events/codec.hpp"

namespace evrace::events {
namespace {

uint16_t w(uint16_t type, uint32_t value) {
  return static_cast<uint16_t>((type << 12) | (value & 0xFFF));
}
uint16_t time_high(uint32_t v) { return w(0x8, v); }
uint16_t time_low(uint32_t v) { return w(0x6, v); }
uint16_t addr_y(uint32_t y, uint32_t system_type = 0) { return w(0x0, y | (system_type << 11)); }
uint16_t addr_x(uint32_t x, uint32_t p) { return w(0x2, x | (p << 11)); }
uint16_t vect_base_x(uint32_t x, uint32_t p) { return w(0x3, x | (p << 11)); }
uint16_t vect_12(uint32_t mask) { return w(0x4, mask); }
uint16_t vect_8(uint32_t mask) { return w(0x5, mask); }

std::vector<uint8_t> bytes(const std::vector<uint16_t>& words) {
  std::vector<uint8_t> out;
  for (uint16_t v : words) {
    out.push_back(static_cast<uint8_t>(v & 0xFF));
    out.push_back(static_cast<uint8_t>(v >> 8));
  }
  return out;
}

int64_t us(uint64_t t_us) { return static_cast<int64_t>(t_us * 1000); }

struct Decoded {
  std::vector<Event> events;
  DecodeStats stats;
};

Decoded decode(const std::vector<uint16_t>& words, Resolution res = {640, 480}) {
  auto decoder = make_decoder(Encoding::Evt3, res);
  Decoded d;
  d.stats = decoder->decode(bytes(words), 0, d.events);
  return d;
}

// Events sorted in time, with runs on one row that the encoder can vectorise.
std::vector<Event> random_events(std::mt19937& rng, size_t n, uint64_t t0_us, uint64_t max_step_us) {
  std::uniform_int_distribution<uint32_t> xd(0, 639), yd(0, 479), pd(0, 1), run(1, 14);
  std::uniform_int_distribution<uint64_t> step(0, max_step_us);
  std::vector<Event> events;
  uint64_t t = t0_us;
  while (events.size() < n) {
    t += step(rng);
    const auto y = static_cast<uint16_t>(yd(rng));
    const auto p = static_cast<uint8_t>(pd(rng));
    uint32_t x = xd(rng);
    const uint32_t len = run(rng);
    for (uint32_t k = 0; k < len && events.size() < n && x < 640; ++k) {
      events.push_back(Event{us(t), static_cast<uint16_t>(x), y, p});
      x += 1 + static_cast<uint32_t>(rng() % 2);
    }
  }
  return events;
}

TEST(Evt3Decoder, GivenTimeRowAndAddrX_WhenDecoded_ThenOneEventWithSensorTimeAndPolarity) {
  const auto d = decode({time_high(0x123), time_low(0x456), addr_y(10, 1), addr_x(20, 1),
                         addr_x(21, 0)});
  ASSERT_EQ(d.events.size(), 2U);
  const int64_t t = us((0x123U << 12) | 0x456U);
  EXPECT_EQ(d.events[0], (Event{t, 20, 10, 1}));  // system-type bit of ADDR_Y is not part of y
  EXPECT_EQ(d.events[1], (Event{t, 21, 10, 0}));
  EXPECT_EQ(d.stats.events, 2U);
  EXPECT_EQ(d.stats.dropped(), 0U);
  EXPECT_EQ(d.stats.bad_words, 0U);
}

TEST(Evt3Decoder, GivenTimeBase_WhenDecoded_ThenItIsIgnoredAsInEventCameraCodecs) {
  auto decoder = make_decoder(Encoding::Evt3, {640, 480});
  std::vector<Event> out;
  decoder->decode(bytes({time_high(1), time_low(2), addr_y(0), addr_x(0, 1)}), 123456789, out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].t_ns, us(4096 + 2));
}

TEST(Evt3Decoder, GivenVect12AndVect8AfterBase_WhenDecoded_ThenEventsAtMaskedColumnsAndBaseAdvances) {
  const auto d = decode({time_high(0), time_low(7), addr_y(3), vect_base_x(100, 1),
                         vect_12(0b1000'0000'0101), vect_8(0b1000'0011), vect_12(0),
                         vect_8(0b1)});
  const int64_t t = us(7);
  const std::vector<Event> expected = {{t, 100, 3, 1}, {t, 102, 3, 1}, {t, 111, 3, 1},
                                       {t, 112, 3, 1}, {t, 113, 3, 1}, {t, 119, 3, 1},
                                       {t, 132, 3, 1}};
  EXPECT_EQ(d.events, expected);
}

TEST(Evt3Decoder, GivenVect8WithUnusedBitsSet_WhenDecoded_ThenOnlyTheLowEightBitsCount) {
  const auto d = decode({time_high(0), time_low(0), addr_y(0), vect_base_x(0, 0), vect_8(0xF01)});
  ASSERT_EQ(d.events.size(), 1U);
  EXPECT_EQ(d.events[0].x, 0);
}

TEST(Evt3Decoder, GivenVectorRunSplitAtBufferEnd_WhenNextBufferArrives_ThenStateCarriesOver) {
  auto decoder = make_decoder(Encoding::Evt3, {640, 480});
  std::vector<Event> out;
  auto s1 = decoder->decode(bytes({time_high(0), time_low(5), addr_y(9), vect_base_x(40, 0)}), 0, out);
  EXPECT_EQ(out.size(), 0U);
  EXPECT_EQ(s1.bad_words, 0U);
  auto s2 = decoder->decode(bytes({vect_12(0b11)}), 0, out);
  EXPECT_EQ(s2.bad_words, 0U);
  const std::vector<Event> expected = {{us(5), 40, 9, 0}, {us(5), 41, 9, 0}};
  EXPECT_EQ(out, expected);
}

TEST(Evt3Decoder, GivenVectorWithoutBase_WhenDecoded_ThenNoEventsAndCountedAsBadWord) {
  const auto d = decode({time_high(0), time_low(5), addr_y(9), vect_12(0xFFF), vect_8(0xFF)});
  EXPECT_TRUE(d.events.empty());
  EXPECT_EQ(d.stats.bad_words, 2U);
}

TEST(Evt3Decoder, GivenAddrXWithoutRow_WhenDecoded_ThenDroppedAndCounted) {
  const auto d = decode({time_high(0), time_low(5), addr_x(3, 1), addr_y(1), addr_x(4, 1)});
  ASSERT_EQ(d.events.size(), 1U);
  EXPECT_EQ(d.events[0], (Event{us(5), 4, 1, 1}));
  EXPECT_EQ(d.stats.bad_words, 1U);
}

TEST(Evt3Decoder, GivenEventsBeforeFirstTimeHigh_WhenDecoded_ThenDroppedAsNoTime) {
  const auto d = decode({addr_y(2), addr_x(1, 0), time_low(3), addr_x(2, 0), vect_base_x(0, 1),
                         vect_12(0b111), time_high(1), time_low(3), addr_x(5, 1)});
  ASSERT_EQ(d.events.size(), 1U);
  EXPECT_EQ(d.events[0], (Event{us(4096 + 3), 5, 2, 1}));
  EXPECT_EQ(d.stats.no_time, 5U);
}

TEST(Evt3Decoder, GivenTimeHighWrapsPast24Bits_WhenDecoded_ThenLoopCounterAdds2Pow24Us) {
  const auto d = decode({time_high(0xFFF), time_low(0xFFF), addr_y(1), addr_x(1, 1),
                         time_high(0x000), time_low(0x001), addr_x(2, 1), time_high(0xFFE),
                         time_low(0), time_high(0x002), time_low(0), addr_x(3, 1)});
  ASSERT_EQ(d.events.size(), 3U);
  EXPECT_EQ(d.events[0].t_ns, us(0xFFFFFF));
  EXPECT_EQ(d.events[1].t_ns, us((1U << 24) + 1));
  // 0x000 -> 0xFFE is forward in the same loop; 0xFFE -> 0x002 is the second wrap.
  EXPECT_EQ(d.events[2].t_ns, us((2ULL << 24) + (2U << 12)));
  EXPECT_EQ(d.stats.time_backwards, 0U);
}

TEST(Evt3Decoder, GivenTimeHighStepsBackALittle_WhenDecoded_ThenNoWrapAndEventsDroppedUntilTimeCatchesUp) {
  const auto d = decode({time_high(100), time_low(50), addr_y(1), addr_x(1, 1),
                         time_high(97), time_low(0), addr_x(2, 1), addr_x(3, 1),
                         time_high(100), time_low(50), addr_x(4, 1)});
  ASSERT_EQ(d.events.size(), 2U);
  EXPECT_EQ(d.events[0].t_ns, us((100U << 12) + 50));
  EXPECT_EQ(d.events[1].t_ns, us((100U << 12) + 50));  // not 2^24 later: no wrap
  EXPECT_EQ(d.stats.time_backwards, 2U);
}

TEST(Evt3Decoder, GivenTimeLowGoesBackwards_WhenDecoded_ThenEventsDroppedAndCounted) {
  const auto d = decode({time_high(1), time_low(500), addr_y(1), addr_x(1, 1), time_low(400),
                         vect_base_x(10, 0), vect_12(0b1011), time_low(501), addr_x(5, 0)});
  ASSERT_EQ(d.events.size(), 2U);
  EXPECT_EQ(d.events[1], (Event{us(4096 + 501), 5, 1, 0}));
  EXPECT_EQ(d.stats.time_backwards, 3U);
}

TEST(Evt3Decoder, GivenExtTrigger_WhenDecodedWithTriggerOutput_ThenCountedAndReportedWithTime) {
  auto decoder = make_decoder(Encoding::Evt3, {640, 480});
  std::vector<TriggerEvent> triggers;
  decoder->set_trigger_output(&triggers);
  std::vector<Event> out;
  const auto stats = decoder->decode(
      bytes({w(0xA, (3U << 8) | 1U), time_high(2), time_low(9), w(0xA, (5U << 8) | 1U),
             w(0xA, 5U << 8)}),
      0, out);
  EXPECT_EQ(stats.triggers, 3U);  // the first one has no time yet: counted, not reported
  ASSERT_EQ(triggers.size(), 2U);
  EXPECT_EQ(triggers[0].t_ns, us(2 * 4096 + 9));
  EXPECT_EQ(triggers[0].id, 5);
  EXPECT_EQ(triggers[0].value, 1);
  EXPECT_EQ(triggers[1].value, 0);
  EXPECT_TRUE(out.empty());
}

TEST(Evt3Decoder, GivenOthersContinuedAndPaddingWords_WhenDecoded_ThenSkippedWithoutSideEffects) {
  const auto d = decode({time_high(0), time_low(1), addr_y(4), vect_base_x(10, 1), w(0xE, 0x019),
                         w(0xF, 0xFFF), w(0x7, 0xF), w(0x9, 0), vect_12(1), addr_x(2, 0)});
  const std::vector<Event> expected = {{us(1), 10, 4, 1}, {us(1), 2, 4, 0}};
  EXPECT_EQ(d.events, expected);
  EXPECT_EQ(d.stats.bad_words, 0U);
}

TEST(Evt3Decoder, GivenUndefinedWordTypes_WhenDecoded_ThenEachCountedAsBadWord) {
  const auto d = decode({time_high(0), time_low(1), addr_y(4), w(0x1, 0), w(0xB, 0), w(0xC, 0),
                         w(0xD, 0), addr_x(2, 0)});
  EXPECT_EQ(d.stats.bad_words, 4U);
  ASSERT_EQ(d.events.size(), 1U);
}

TEST(Evt3Decoder, GivenTrailingOddByte_WhenDecoded_ThenWholeWordsDecodedAndByteCounted) {
  auto payload = bytes({time_high(0), time_low(1), addr_y(4), addr_x(2, 0)});
  payload.push_back(0x20);
  auto decoder = make_decoder(Encoding::Evt3, {640, 480});
  std::vector<Event> out;
  const auto stats = decoder->decode(payload, 0, out);
  EXPECT_EQ(out.size(), 1U);
  EXPECT_EQ(stats.bad_words, 1U);
}

TEST(Evt3Decoder, GivenCoordinatesOutsideResolution_WhenDecoded_ThenDroppedAndCounted) {
  const auto d = decode({time_high(0), time_low(1), addr_y(10), addr_x(700, 1), vect_base_x(636, 0),
                         vect_8(0xFF), addr_y(480), addr_x(5, 0)},
                        {640, 480});
  ASSERT_EQ(d.events.size(), 4U);  // x 636..639
  EXPECT_EQ(d.events.back().x, 639);
  EXPECT_EQ(d.stats.out_of_range, 1U + 4U + 1U);
}

TEST(Evt3Decoder, GivenReset_WhenDecodingAgain_ThenPreviousTimeAndRowAreForgotten) {
  auto decoder = make_decoder(Encoding::Evt3, {640, 480});
  std::vector<Event> out;
  decoder->decode(bytes({time_high(5), time_low(1), addr_y(4)}), 0, out);
  decoder->reset();
  const auto stats = decoder->decode(bytes({addr_x(2, 0)}), 0, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(stats.no_time, 1U);
}

TEST(Evt3Codec, GivenRandomEvents_WhenEncodedInPacketsAndDecoded_ThenIdentical) {
  std::mt19937 rng(7);
  // Start just before the first 24-bit wrap and take steps up to 8 ms: several wraps appear.
  const auto events = random_events(rng, 60'000, (1U << 24) - 20'000, 8'000);
  ASSERT_GT(events.back().t_ns, us(2ULL << 24));
  auto encoder = make_encoder(Encoding::Evt3);
  auto decoder = make_decoder(Encoding::Evt3, {640, 480});
  std::vector<Event> decoded;
  std::vector<uint8_t> payload;
  DecodeStats total;
  for (size_t i = 0; i < events.size(); i += 997) {
    const auto packet = std::span(events).subspan(i, std::min<size_t>(997, events.size() - i));
    const uint64_t time_base = encoder->encode(packet, payload);
    EXPECT_EQ(time_base, static_cast<uint64_t>(packet.front().t_ns));
    total.add(decoder->decode(payload, time_base, decoded));
  }
  EXPECT_EQ(total.dropped(), 0U);
  EXPECT_EQ(total.bad_words, 0U);
  // The decoder starts counting loops at its first TIME_HIGH: times come back modulo 2^24 us
  // of the first packet's loop.
  const int64_t loop0 = us((static_cast<uint64_t>(events.front().t_ns) / 1000) & ~0xFFFFFFULL);
  ASSERT_EQ(decoded.size(), events.size());
  for (size_t i = 0; i < events.size(); ++i) {
    Event e = events[i];
    e.t_ns -= loop0;
    ASSERT_EQ(decoded[i], e) << "event " << i;
  }
}

TEST(Evt3Codec, GivenGapLongerThanTheTimeLoop_WhenEncodedAndDecoded_ThenGapIsPreserved) {
  const std::vector<Event> events = {{us(1000), 1, 1, 1}, {us(1000 + 40'000'000), 2, 2, 0},
                                     {us(1000 + 90'000'000), 3, 3, 1}};
  auto encoder = make_encoder(Encoding::Evt3);
  auto decoder = make_decoder(Encoding::Evt3, {640, 480});
  std::vector<uint8_t> payload;
  std::vector<Event> decoded;
  for (const Event& e : events) {
    encoder->encode(std::span(&e, 1), payload);
    decoder->decode(payload, 0, decoded);
  }
  EXPECT_EQ(decoded, events);
}

TEST(Evt3Codec, GivenRowRun_WhenEncoded_ThenVectorWordsAreUsedAndDecodeMatches) {
  std::vector<Event> events;
  for (uint16_t x = 50; x < 62; ++x) events.push_back(Event{us(77), x, 8, 1});
  auto encoder = make_encoder(Encoding::Evt3);
  std::vector<uint8_t> payload;
  encoder->encode(events, payload);
  // TIME_HIGH, TIME_LOW, ADDR_Y, VECT_BASE_X, VECT_12
  EXPECT_EQ(payload.size(), 5U * 2U);
  auto decoder = make_decoder(Encoding::Evt3, {640, 480});
  std::vector<Event> decoded;
  decoder->decode(payload, 0, decoded);
  EXPECT_EQ(decoded, events);
}

TEST(Evt3Codec, GivenEncodedStream_WhenDecodedInEveryChunking_ThenSameEventsAsOneCall) {
  std::mt19937 rng(11);
  const auto events = random_events(rng, 400, 5'000, 20);
  auto encoder = make_encoder(Encoding::Evt3);
  std::vector<uint8_t> payload;
  encoder->encode(events, payload);
  for (size_t cut = 0; cut <= payload.size(); cut += 2) {
    auto decoder = make_decoder(Encoding::Evt3, {640, 480});
    std::vector<Event> decoded;
    const auto bytes_span = std::span<const uint8_t>(payload);
    decoder->decode(bytes_span.first(cut), 0, decoded);
    decoder->decode(bytes_span.subspan(cut), 0, decoded);
    ASSERT_EQ(decoded, events) << "cut at byte " << cut;
  }
}

TEST(Evt3Codec, GivenLateSubscriber_WhenItDecodesFromTheSecondPacket_ThenTimesMatchWithinTheLoop) {
  std::mt19937 rng(3);
  const auto events = random_events(rng, 2'000, 10, 50);
  auto encoder = make_encoder(Encoding::Evt3);
  std::vector<uint8_t> first, second;
  encoder->encode(std::span(events).first(1'000), first);
  encoder->encode(std::span(events).subspan(1'000), second);
  auto late = make_decoder(Encoding::Evt3, {640, 480});
  std::vector<Event> decoded;
  const auto stats = late->decode(second, 0, decoded);
  EXPECT_EQ(stats.dropped(), 0U);
  EXPECT_EQ(decoded, std::vector<Event>(events.begin() + 1'000, events.end()));
}

TEST(Evt3Encoder, GivenUnrepresentableEvents_WhenEncoded_ThenFormatErrorNamesTheValue) {
  std::vector<uint8_t> payload;
  auto expect_error = [&](std::vector<Event> events, const std::string& needle) {
    auto encoder = make_encoder(Encoding::Evt3);
    try {
      encoder->encode(events, payload);
      FAIL() << "no FormatError for " << needle;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error({{1000, 2048, 0, 0}}, "x = 2048");
  expect_error({{1000, 0, 4000, 0}}, "y = 4000");
  expect_error({{-5, 0, 0, 0}}, "-5");
  expect_error({{5000, 0, 0, 0}, {4000, 0, 0, 0}}, "4000 ns after 5000 ns");
  expect_error({{1000, 0, 0, 2}}, "polarity 2");
}

TEST(Evt3Encoder, GivenTimeBackwardsAcrossPackets_WhenEncoded_ThenThrowsUnlessReset) {
  auto encoder = make_encoder(Encoding::Evt3);
  std::vector<uint8_t> payload;
  const std::vector<Event> a = {{us(500), 1, 1, 1}};
  const std::vector<Event> b = {{us(100), 1, 1, 1}};
  encoder->encode(a, payload);
  EXPECT_THROW(encoder->encode(b, payload), FormatError);
  encoder->reset();
  EXPECT_NO_THROW(encoder->encode(b, payload));
}

TEST(Evt3Decoder, GivenRandomBytes_WhenDecoded_ThenNoCrashAndOnlyValidOrderedEvents) {
  std::mt19937 rng(99);
  auto decoder = make_decoder(Encoding::Evt3, {320, 240});
  for (int round = 0; round < 200; ++round) {
    std::vector<uint8_t> payload(rng() % 3001);
    for (auto& b : payload) b = static_cast<uint8_t>(rng());
    std::vector<Event> out;
    const auto stats = decoder->decode(payload, 0, out);
    ASSERT_EQ(stats.events, out.size());
    for (size_t i = 0; i < out.size(); ++i) {
      ASSERT_LT(out[i].x, 320);
      ASSERT_LT(out[i].y, 240);
      ASSERT_LE(out[i].p, 1);
      if (i > 0) {
        ASSERT_GE(out[i].t_ns, out[i - 1].t_ns);
      }
    }
  }
}

}  // namespace
}  // namespace evrace::events
