// Payload codec throughput on a realistic stream: 1 ms packets of about 12,000 events
// (12 Mev/s, the DAVIS240 bus limit) on a 640 x 480 sensor, half of them in short row runs as
// an edge sweeping over the sensor produces (what evt3 vectors compress). Items = events.
// Also: the window -> network input steps (plane histogram, sparse sites) on 10,000 events.

#include <benchmark/benchmark.h>

#include <random>

#include "evrace/events/codec.hpp"
#include "evrace/events/histogram.hpp"
#include "evrace/events/window.hpp"

namespace evrace::events {
namespace {

constexpr size_t kEventsPerPacket = 12'000;
constexpr size_t kPackets = 50;  // 50 ms of stream
constexpr Resolution kSensor{640, 480};

std::vector<Event> make_stream(size_t n, Resolution res, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Event> events;
  events.reserve(n);
  int64_t t_ns = 1'000'000;
  while (events.size() < n) {
    const auto y = static_cast<uint16_t>(rng() % res.height);
    auto x = static_cast<uint16_t>(rng() % res.width);
    const auto p = static_cast<uint8_t>(rng() % 2);
    const auto run = static_cast<uint32_t>((rng() % 2 == 0) ? 1 + rng() % 10 : 1);
    for (uint32_t k = 0; k < run && x < res.width && events.size() < n; ++k) {
      events.push_back(Event{t_ns, x, y, p});
      x = static_cast<uint16_t>(x + 1 + rng() % 2);
    }
    t_ns += 1000 * static_cast<int64_t>(rng() % 2);  // ~12 events per us on average
  }
  return events;
}

struct Packet {
  std::vector<uint8_t> payload;
  uint64_t time_base = 0;
  size_t events = 0;
};

std::vector<Packet> encode_packets(const std::vector<Event>& events, Encoding encoding) {
  auto encoder = make_encoder(encoding);
  std::vector<Packet> packets;
  for (size_t i = 0; i < events.size(); i += kEventsPerPacket) {
    const auto chunk = std::span(events).subspan(i, std::min(kEventsPerPacket, events.size() - i));
    Packet p;
    p.time_base = encoder->encode(chunk, p.payload);
    p.events = chunk.size();
    packets.push_back(std::move(p));
  }
  return packets;
}

// libcaer has no encoder (it is camera output only): pack it here.
std::vector<Packet> libcaer_packets(const std::vector<Event>& events) {
  std::vector<Packet> packets;
  for (size_t i = 0; i < events.size(); i += kEventsPerPacket) {
    Packet p;
    const size_t end = std::min(events.size(), i + kEventsPerPacket);
    p.time_base = static_cast<uint64_t>(events[i].t_ns);
    for (size_t k = i; k < end; ++k) {
      const Event& e = events[k];
      const uint32_t data = 1U | (uint32_t{e.p} << 1) | (uint32_t{e.y} << 2) | (uint32_t{e.x} << 17);
      const auto ts = static_cast<uint32_t>((e.t_ns - events[i].t_ns) / 1000);
      for (int b = 0; b < 4; ++b) p.payload.push_back(static_cast<uint8_t>(data >> (8 * b)));
      for (int b = 0; b < 4; ++b) p.payload.push_back(static_cast<uint8_t>(ts >> (8 * b)));
    }
    p.events = end - i;
    packets.push_back(std::move(p));
  }
  return packets;
}

const std::vector<Event>& stream() {
  static const std::vector<Event> events = make_stream(kEventsPerPacket * kPackets, kSensor, 42);
  return events;
}

void run_decode(benchmark::State& state, Encoding encoding, const std::vector<Packet>& packets) {
  auto decoder = make_decoder(encoding, kSensor);
  std::vector<Event> out;
  out.reserve(kEventsPerPacket * 2);
  size_t events = 0;
  size_t bytes = 0;
  for (auto _ : state) {
    for (const Packet& p : packets) {
      out.clear();
      const DecodeStats stats = decoder->decode(p.payload, p.time_base, out);
      if (stats.events != p.events) state.SkipWithError("decoded event count differs");
      benchmark::DoNotOptimize(out.data());
      events += p.events;
      bytes += p.payload.size();
    }
    decoder->reset();
  }
  state.SetItemsProcessed(static_cast<int64_t>(events));
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
  state.counters["bytes_per_event"] =
      static_cast<double>(bytes) / static_cast<double>(std::max<size_t>(events, 1));
}

void BM_DecodeMono(benchmark::State& state) {
  static const auto packets = encode_packets(stream(), Encoding::Mono);
  run_decode(state, Encoding::Mono, packets);
}
void BM_DecodeEvt3(benchmark::State& state) {
  static const auto packets = encode_packets(stream(), Encoding::Evt3);
  run_decode(state, Encoding::Evt3, packets);
}
void BM_DecodeLibcaer(benchmark::State& state) {
  static const auto packets = libcaer_packets(stream());
  run_decode(state, Encoding::Libcaer, packets);
}

void run_encode(benchmark::State& state, Encoding encoding) {
  const auto& events = stream();
  auto encoder = make_encoder(encoding);
  std::vector<uint8_t> payload;
  size_t count = 0;
  for (auto _ : state) {
    encoder->reset();
    for (size_t i = 0; i < events.size(); i += kEventsPerPacket) {
      const auto chunk = std::span(events).subspan(i, std::min(kEventsPerPacket, events.size() - i));
      benchmark::DoNotOptimize(encoder->encode(chunk, payload));
      count += chunk.size();
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(count));
}

void BM_EncodeMono(benchmark::State& state) { run_encode(state, Encoding::Mono); }
void BM_EncodeEvt3(benchmark::State& state) { run_encode(state, Encoding::Evt3); }

// The paper's path: 10,000-event windows of a DAVIS240 stream into the 191 x 255 plane.
const std::vector<Event>& davis_window() {
  static const std::vector<Event> events = make_stream(kDefaultWindowEvents, {240, 180}, 7);
  return events;
}

void BM_CountWindows(benchmark::State& state) {
  const auto& events = stream();
  CountWindower windower;
  size_t windows = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < events.size(); i += kEventsPerPacket) {
      windower.push(std::span(events).subspan(i, std::min(kEventsPerPacket, events.size() - i)),
                    [&](const Window& w) { windows += w.events.size() > 0 ? 1 : 0; });
    }
  }
  benchmark::DoNotOptimize(windows);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(events.size()));
}

void BM_PlaneHistogram(benchmark::State& state) {
  const PlaneMapping mapping({240, 180}, static_cast<PlaneMapping::Mode>(state.range(0)));
  for (auto _ : state) {
    const Histogram h = mapping.histogram(davis_window());
    benchmark::DoNotOptimize(h.data().data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(kDefaultWindowEvents));
}

void BM_SparseInput(benchmark::State& state) {
  const PlaneMapping mapping({240, 180}, static_cast<PlaneMapping::Mode>(state.range(0)));
  size_t sites = 0;
  for (auto _ : state) {
    const SparseInput input = make_sparse_input(davis_window(), mapping);
    sites = input.size();
    benchmark::DoNotOptimize(input.features.data());
  }
  state.counters["sites"] = static_cast<double>(sites);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(kDefaultWindowEvents));
}

BENCHMARK(BM_DecodeMono)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeEvt3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeLibcaer)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EncodeMono)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EncodeEvt3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CountWindows)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlaneHistogram)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);  // 0 pad, 1 resize
BENCHMARK(BM_SparseInput)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace evrace::events
