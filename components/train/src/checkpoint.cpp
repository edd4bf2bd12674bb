#include "evrace/train/checkpoint.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "evrace/nn/binary_io.hpp"
#include "evrace/nn/model_file.hpp"

namespace evrace::train {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kFormat = 1;
constexpr char kHiddenMagic[8] = {'E', 'V', 'H', 'I', 'D', 'D', 'N', '1'};

json config_json(const nn::ModelConfig& c) {
  return {{"rows", c.rows},
          {"cols", c.cols},
          {"input_channels", c.input_channels},
          {"channels", {c.channels[0], c.channels[1], c.channels[2], c.channels[3], c.channels[4]}},
          {"reduce_channels", c.reduce_channels},
          {"hidden_features", c.hidden_features},
          {"boxes_per_cell", c.boxes_per_cell},
          {"classes", c.classes}};
}

nn::ModelConfig config_from(const json& j) {
  nn::ModelConfig c;
  c.rows = j.at("rows").get<int32_t>();
  c.cols = j.at("cols").get<int32_t>();
  c.input_channels = j.at("input_channels").get<int32_t>();
  for (size_t i = 0; i < 5; ++i) c.channels[i] = j.at("channels").at(i).get<int32_t>();
  c.reduce_channels = j.at("reduce_channels").get<int32_t>();
  c.hidden_features = j.at("hidden_features").get<int32_t>();
  c.boxes_per_cell = j.at("boxes_per_cell").get<int32_t>();
  c.classes = j.at("classes").get<int32_t>();
  return c;
}

// NaN is not JSON: stored as null.
json number(double v) { return std::isnan(v) ? json() : json(v); }
double number_from(const json& j) { return j.is_null() ? std::nan("") : j.get<double>(); }

void write_hidden(const fs::path& path, const nn::RecurrentState& state) {
  std::vector<uint8_t> out(kHiddenMagic, kHiddenMagic + 8);
  const bool empty = state.empty();
  nn::binio::put<uint8_t>(out, empty ? 0 : 1);
  if (!empty) {
    const nn::ActiveSet& s = *state.h.sites;
    nn::binio::put<int32_t>(out, s.rows());
    nn::binio::put<int32_t>(out, s.cols());
    nn::binio::put<int32_t>(out, s.batch_size());
    nn::binio::put<int32_t>(out, state.h.channels);
    nn::binio::put<int64_t>(out, s.size());
    for (const nn::Site& site : s.sites()) {
      nn::binio::put<int32_t>(out, site.batch);
      nn::binio::put<int32_t>(out, site.row);
      nn::binio::put<int32_t>(out, site.col);
    }
    nn::binio::put_bytes(out, state.h.values.data(), static_cast<size_t>(state.h.values.size()) * sizeof(float));
  }
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
  if (!f) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

void read_hidden(const fs::path& path, nn::RecurrentState& state) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open (checkpoint without recurrent state)", path.string()));
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  nn::binio::Reader r(bytes.data(), bytes.size(), path.string());
  char magic[8];
  r.bytes(magic, 8, "magic");
  if (std::memcmp(magic, kHiddenMagic, 8) != 0) throw std::runtime_error(fmt::format("{}: not a hidden-state file", path.string()));
  if (r.get<uint8_t>("flag") == 0) {
    state.reset();
    return;
  }
  const int32_t rows = r.get<int32_t>("rows"), cols = r.get<int32_t>("cols"), batch = r.get<int32_t>("batch");
  const int32_t channels = r.get<int32_t>("channels");
  const int64_t n = r.get<int64_t>("site count");
  if (n < 0 || channels <= 0 || n > static_cast<int64_t>(bytes.size())) {
    throw std::runtime_error(fmt::format("{}: bad site count {} or channels {}", path.string(), n, channels));
  }
  std::vector<nn::Site> sites(static_cast<size_t>(n));
  for (nn::Site& s : sites) {
    s.batch = r.get<int32_t>("site");
    s.row = r.get<int32_t>("site");
    s.col = r.get<int32_t>("site");
  }
  nn::Matrix values(n, channels);
  r.bytes(values.data(), static_cast<size_t>(values.size()) * sizeof(float), "values");
  state.h = nn::make_sparse(nn::ActiveSet::create(rows, cols, batch, std::move(sites)), std::move(values));
}

json meta_json(const CheckpointMeta& m) {
  json j;
  j["format"] = kFormat;
  j["stage"] = m.stage;
  j["architecture"] = m.architecture;
  j["config"] = config_json(m.config);
  j["seed"] = m.seed;
  j["lanes"] = m.lanes;
  j["tbptt"] = m.tbptt;
  j["window_events"] = m.window_events;
  j["mapping"] = m.mapping;
  j["freeze_backbone"] = m.freeze_backbone;
  j["lr_scales"] = m.lr_scales;
  j["recycle_dormant_every"] = m.recycle_dormant_every;
  j["dormant_fired"] = m.dormant_fired;
  j["dormant_windows"] = m.dormant_windows;
  j["recycles"] = m.recycles;
  j["recordings"] = m.recordings;
  j["update"] = m.update;
  j["step"] = m.step;
  json pos = json::array();
  for (const LanePosition& p : m.positions) pos.push_back({p.sequence, p.window});
  j["positions"] = pos;
  json losses = json::array();
  for (const LossRecord& l : m.losses) {
    losses.push_back({l.update, l.windows, l.epoch, l.learning_rate, l.total, l.coord, l.size, l.confidence, l.noobj,
                      l.classification, l.truth_boxes});
  }
  j["losses"] = losses;
  json val = json::array();
  for (const ValRecord& v : m.validation) val.push_back({v.update, v.epoch, number(v.ap), v.true_positives, v.false_positives});
  j["validation"] = val;
  return j;
}

}  // namespace

void save_checkpoint(const fs::path& dir, LaneModel& model, const nn::Adam& adam, const CheckpointMeta& meta) {
  const fs::path partial = dir.string() + ".partial";
  fs::remove_all(partial);
  fs::create_directories(partial);
  nn::save_model(partial / "model.evnn", model.model());
  {
    std::ofstream f(partial / "adam.bin", std::ios::binary);
    adam.save(f);
    if (!f) throw std::runtime_error(fmt::format("cannot write {}", (partial / "adam.bin").string()));
  }
  if (model.recurrent()) write_hidden(partial / "hidden.bin", model.state());
  {
    std::ofstream f(partial / "state.json");
    f << meta_json(meta).dump(1) << "\n";
    if (!f) throw std::runtime_error(fmt::format("cannot write {}", (partial / "state.json").string()));
  }
  fs::remove_all(dir);
  fs::rename(partial, dir);
}

CheckpointMeta read_checkpoint_meta(const fs::path& dir) {
  const fs::path path = dir / "state.json";
  std::ifstream f(path);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open (no checkpoint to resume from)", path.string()));
  CheckpointMeta m;
  try {
    const json j = json::parse(f);
    if (j.at("format").get<int>() != kFormat) {
      throw std::runtime_error(fmt::format("format {} (expected {})", j.at("format").dump(), kFormat));
    }
    m.stage = j.at("stage").get<std::string>();
    m.architecture = j.at("architecture").get<std::string>();
    m.config = config_from(j.at("config"));
    m.seed = j.at("seed").get<uint64_t>();
    m.lanes = j.at("lanes").get<int32_t>();
    m.tbptt = j.at("tbptt").get<int32_t>();
    m.window_events = j.at("window_events").get<uint64_t>();
    m.mapping = j.at("mapping").get<std::string>();
    m.freeze_backbone = j.at("freeze_backbone").get<bool>();
    m.lr_scales = j.value("lr_scales", std::string());  // absent before --lr-scale existed
    // absent before --recycle-dormant existed
    m.recycle_dormant_every = j.value("recycle_dormant_every", int64_t{0});
    m.dormant_fired = j.value("dormant_fired", std::vector<int64_t>());
    m.dormant_windows = j.value("dormant_windows", int64_t{0});
    m.recycles = j.value("recycles", std::vector<std::pair<int64_t, int64_t>>());
    m.recordings = j.at("recordings").get<std::vector<std::string>>();
    m.update = j.at("update").get<int64_t>();
    m.step = j.at("step").get<int64_t>();
    for (const json& p : j.at("positions")) m.positions.push_back({p.at(0).get<uint64_t>(), p.at(1).get<uint64_t>()});
    for (const json& l : j.at("losses")) {
      m.losses.push_back({l.at(0).get<int64_t>(), l.at(1).get<int64_t>(), l.at(2).get<double>(), l.at(3).get<double>(),
                          l.at(4).get<double>(), l.at(5).get<double>(), l.at(6).get<double>(), l.at(7).get<double>(),
                          l.at(8).get<double>(), l.at(9).get<double>(), l.at(10).get<int64_t>()});
    }
    for (const json& v : j.at("validation")) {
      m.validation.push_back({v.at(0).get<int64_t>(), v.at(1).get<double>(), number_from(v.at(2)),
                              v.at(3).get<int64_t>(), v.at(4).get<int64_t>()});
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
  return m;
}

void check_resumable(const CheckpointMeta& saved, const CheckpointMeta& now, const fs::path& dir) {
  auto differ = [&](const char* key, const std::string& a, const std::string& b) {
    if (a != b) {
      throw std::runtime_error(fmt::format("{}: cannot resume: checkpoint has {} = {}, this run has {}",
                                           (dir / "state.json").string(), key, a, b));
    }
  };
  differ("stage", saved.stage, now.stage);
  differ("architecture", saved.architecture, now.architecture);
  differ("config", config_json(saved.config).dump(), config_json(now.config).dump());
  differ("seed", std::to_string(saved.seed), std::to_string(now.seed));
  differ("lanes", std::to_string(saved.lanes), std::to_string(now.lanes));
  differ("tbptt", std::to_string(saved.tbptt), std::to_string(now.tbptt));
  differ("window_events", std::to_string(saved.window_events), std::to_string(now.window_events));
  differ("mapping", saved.mapping, now.mapping);
  differ("freeze_backbone", saved.freeze_backbone ? "true" : "false", now.freeze_backbone ? "true" : "false");
  differ("lr_scales", "'" + saved.lr_scales + "'", "'" + now.lr_scales + "'");
  differ("recycle_dormant_every", std::to_string(saved.recycle_dormant_every), std::to_string(now.recycle_dormant_every));
  differ("recordings", json(saved.recordings).dump(), json(now.recordings).dump());
}

void load_checkpoint_state(const fs::path& dir, LaneModel& model, nn::Adam& adam) {
  nn::load_model(dir / "model.evnn", model.model());
  const fs::path adam_path = dir / "adam.bin";
  std::ifstream f(adam_path, std::ios::binary);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot open", adam_path.string()));
  adam.load(f, adam_path.string());
  if (model.recurrent()) read_hidden(dir / "hidden.bin", model.state());
}

}  // namespace evrace::train
