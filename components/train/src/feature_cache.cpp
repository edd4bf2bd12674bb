#include "evrace/train/feature_cache.hpp"

#include <fstream>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "evrace/train/lane_model.hpp"

namespace evrace::train {

namespace {

// MemAvailable of /proc/meminfo in bytes; 0 where it cannot be read (no check then).
uint64_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  uint64_t kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit) {
    if (key == "MemAvailable:") return kib * 1024;
  }
  return 0;
}

}  // namespace

FeatureCache FeatureCache::build(nn::WindowNetwork& model, const std::vector<Recording>& recordings,
                                 const WindowOptions& options, nn::ThreadPool* pool,
                                 const std::function<void(uint64_t, uint64_t)>& progress, uint64_t limit_bytes) {
  FeatureCache cache;
  cache.rows_ = model.config().grid_rows();
  cache.cols_ = model.config().grid_cols();
  cache.channels_ = model.config().reduce_channels;
  uint64_t total = 0;
  for (const Recording& r : recordings) total += count_windows(r, options.window_events);
  // A data set too large for memory fails here, in a second, not after minutes of features.
  const uint64_t per_window = static_cast<uint64_t>(cache.rows_) * static_cast<uint64_t>(cache.cols_) *
                              (sizeof(nn::Site) + sizeof(float) * static_cast<uint64_t>(cache.channels_));
  const uint64_t limit = limit_bytes > 0 ? limit_bytes : available_memory_bytes();
  if (limit > 0 && total * per_window > limit) {
    throw std::runtime_error(fmt::format(
        "--freeze-backbone: the backbone features of {} windows take up to {:.2f} GB, more than the {:.2f} GB {}; "
        "train fewer recordings or without --freeze-backbone",
        total, static_cast<double>(total * per_window) / 1e9, static_cast<double>(limit) / 1e9,
        limit_bytes > 0 ? "allowed" : "of memory available"));
  }
  nn::RunOptions run;  // eval mode: running batch-norm statistics, nothing recorded
  run.pool = pool;
  uint64_t done = 0;
  // Fixed chunks of consecutive windows of one recording: the same batches at every run (so a
  // resumed run reads the same bits), and 1.2x faster than one window at a time.
  constexpr size_t chunk = 16;
  std::vector<LabeledWindow> ws(chunk);
  cache.windows_.resize(recordings.size());
  for (size_t r = 0; r < recordings.size(); ++r) {
    RecordingWindowReader reader(recordings[r], options);
    bool more = true;
    while (more) {
      size_t n = 0;
      while (n < chunk && (more = reader.next(ws[n]))) ++n;
      if (n == 0) break;
      std::vector<const std::vector<events::Event>*> evs;
      std::vector<const events::PlaneMapping*> maps;
      for (size_t i = 0; i < n; ++i) {
        evs.push_back(&ws[i].events);
        maps.push_back(&reader.mapping());
      }
      const nn::Tensor x = model.backbone().forward(make_batch_input(evs, maps), run);
      std::vector<Window> stored(n);
      for (int32_t i = 0; i < x.sites->size(); ++i) {
        nn::Site s = x.sites->sites()[static_cast<size_t>(i)];
        Window& w = stored[static_cast<size_t>(s.batch)];
        s.batch = 0;
        w.sites.push_back(s);
        w.values.insert(w.values.end(), x.values.row(i).data(), x.values.row(i).data() + x.values.cols());
      }
      for (Window& w : stored) cache.windows_[r].push_back(std::move(w));
      done += n;
      if (progress) progress(done, total);
    }
  }
  return cache;
}

nn::Tensor FeatureCache::gather(const std::vector<size_t>& recordings, const std::vector<uint64_t>& windows) const {
  if (recordings.size() != windows.size()) throw std::invalid_argument("FeatureCache::gather: one window per lane");
  std::vector<const Window*> picked;
  size_t sites = 0;
  for (size_t l = 0; l < recordings.size(); ++l) {
    if (recordings[l] >= windows_.size() || windows[l] >= windows_[recordings[l]].size()) {
      throw std::out_of_range(fmt::format("feature cache: recording {} window {} was not cached", recordings[l], windows[l]));
    }
    picked.push_back(&windows_[recordings[l]][windows[l]]);
    sites += picked.back()->sites.size();
  }
  std::vector<nn::Site> all;
  all.reserve(sites);
  nn::Matrix values(static_cast<Eigen::Index>(sites), channels_);
  Eigen::Index row = 0;
  for (size_t l = 0; l < picked.size(); ++l) {
    for (nn::Site s : picked[l]->sites) {
      s.batch = static_cast<int32_t>(l);
      all.push_back(s);
    }
    const auto n = static_cast<Eigen::Index>(picked[l]->sites.size());
    values.middleRows(row, n) =
        Eigen::Map<const nn::Matrix>(picked[l]->values.data(), n, static_cast<Eigen::Index>(channels_));
    row += n;
  }
  nn::Tensor t = nn::make_sparse(
      nn::ActiveSet::create(rows_, cols_, static_cast<int32_t>(picked.size()), std::move(all)), std::move(values));
  return t;
}

uint64_t FeatureCache::windows() const {
  uint64_t n = 0;
  for (const auto& r : windows_) n += r.size();
  return n;
}

uint64_t FeatureCache::bytes() const {
  uint64_t n = 0;
  for (const auto& r : windows_) {
    for (const Window& w : r) n += w.sites.size() * sizeof(nn::Site) + w.values.size() * sizeof(float);
  }
  return n;
}

}  // namespace evrace::train
