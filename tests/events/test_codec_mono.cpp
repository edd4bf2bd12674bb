// mono codec: the INTEROP.md event, field limits, round trips, corrupt payloads; encoding names.

#include <gtest/gtest.h>

#include <random>

#include "evrace/events/codec.hpp"

namespace evrace::events {
namespace {

TEST(MonoDecoder, GivenTheInteropTestVectorEvent_WhenDecoded_ThenTimeBasePlusDtAndFields) {
  // The events bytes of the INTEROP.md CDR test vector: p 1, y 10, x 20, dt 5.
  const std::vector<uint8_t> payload = {0x05, 0x00, 0x00, 0x00, 0x14, 0x00, 0x0a, 0x80};
  auto decoder = make_decoder(Encoding::Mono, {640, 480});
  std::vector<Event> out;
  const auto stats = decoder->decode(payload, 1000, out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0], (Event{1005, 20, 10, 1}));
  EXPECT_EQ(stats.events, 1U);
}

TEST(MonoEncoder, GivenOneEvent_WhenEncoded_ThenTimeBaseIsItsTimeAndBytesMatchTheLayout) {
  auto encoder = make_encoder(Encoding::Mono);
  std::vector<uint8_t> payload;
  const std::vector<Event> events = {{1005, 20, 10, 1}, {1010, 0x1234, 0x7FFF, 0}};
  EXPECT_EQ(encoder->encode(events, payload), 1005U);
  const std::vector<uint8_t> expected = {0x00, 0x00, 0x00, 0x00, 0x14, 0x00, 0x0a, 0x80,
                                         0x05, 0x00, 0x00, 0x00, 0x34, 0x12, 0xff, 0x7f};
  EXPECT_EQ(payload, expected);
}

TEST(MonoCodec, GivenRandomEvents_WhenEncodedAndDecoded_ThenIdentical) {
  std::mt19937_64 rng(5);
  std::vector<Event> events;
  int64_t t = 1'700'000'000'000'000'000;
  for (int i = 0; i < 5000; ++i) {
    t += static_cast<int64_t>(rng() % 500'000);  // ns resolution is kept
    events.push_back(Event{t, static_cast<uint16_t>(rng() % 1280),
                           static_cast<uint16_t>(rng() % 720), static_cast<uint8_t>(rng() % 2)});
  }
  auto encoder = make_encoder(Encoding::Mono);
  auto decoder = make_decoder(Encoding::Mono, {1280, 720});
  std::vector<uint8_t> payload;
  const uint64_t time_base = encoder->encode(events, payload);
  std::vector<Event> decoded;
  const auto stats = decoder->decode(payload, time_base, decoded);
  EXPECT_EQ(stats.dropped(), 0U);
  EXPECT_EQ(decoded, events);
}

TEST(MonoDecoder, GivenTruncatedLastRecord_WhenDecoded_ThenWholeRecordsKeptAndOneBadWord) {
  auto encoder = make_encoder(Encoding::Mono);
  std::vector<uint8_t> payload;
  const std::vector<Event> events = {{100, 1, 1, 1}, {200, 2, 2, 0}, {300, 3, 3, 1}};
  const uint64_t base = encoder->encode(events, payload);
  payload.resize(payload.size() - 3);
  auto decoder = make_decoder(Encoding::Mono, {640, 480});
  std::vector<Event> out;
  const auto stats = decoder->decode(payload, base, out);
  EXPECT_EQ(out, std::vector<Event>(events.begin(), events.begin() + 2));
  EXPECT_EQ(stats.bad_words, 1U);
}

TEST(MonoDecoder, GivenOutOfRangeAndBackwardsEvents_WhenDecoded_ThenDroppedAndCounted) {
  auto word = [](uint64_t p, uint64_t y, uint64_t x, uint64_t dt) {
    const uint64_t v = (p << 63) | (y << 48) | (x << 32) | dt;
    std::vector<uint8_t> b(8);
    for (int i = 0; i < 8; ++i) b[i] = static_cast<uint8_t>(v >> (8 * i));
    return b;
  };
  std::vector<uint8_t> payload;
  for (const auto& b : {word(1, 1, 1, 10), word(0, 480, 1, 11), word(0, 1, 640, 12),
                        word(1, 2, 2, 5), word(1, 3, 3, 10)}) {
    payload.insert(payload.end(), b.begin(), b.end());
  }
  auto decoder = make_decoder(Encoding::Mono, {640, 480});
  std::vector<Event> out;
  const auto stats = decoder->decode(payload, 0, out);
  const std::vector<Event> expected = {{10, 1, 1, 1}, {10, 3, 3, 1}};
  EXPECT_EQ(out, expected);
  EXPECT_EQ(stats.out_of_range, 2U);
  EXPECT_EQ(stats.time_backwards, 1U);
}

TEST(MonoDecoder, GivenUnknownResolution_WhenDecoded_ThenNoRangeCheck) {
  const std::vector<uint8_t> payload = {0, 0, 0, 0, 0xff, 0xff, 0xff, 0x7f};
  auto decoder = make_decoder(Encoding::Mono, {0, 0});
  std::vector<Event> out;
  decoder->decode(payload, 0, out);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].x, 0xFFFF);
  EXPECT_EQ(out[0].y, 0x7FFF);
}

TEST(MonoEncoder, GivenUnrepresentableEvents_WhenEncoded_ThenFormatErrorNamesTheValue) {
  auto encoder = make_encoder(Encoding::Mono);
  std::vector<uint8_t> payload;
  auto message = [&](std::vector<Event> events) -> std::string {
    try {
      encoder->encode(events, payload);
    } catch (const FormatError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message({{0, 0, 0, 0}, {int64_t{1} << 32, 0, 0, 0}}).find("4294967296 ns"),
            std::string::npos);
  EXPECT_NE(message({{0, 0, 0x8000, 0}}).find("y = 32768"), std::string::npos);
  EXPECT_NE(message({{10, 0, 0, 0}, {9, 0, 0, 0}}).find("9 ns after 10 ns"), std::string::npos);
  EXPECT_NE(message({{-1, 0, 0, 0}}).find("-1"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0, 3}}).find("polarity 3"), std::string::npos);
}

TEST(Encoding, GivenNames_WhenParsed_ThenRoundTripAndUnknownIsEmpty) {
  for (Encoding e : {Encoding::Mono, Encoding::Evt3, Encoding::Libcaer}) {
    EXPECT_EQ(parse_encoding(encoding_name(e)), e);
  }
  EXPECT_FALSE(parse_encoding("MONO").has_value());
  EXPECT_FALSE(parse_encoding("evt2").has_value());
}

TEST(Encoding, GivenLibcaer_WhenAnEncoderIsRequested_ThenFormatErrorNamesIt) {
  try {
    make_encoder(Encoding::Libcaer);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("libcaer"), std::string::npos);
  }
}

TEST(DecodeStats, GivenTwoStats_WhenAdded_ThenEveryCounterSums) {
  DecodeStats a{1, 2, 3, 4, 5, 6, 7};
  const DecodeStats b{10, 20, 30, 40, 50, 60, 70};
  a.add(b);
  EXPECT_EQ(a.events, 11U);
  EXPECT_EQ(a.out_of_range, 22U);
  EXPECT_EQ(a.bad_words, 33U);
  EXPECT_EQ(a.time_backwards, 44U);
  EXPECT_EQ(a.triggers, 55U);
  EXPECT_EQ(a.no_time, 66U);
  EXPECT_EQ(a.invalid, 77U);
  EXPECT_EQ(a.dropped(), 22U + 44U + 66U + 77U);
}

}  // namespace
}  // namespace evrace::events
