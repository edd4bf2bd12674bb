// MCAP write throughput with 1 ms evt3 event packets (the recorder's main load), per chunk
// compression. Reports MB/s of message payload and messages/s.
// Run: build-bag/components/bag/bench_bag [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <vector>

#include "evrace/bag/mcap_writer.hpp"
#include "evrace/events/codec.hpp"

namespace {

using evrace::bag::Compression;

// A CDR-shaped EventPacket payload: encapsulation + a 64-byte header stand-in + an evt3 payload of
// `rate_mev_s` Mev/s over 1 ms of a 640x480 sensor (scattered pixels, alternating polarity).
std::vector<uint8_t> packet(int index, double rate_mev_s)
{
  const int n = static_cast<int>(rate_mev_s * 1000.0);
  std::vector<evrace::events::Event> ev(static_cast<size_t>(n));
  uint32_t s = 12345u + static_cast<uint32_t>(index);
  for (int k = 0; k < n; ++k) {
    s = s * 1664525u + 1013904223u;
    auto& e = ev[static_cast<size_t>(k)];
    e.t_ns = int64_t{index} * 1'000'000 + int64_t{k} * 1'000'000 / n;
    e.x = static_cast<uint16_t>((s >> 8) % 640);
    e.y = static_cast<uint16_t>((s >> 20) % 480);
    e.p = static_cast<uint8_t>(k & 1);
  }
  std::vector<uint8_t> payload;
  evrace::events::make_encoder(evrace::events::Encoding::Evt3)->encode(ev, payload);
  std::vector<uint8_t> cdr = {0, 1, 0, 0};
  cdr.resize(68, 0);
  cdr.insert(cdr.end(), payload.begin(), payload.end());
  return cdr;
}

void BM_McapWrite(benchmark::State& state)
{
  const auto compression = static_cast<Compression>(state.range(0));
  const double rate = static_cast<double>(state.range(1));
  std::vector<std::vector<uint8_t>> packets;
  for (int i = 0; i < 64; ++i) packets.push_back(packet(i, rate));
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("evrace_bench_bag_" + std::to_string(::getpid()) + ".mcap");
  uint64_t bytes = 0;
  uint64_t messages = 0;
  for (auto _ : state) {
    evrace::bag::McapWriterOptions o;
    o.compression = compression;
    o.sync_chunks = false;  // measure the writer, not the disk's fsync latency
    evrace::bag::McapWriter w(path, o);
    const uint16_t ch = w.add_channel(w.add_ros2_schema("event_camera_msgs/msg/EventPacket"),
                                      "/event_camera/events", "cdr");
    for (int i = 0; i < 1000; ++i) {  // one second of packets
      const auto& p = packets[static_cast<size_t>(i) % packets.size()];
      w.write(ch, uint64_t(i) * 1'000'000, uint64_t(i) * 1'000'000, p);
      bytes += p.size();
      ++messages;
    }
    w.close();
    state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  }
  std::filesystem::remove(path);
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
  state.counters["msgs_per_s"] = benchmark::Counter(static_cast<double>(messages), benchmark::Counter::kIsRate);
}

// Args: compression (0 none, 1 zstd, 2 lz4), event rate in Mev/s (24 = the target).
BENCHMARK(BM_McapWrite)
    ->ArgNames({"compression", "Mev_s"})
    ->Args({0, 24})
    ->Args({1, 24})
    ->Args({2, 24})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
