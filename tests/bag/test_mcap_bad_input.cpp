// Truncated and corrupt MCAP files: clear errors naming file and offset, never a crash; truncated
// files yield the messages of their complete chunks and recover_mcap() restores them.
#include <gtest/gtest.h>

#include <algorithm>

#include "bag_test_util.hpp"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/mcap_reader.hpp"
#include "evrace/bag/mcap_recover.hpp"

namespace evrace::bag {
namespace {

using test::TempDir;

std::vector<McapMessage> stream_all(const std::filesystem::path& p, StreamEnd* end = nullptr)
{
  McapStreamReader r(p);
  std::vector<McapMessage> out;
  McapMessage m;
  while (r.next(m)) out.push_back(m);
  if (end) *end = r.end();
  return out;
}

std::string error_of(const std::function<void()>& f)
{
  try {
    f();
  } catch (const BagError& e) {
    return e.what();
  }
  return "";
}

bool same(const McapMessage& a, const McapMessage& b)
{
  return a.log_time_ns == b.log_time_ns && a.publish_time_ns == b.publish_time_ns &&
         a.sequence == b.sequence && a.data == b.data;
}

size_t find_text(const std::vector<uint8_t>& b, const std::string& s, bool last)
{
  auto it = last ? std::find_end(b.begin(), b.end(), s.begin(), s.end())
                 : std::search(b.begin(), b.end(), s.begin(), s.end());
  return it == b.end() ? std::string::npos : static_cast<size_t>(it - b.begin());
}

TEST(McapTruncated, GivenCutsAtSeveralPointsWhenStreamedThenCompleteChunksOnlyAndRecoverRestoresThem)
{
  TempDir dir("trunc");
  const auto full = dir / "full.mcap";
  test::write_sample_capture(full, Compression::Zstd, 150, 16 * 1024);
  const auto bytes = test::read_bytes(full);
  const std::vector<McapMessage> all = stream_all(full);
  McapIndexedReader index(full);
  const auto& chunks = index.summary().chunk_indexes;
  ASSERT_GE(chunks.size(), 4u);
  // Messages in file order per chunk (each chunk's count from its MessageIndex-free content).
  std::vector<uint64_t> ends;
  {
    McapStreamReader r(full);
    McapMessage m;
    while (r.next(m)) {}
    ends = r.chunk_message_ends();
  }
  ASSERT_EQ(ends.size(), chunks.size());

  const uint64_t summary_offset = chunks.back().chunk_start_offset + chunks.back().chunk_length +
                                  chunks.back().message_index_length;
  const std::vector<uint64_t> cuts = {
      12,                                                                  // inside the Header
      chunks[0].chunk_start_offset + 30,                                   // inside chunk 0
      chunks[1].chunk_start_offset + chunks[1].chunk_length,               // chunk 1 done, no indexes
      chunks[2].chunk_start_offset + chunks[2].chunk_length + 5,           // inside its MessageIndex
      chunks[3].chunk_start_offset + chunks[3].chunk_length / 2,           // inside chunk 3
      summary_offset + 20,                                                 // inside the summary
      bytes.size() - 1,                                                    // trailing magic cut
  };
  for (uint64_t cut : cuts) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    const auto path = dir / ("cut_" + std::to_string(cut) + ".mcap");
    test::write_bytes(path, std::vector<uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(cut)));
    uint64_t expected = 0;
    for (size_t i = 0; i < chunks.size(); ++i) {
      if (chunks[i].chunk_start_offset + chunks[i].chunk_length <= cut) expected = ends[i];
    }
    StreamEnd end;
    const auto got = stream_all(path, &end);
    EXPECT_FALSE(end.complete);
    EXPECT_FALSE(end.reason.empty());
    EXPECT_LE(end.offset, cut);
    ASSERT_EQ(got.size(), expected);
    for (size_t i = 0; i < got.size(); ++i) ASSERT_TRUE(same(got[i], all[i])) << i;

    const std::string e = error_of([&] { McapIndexedReader r(path); });
    EXPECT_NE(e.find(path.string()), std::string::npos) << e;
    EXPECT_NE(e.find("recover"), std::string::npos) << e;

    const auto fixed = dir / ("fixed_" + std::to_string(cut) + ".mcap");
    const RecoverResult rr = recover_mcap(path, fixed);
    EXPECT_EQ(rr.messages, expected);
    EXPECT_FALSE(rr.input_was_complete);
    McapIndexedReader restored(fixed);
    EXPECT_EQ(restored.summary().statistics.message_count, expected);
    StreamEnd fixed_end;
    const auto again = stream_all(fixed, &fixed_end);
    EXPECT_TRUE(fixed_end.complete) << fixed_end.reason;
    ASSERT_EQ(again.size(), expected);
    for (size_t i = 0; i < again.size(); ++i) ASSERT_TRUE(same(again[i], all[i])) << i;
    if (cut > 100) {  // the header survived: channels and schemas are kept even without messages
      EXPECT_EQ(restored.summary().channels.size(), 3u);
    }
  }
}

TEST(McapTruncated, GivenATruncatedFileWhenRecoveredInPlaceThenTheFileIsIndexedAgain)
{
  TempDir dir("inplace");
  const auto full = dir / "full.mcap";
  test::write_sample_capture(full, Compression::Lz4, 80, 16 * 1024);
  auto bytes = test::read_bytes(full);
  bytes.resize(bytes.size() * 2 / 3);
  const auto path = dir / "cut.mcap";
  test::write_bytes(path, bytes);
  const RecoverResult r = recover_mcap_in_place(path);
  EXPECT_GT(r.messages, 0u);
  EXPECT_GT(r.chunks, 0u);
  McapIndexedReader restored(path);
  EXPECT_EQ(restored.summary().statistics.message_count, r.messages);
  EXPECT_EQ(restored.summary().chunk_indexes.front().compression, "lz4");
  EXPECT_FALSE(std::filesystem::exists(dir / "cut.mcap.recovering"));
}

TEST(McapCorrupt, GivenAFlippedByteInAChunkWhenReadThenCrcMismatchNamingFileOffsetAndBothValues)
{
  TempDir dir("crc");
  const auto path = dir / "c.mcap";
  test::write_sample_capture(path, Compression::None, 40, 16 * 1024);
  uint64_t chunk_offset = 0;
  {
    McapIndexedReader r(path);
    chunk_offset = r.summary().chunk_indexes.at(1).chunk_start_offset;
  }
  auto b = test::read_bytes(path);
  b[chunk_offset + 200] ^= 0x5A;
  test::write_bytes(path, b);
  for (bool indexed : {false, true}) {
    const std::string e = error_of([&] {
      if (indexed) {
        McapIndexedReader r(path);
        auto c = r.messages();
        McapMessage m;
        while (c.next(m)) {}
      } else {
        stream_all(path);
      }
    });
    EXPECT_NE(e.find(path.string()), std::string::npos) << e;
    EXPECT_NE(e.find("offset " + std::to_string(chunk_offset)), std::string::npos) << e;
    EXPECT_NE(e.find("CRC mismatch: stored 0x"), std::string::npos) << e;
    EXPECT_NE(e.find("computed 0x"), std::string::npos) << e;
  }
  // recover keeps the chunk before the corrupt one.
  const RecoverResult r = recover_mcap(path, dir / "r.mcap");
  EXPECT_EQ(r.chunks, 1u);
  EXPECT_EQ(r.input_bytes_used, chunk_offset);
  EXPECT_NE(r.stop_reason.find("CRC mismatch"), std::string::npos);
}

TEST(McapCorrupt, GivenAFlippedByteInASchemaWhenStreamedThenDataSectionCrcMismatch)
{
  TempDir dir("dcrc");
  const auto path = dir / "d.mcap";
  test::write_sample_capture(path, Compression::Zstd, 20);
  auto b = test::read_bytes(path);
  const size_t at = find_text(b, "std_msgs/Header", false);  // the first copy: data section
  ASSERT_NE(at, std::string::npos);
  b[at] = 'S';
  test::write_bytes(path, b);
  const std::string e = error_of([&] { stream_all(path); });
  EXPECT_NE(e.find("data section CRC mismatch: stored 0x"), std::string::npos) << e;
  EXPECT_NE(e.find(path.string()), std::string::npos) << e;
}

TEST(McapCorrupt, GivenAFlippedByteInTheSummaryWhenOpenedThenSummaryCrcMismatch)
{
  TempDir dir("scrc");
  const auto path = dir / "s.mcap";
  test::write_sample_capture(path, Compression::Zstd, 20);
  auto b = test::read_bytes(path);
  const size_t at = find_text(b, "std_msgs/Header", true);  // the last copy: summary
  b[at] = 'S';
  test::write_bytes(path, b);
  for (bool indexed : {false, true}) {
    const std::string e = error_of([&] {
      if (indexed) {
        McapIndexedReader r(path);
      } else {
        stream_all(path);
      }
    });
    EXPECT_NE(e.find("summary CRC mismatch: stored 0x"), std::string::npos) << e;
    EXPECT_NE(e.find(path.string()), std::string::npos) << e;
  }
}

TEST(McapCorrupt, GivenBadMagicWhenOpenedThenNotAnMcapFileAtOffsetZero)
{
  TempDir dir("magic");
  const auto path = dir / "m.mcap";
  test::write_sample_capture(path, Compression::None, 3);
  auto b = test::read_bytes(path);
  b[1] = 'X';
  test::write_bytes(path, b);
  for (bool indexed : {false, true}) {
    const std::string e = error_of([&] {
      if (indexed) {
        McapIndexedReader r(path);
      } else {
        McapStreamReader r(path);
      }
    });
    EXPECT_NE(e.find(path.string() + ": offset 0: not an MCAP file"), std::string::npos) << e;
  }
  test::write_bytes(dir / "short.mcap", {0x89, 'M'});
  EXPECT_NE(error_of([&] { McapStreamReader r(dir / "short.mcap"); }).find("shorter than the magic"),
            std::string::npos);
  EXPECT_NE(error_of([&] { McapStreamReader r(dir / "missing.mcap"); }).find("cannot open"),
            std::string::npos);
}

TEST(McapCorrupt, GivenACorruptCompressedChunkWhenReadThenBagErrorNotACrash)
{
  for (Compression c : {Compression::Zstd, Compression::Lz4}) {
    SCOPED_TRACE(compression_name(c));
    TempDir dir("zc");
    const auto path = dir / "z.mcap";
    test::write_sample_capture(path, c, 60, 16 * 1024);
    McapChunkIndex chunk;
    {
      McapIndexedReader r(path);
      chunk = r.summary().chunk_indexes.at(0);
    }
    auto b = test::read_bytes(path);
    // Scramble the middle of the compressed bytes.
    const size_t from = chunk.chunk_start_offset + chunk.chunk_length / 2;
    for (size_t i = from; i < from + 64; ++i) b[i] = static_cast<uint8_t>(b[i] * 31 + 7);
    test::write_bytes(path, b);
    const std::string e = error_of([&] { stream_all(path); });
    EXPECT_NE(e.find(path.string()), std::string::npos) << e;
    EXPECT_NE(e.find("offset " + std::to_string(chunk.chunk_start_offset)), std::string::npos) << e;
    const std::string ei = error_of([&] {
      McapIndexedReader r(path);
      auto cur = r.messages();
      McapMessage m;
      while (cur.next(m)) {}
    });
    EXPECT_NE(ei.find(path.string()), std::string::npos) << ei;
  }
}

// A hand-built file: unknown opcodes in the data section and in the summary, one message outside
// any chunk, CRCs 0 (= not computed, allowed by the spec).
class HandBuilt {
 public:
  HandBuilt() { bytes_.assign(kMcapMagic.begin(), kMcapMagic.end()); }
  void record(uint8_t opcode, const std::vector<uint8_t>& body)
  {
    bytes_.push_back(opcode);
    u64(bytes_, body.size());
    bytes_.insert(bytes_.end(), body.begin(), body.end());
  }
  static void u16(std::vector<uint8_t>& b, uint16_t v) { put(b, v, 2); }
  static void u32(std::vector<uint8_t>& b, uint32_t v) { put(b, v, 4); }
  static void u64(std::vector<uint8_t>& b, uint64_t v) { put(b, v, 8); }
  static void str(std::vector<uint8_t>& b, const std::string& s)
  {
    u32(b, static_cast<uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  std::vector<uint8_t> bytes_;

 private:
  static void put(std::vector<uint8_t>& b, uint64_t v, int n)
  {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
};

TEST(McapUnknownRecords, GivenUnknownOpcodesWhenReadThenTheyAreSkippedAsTheSpecSays)
{
  TempDir dir("unknown");
  HandBuilt f;
  std::vector<uint8_t> b;
  HandBuilt::str(b, "ros2");
  HandBuilt::str(b, "hand");
  f.record(0x01, b);
  f.record(0x80, {1, 2, 3, 4, 5});  // unknown, data section
  std::vector<uint8_t> schema;
  HandBuilt::u16(schema, 1);
  HandBuilt::str(schema, "geometry_msgs/msg/TwistStamped");
  HandBuilt::str(schema, "ros2msg");
  HandBuilt::str(schema, "std_msgs/Header header\nTwist twist\n");
  f.record(0x03, schema);
  std::vector<uint8_t> channel;
  HandBuilt::u16(channel, 7);
  HandBuilt::u16(channel, 1);
  HandBuilt::str(channel, "/t");
  HandBuilt::str(channel, "cdr");
  HandBuilt::u32(channel, 0);
  f.record(0x04, channel);
  std::vector<uint8_t> message;
  HandBuilt::u16(message, 7);
  HandBuilt::u32(message, 3);
  HandBuilt::u64(message, 1000);
  HandBuilt::u64(message, 999);
  message.insert(message.end(), {0, 1, 0, 0, 42});
  f.record(0x05, message);
  std::vector<uint8_t> data_end;
  HandBuilt::u32(data_end, 0);
  f.record(0x0F, data_end);
  const uint64_t summary_start = f.bytes_.size();
  f.record(0x03, schema);
  f.record(0x04, channel);
  f.record(0xF0, {9, 9});  // unknown, summary
  std::vector<uint8_t> footer;
  HandBuilt::u64(footer, summary_start);
  HandBuilt::u64(footer, 0);
  HandBuilt::u32(footer, 0);
  f.record(0x02, footer);
  f.bytes_.insert(f.bytes_.end(), kMcapMagic.begin(), kMcapMagic.end());
  const auto path = dir / "hand.mcap";
  test::write_bytes(path, f.bytes_);

  McapStreamReader r(path);
  McapMessage m;
  ASSERT_TRUE(r.next(m));
  EXPECT_EQ(m.channel_id, 7);
  EXPECT_EQ(m.sequence, 3u);
  EXPECT_EQ(m.log_time_ns, 1000u);
  EXPECT_EQ(m.publish_time_ns, 999u);
  EXPECT_EQ(m.data, (std::vector<uint8_t>{0, 1, 0, 0, 42}));
  EXPECT_FALSE(r.next(m));
  EXPECT_TRUE(r.end().complete) << r.end().reason;
  EXPECT_EQ(r.unknown_records_skipped(), 2u);

  McapIndexedReader ir(path);
  EXPECT_EQ(ir.summary().channels.at(7).topic, "/t");
  EXPECT_EQ(ir.summary().schemas.at(1).name, "geometry_msgs/msg/TwistStamped");

  // A Message for a channel that was never declared is an error naming the channel id.
  HandBuilt g;
  g.record(0x01, b);
  g.record(0x05, message);
  test::write_bytes(dir / "nochannel.mcap", g.bytes_);
  const std::string e = error_of([&] { stream_all(dir / "nochannel.mcap"); });
  EXPECT_NE(e.find("unknown channel id 7"), std::string::npos) << e;
}

TEST(McapCorrupt, GivenAnImpossibleRecordLengthWhenStreamedThenTruncationIsReportedNotAnAllocation)
{
  TempDir dir("len");
  const auto path = dir / "l.mcap";
  test::write_sample_capture(path, Compression::Zstd, 30, 16 * 1024);
  uint64_t chunk_offset = 0;
  {
    McapIndexedReader r(path);
    chunk_offset = r.summary().chunk_indexes.at(1).chunk_start_offset;
  }
  auto b = test::read_bytes(path);
  for (int i = 0; i < 8; ++i) b[chunk_offset + 1 + static_cast<size_t>(i)] = 0xFF;
  test::write_bytes(path, b);
  StreamEnd end;
  const auto got = stream_all(path, &end);
  EXPECT_FALSE(end.complete);
  EXPECT_EQ(end.offset, chunk_offset);
  EXPECT_NE(end.reason.find("declares"), std::string::npos) << end.reason;
  EXPECT_GT(got.size(), 0u);
}

}  // namespace
}  // namespace evrace::bag

namespace evrace::bag {
namespace {

// Every reader entry point on 300 deterministic single- and multi-byte corruptions: the only
// failure allowed is a BagError (no crash, no other exception, no hang).
TEST(McapCorrupt, GivenManyRandomCorruptionsWhenReadThenOnlyBagErrors)
{
  TempDir dir("fuzz");
  const auto good = dir / "good.mcap";
  test::write_sample_capture(good, Compression::Zstd, 25, 8 * 1024);
  const auto bytes = test::read_bytes(good);
  uint64_t state = 0x9E3779B97F4A7C15ull;
  auto rnd = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  int errors = 0;
  for (int trial = 0; trial < 300; ++trial) {
    auto b = bytes;
    const int flips = 1 + static_cast<int>(rnd() % 4);
    for (int k = 0; k < flips; ++k) b[rnd() % b.size()] = static_cast<uint8_t>(rnd());
    if (trial % 3 == 0) b.resize(rnd() % b.size());
    const auto path = dir / "bad.mcap";
    test::write_bytes(path, b);
    try {
      McapStreamReader r(path);
      McapMessage m;
      while (r.next(m)) {}
    } catch (const BagError&) {
      ++errors;
    }
    try {
      McapIndexedReader r(path);
      auto c = r.messages();
      McapMessage m;
      while (c.next(m)) {}
    } catch (const BagError&) {
      ++errors;
    }
    try {
      recover_mcap(path, dir / "rec.mcap");
      McapIndexedReader check(dir / "rec.mcap");  // whatever recover wrote must be readable
    } catch (const BagError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 100);  // most corruptions are detected
}

}  // namespace
}  // namespace evrace::bag
