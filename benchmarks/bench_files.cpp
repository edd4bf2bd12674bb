// Recording-file read (and write) throughput, in Mev/s. Files are generated once per run into a
// temporary folder (5 M events each, 2 M for text) and are in the page cache when measured, so
// the figures are parse/decode speed, not disk speed. Stream: 640 x 480, ~12 events per us,
// half of the events in short row runs (an edge sweeping the sensor; evt3 vectors use them).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "evrace/events/codec.hpp"
#include "evrace/events/files.hpp"

namespace evrace::events {
namespace {

namespace fs = std::filesystem;

constexpr size_t kEvents = 5'000'000;
constexpr size_t kTextEvents = 2'000'000;
constexpr Resolution kSensor{640, 480};

std::vector<Event> make_stream(size_t n) {
  std::mt19937 rng(7);
  std::vector<Event> events;
  events.reserve(n);
  int64_t t_ns = 1'000'000;
  while (events.size() < n) {
    const auto y = static_cast<uint16_t>(rng() % kSensor.height);
    auto x = static_cast<uint16_t>(rng() % kSensor.width);
    const auto p = static_cast<uint8_t>(rng() % 2);
    const uint32_t run = (rng() % 2 == 0) ? 1 + static_cast<uint32_t>(rng() % 10) : 1;
    for (uint32_t k = 0; k < run && x < kSensor.width && events.size() < n; ++k) {
      events.push_back(Event{t_ns, x, y, p});
      x = static_cast<uint16_t>(x + 1 + rng() % 2);
    }
    t_ns += 1000 * static_cast<int64_t>(rng() % 2);
  }
  return events;
}

void put_u32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xFF);
}

// EVT 2.0 as a Gen3 camera writes it (TIME_HIGH when bits 6+ change, then CD words).
void write_evt2(const fs::path& path, const std::vector<Event>& events) {
  std::string s = "% evt 2.0\n% geometry 640x480\n% end\n";
  uint64_t last_high = UINT64_MAX;
  for (const auto& e : events) {
    const auto t_us = static_cast<uint64_t>(e.t_ns / 1000);
    if ((t_us >> 6) != last_high) {
      put_u32(s, 0x80000000u | static_cast<uint32_t>((t_us >> 6) & 0x0FFFFFFF));
      last_high = t_us >> 6;
    }
    put_u32(s, uint32_t{e.p} << 28 | static_cast<uint32_t>(t_us & 0x3F) << 22 | uint32_t{e.x} << 11 | e.y);
  }
  std::ofstream(path, std::ios::binary).write(s.data(), static_cast<std::streamsize>(s.size()));
}

// EVT 3.0 through the codec's encoder, 1 ms packets back to back (the encoder writes absolute
// time words, so the concatenation is one valid stream).
bool write_evt3(const fs::path& path, const std::vector<Event>& events) {
  auto encoder = make_encoder(Encoding::Evt3);
  if (!encoder) return false;
  std::ofstream out(path, std::ios::binary);
  out << "% evt 3.0\n% format EVT3;height=480;width=640\n% end\n";
  std::vector<uint8_t> payload;
  size_t begin = 0;
  while (begin < events.size()) {
    size_t end = begin;
    const int64_t packet_end = events[begin].t_ns + 1'000'000;
    while (end < events.size() && events[end].t_ns < packet_end) ++end;
    encoder->encode(std::span<const Event>(events).subspan(begin, end - begin), payload);
    out.write(reinterpret_cast<const char*>(payload.data()), static_cast<std::streamsize>(payload.size()));
    begin = end;
  }
  return true;
}

struct BenchFiles {
  fs::path dir;
  std::vector<Event> events;
  fs::path dat, evt2, evt3, text;
  bool have_evt3 = false;

  BenchFiles() {
    dir = fs::temp_directory_path() / ("evrace_bench_files_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    events = make_stream(kEvents);
    dat = dir / "stream.dat";
    evt2 = dir / "stream_evt2.raw";
    evt3 = dir / "stream_evt3.raw";
    text = dir / "stream.txt";
    auto w = open_writer(dat, kSensor);
    w->write(events);
    w->close();
    write_evt2(evt2, events);
    have_evt3 = write_evt3(evt3, events);
    auto t = open_writer(text, kSensor);
    t->write(std::span<const Event>(events).first(kTextEvents));
    t->close();
  }
  ~BenchFiles() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

BenchFiles& files() {
  static BenchFiles instance;
  return instance;
}

void read_whole(benchmark::State& state, const fs::path& path, size_t expected) {
  uint64_t events = 0;
  for (auto _ : state) {
    auto reader = open_reader(path);
    std::vector<Event> chunk;
    events = 0;
    while (reader->read(chunk, 1 << 16)) {
      events += chunk.size();
      benchmark::DoNotOptimize(chunk.data());
    }
  }
  if (events != expected) state.SkipWithError("wrong event count");
  state.SetItemsProcessed(static_cast<int64_t>(events * state.iterations()));
  state.SetBytesProcessed(static_cast<int64_t>(fs::file_size(path) * state.iterations()));
  state.counters["Mev/s"] =
      benchmark::Counter(static_cast<double>(events) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ReadDat(benchmark::State& state) { read_whole(state, files().dat, kEvents); }
void BM_ReadRawEvt2(benchmark::State& state) { read_whole(state, files().evt2, kEvents); }
void BM_ReadRawEvt3(benchmark::State& state) {
  if (!files().have_evt3) {
    state.SkipWithError("no evt3 encoder to generate the file");
    return;
  }
  read_whole(state, files().evt3, kEvents);
}
void BM_ReadText(benchmark::State& state) { read_whole(state, files().text, kTextEvents); }

void write_whole(benchmark::State& state, const char* name, size_t n) {
  const auto& all = files().events;
  const auto path = files().dir / name;
  for (auto _ : state) {
    auto w = open_writer(path, kSensor);
    w->write(std::span<const Event>(all).first(n));
    w->close();
  }
  state.counters["Mev/s"] =
      benchmark::Counter(static_cast<double>(n) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_WriteDat(benchmark::State& state) { write_whole(state, "out.dat", kEvents); }
void BM_WriteText(benchmark::State& state) { write_whole(state, "out.txt", kTextEvents); }

BENCHMARK(BM_ReadDat)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadRawEvt2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadRawEvt3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadText)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteDat)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteText)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace evrace::events
