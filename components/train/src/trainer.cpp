#include "evrace/train/trainer.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "evrace/detector/detector_model.hpp"
#include "evrace/nn/model_file.hpp"
#include "evrace/nn/random.hpp"
#include "evrace/nn/yolo.hpp"
#include "evrace/train/dormant_units.hpp"
#include "evrace/train/feature_cache.hpp"
#include "evrace/viz/plot.hpp"

namespace evrace::train {

namespace fs = std::filesystem;

namespace {

void check_options(const TrainOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("evrace train: " + what); };
  if (o.lanes < 1) bad(fmt::format("--lanes {} must be at least 1", o.lanes));
  if (o.tbptt < 1) bad(fmt::format("--tbptt {} must be at least 1", o.tbptt));
  if (o.threads < 1) bad(fmt::format("--threads {} must be at least 1", o.threads));
  if (!(o.learning_rate > 0.0)) bad(fmt::format("--lr {} must be positive", o.learning_rate));
  if (!(o.lr_gamma > 0.0)) bad(fmt::format("--lr-gamma {} must be positive", o.lr_gamma));
  if (o.lr_step_updates < 0) bad(fmt::format("--lr-step {} must not be negative", o.lr_step_updates));
  if (o.warmup_updates < 0) bad(fmt::format("--warmup {} must not be negative", o.warmup_updates));
  if (!(o.output_init_std >= 0.0)) bad(fmt::format("--output-init-std {} must not be negative", o.output_init_std));
  if (o.recycle_dormant_every < 0) bad(fmt::format("--recycle-dormant {} must not be negative", o.recycle_dormant_every));
  if (o.windows < 0) bad(fmt::format("--windows {} must not be negative", o.windows));
  if (o.windows == 0 && !(o.epochs > 0.0)) bad(fmt::format("--epochs {} must be positive", o.epochs));
  if (o.out.empty()) bad("--out RUN_DIR is required");
  if (o.freeze_backbone && !stage_info(o.stage).recurrent) {
    bad(fmt::format("--freeze-backbone applies to the recurrent stages only, not {}", stage_info(o.stage).name));
  }
  for (const LrScale& s : o.lr_scales) {
    if (s.prefix.empty()) bad("--lr-scale needs a parameter-name prefix before '='");
    if (!(s.factor > 0.0) || !std::isfinite(s.factor)) {
      bad(fmt::format("--lr-scale {}={} must be finite and positive", s.prefix, s.factor));
    }
  }
}

// A model file, a run folder (its model.evnn) or a checkpoint folder (its model.evnn).
fs::path resolve_init(const fs::path& init) {
  std::error_code ec;
  if (fs::is_directory(init, ec)) {
    for (const fs::path& p : {init / "model.evnn", init / "checkpoint" / "model.evnn"}) {
      if (fs::is_regular_file(p, ec)) return p;
    }
    throw std::runtime_error(fmt::format("--init {}: folder holds neither model.evnn nor checkpoint/model.evnn", init.string()));
  }
  if (!fs::is_regular_file(init, ec)) throw std::runtime_error(fmt::format("--init {}: no such file", init.string()));
  return init;
}

bool is_backbone(const std::string& name) { return name.rfind("block", 0) == 0 || name.rfind("reduce.", 0) == 0; }

std::string mapping_name(events::PlaneMapping::Mode m) { return m == events::PlaneMapping::Mode::Pad ? "pad" : "resize"; }

// "<data folder> (datagen <preset>, seed <seed>)" from the folder's manifest.json (or its
// parent's, for a split folder), else the folder alone.
std::string training_data(const fs::path& data) {
  for (const fs::path& dir : {data, data.parent_path()}) {
    const fs::path manifest = dir / "manifest.json";
    std::error_code ec;
    if (dir.empty() || !fs::is_regular_file(manifest, ec)) continue;
    try {
      std::ifstream in(manifest);
      const nlohmann::json j = nlohmann::json::parse(in);
      return fmt::format("{} (datagen {}, seed {})", data.filename().string(), j.at("preset").get<std::string>(),
                         j.at("seed").get<int64_t>());
    } catch (const std::exception&) {
      break;  // not a datagen manifest: the name alone
    }
  }
  return data.filename().string();
}

// What the trained model expects of its caller, written into model.evnn.
nn::ModelMetadata model_metadata(const TrainOptions& o, const std::vector<Recording>& recordings) {
  detector::ModelContract c;
  c.window_events = o.window.window_events;
  c.plane_mapping = o.window.mapping;
  c.label_policy = o.window.labels;
  if (!recordings.empty()) c.sensor = RecordingWindowReader(recordings.front(), o.window).mapping().sensor();
  c.recipe = o.recipe.empty() ? fmt::format("evrace train --stage {}", stage_info(o.stage).name) : o.recipe;
  c.training_data = training_data(o.data);
  return detector::to_metadata(c);
}

ValRecord validate(LaneModel& model, const std::vector<Recording>& val, const TrainOptions& o, int64_t update,
                   double epoch) {
  EvalOptions eo;
  eo.windows = o.window;
  eo.max_windows_per_recording = o.val_max_windows;
  EvalReport r;
  if (evaluation_workers(o.threads, val.size()) > 1) {
    // Whole recordings side by side, each worker on its own copy of the model (evaluator.hpp):
    // the same report bit for bit, and both cores busy (one window keeps two engine threads
    // only 1.13x as busy as one). The copy goes through an fp32 model file, which is lossless.
    const fs::path copy = o.out / "val_model.evnn.partial";
    nn::save_model(copy, model.model());
    try {
      // fp32 weights, as the model is trained (no half copies): the same bits as the one-thread path.
      r = evaluate_parallel([&copy](int threads) { return detector::load_detector_model(copy, threads, false); }, val,
                            eo, o.threads, "val");
    } catch (...) {
      fs::remove(copy);  // a corrupt val recording: the error goes on, the copy does not stay behind
      throw;
    }
    fs::remove(copy);
  } else {
    // The detector's path on the trained network itself, with a state of its own (the training
    // lanes' state is not touched).
    detector::DetectorModel view(model.model(), o.threads, "val");
    r = evaluate(view, val, eo, "val");
  }
  return {update, epoch, r.overall.ap, r.overall.true_positives, r.overall.false_positives};
}

void write_val_csv(const fs::path& path, const std::vector<ValRecord>& val) {
  std::ofstream f(path);
  f << "update,epoch,ap,tp,fp\n";
  for (const ValRecord& v : val) {
    f << fmt::format("{},{:.6f},{},{},{}\n", v.update, v.epoch, std::isnan(v.ap) ? "" : fmt::format("{:.9g}", v.ap),
                     v.true_positives, v.false_positives);
  }
  if (!f) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

}  // namespace

void write_loss_csv(const fs::path& path, const std::vector<LossRecord>& losses) {
  std::ofstream f(path);
  f << "update,windows,epoch,lr,loss,coord,size,confidence,noobj,class,truth_boxes\n";
  for (const LossRecord& l : losses) {
    f << fmt::format("{},{},{:.6f},{:.6g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", l.update, l.windows, l.epoch,
                     l.learning_rate, l.total, l.coord, l.size, l.confidence, l.noobj, l.classification, l.truth_boxes);
  }
  if (!f) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

void write_loss_png(const fs::path& path, const std::vector<LossRecord>& losses) {
  std::vector<viz::Series> s(6);
  const char* names[] = {"total", "coord", "size", "confidence", "noobj", "class"};
  for (size_t i = 0; i < s.size(); ++i) s[i].name = names[i];
  for (const LossRecord& l : losses) {
    const double x = static_cast<double>(l.update);
    const double v[] = {l.total, l.coord, l.size, l.confidence, l.noobj, l.classification};
    for (size_t i = 0; i < s.size(); ++i) {
      s[i].x.push_back(x);
      s[i].y.push_back(v[i]);
    }
  }
  viz::PlotOptions o;
  o.title = "YOLO loss per update";
  o.x_label = "update";
  o.y_label = "loss (log)";
  o.log_y = true;
  if (losses.size() < 2) {
    o.x_min = 0.0;
    o.x_max = losses.empty() ? 1.0 : static_cast<double>(losses.back().update) + 1.0;
  }
  viz::write_line_plot(path, s, o);
}

LrScale parse_lr_scale(const std::string& text) {
  const size_t eq = text.find('=');
  auto bad = [&] {
    throw std::invalid_argument(fmt::format("--lr-scale '{}': expected PREFIX=FACTOR, e.g. head.fc1=0.3", text));
  };
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) bad();
  LrScale s;
  s.prefix = text.substr(0, eq);
  const std::string number = text.substr(eq + 1);
  size_t used = 0;
  try {
    s.factor = std::stod(number, &used);
  } catch (const std::exception&) {
    bad();
  }
  if (used != number.size()) bad();
  return s;
}

std::vector<double> learning_rate_scales(const std::vector<LrScale>& scales, const std::vector<std::string>& names) {
  std::vector<double> out(names.size(), 1.0);
  std::vector<size_t> matched_length(names.size(), 0);
  for (const LrScale& s : scales) {
    bool any = false;
    for (size_t k = 0; k < names.size(); ++k) {
      if (names[k].rfind(s.prefix, 0) != 0) continue;
      any = true;
      if (s.prefix.size() >= matched_length[k]) {  // the longest prefix decides (a repeat: the last)
        matched_length[k] = s.prefix.size();
        out[k] = s.factor;
      }
    }
    if (!any) {
      std::string first = names.empty() ? std::string("none") : names.front();
      throw std::invalid_argument(fmt::format("--lr-scale {}={}: no trained parameter's name starts with '{}' "
                                              "({} trained parameters, the first {})",
                                              s.prefix, s.factor, s.prefix, names.size(), first));
    }
  }
  return out;
}

double learning_rate_at(const TrainOptions& o, int64_t update) {
  double lr = o.learning_rate;
  if (o.lr_step_updates > 0) lr *= std::pow(o.lr_gamma, static_cast<double>(update / o.lr_step_updates));
  if (update < o.warmup_updates) lr *= static_cast<double>(update + 1) / static_cast<double>(o.warmup_updates);
  return lr;
}

TrainResult run_training(const TrainOptions& o, const std::function<void(const TrainProgress&)>& progress) {
  check_options(o);
  const StageInfo& info = stage_info(o.stage);
  const std::vector<Recording> recordings = scan_recordings(split_folder(o.data, "train"));
  std::vector<Recording> val;
  const fs::path val_dir = split_folder(o.data, "val");
  if (o.validate && !val_dir.empty()) val = scan_recordings(val_dir);

  // The model: from scratch, or from --init (whose file fixes the sizes).
  const std::string arch = info.recurrent ? "recurrent_detector" : "sparse_vgg";
  if (info.needs_init && o.init.empty()) {
    throw std::invalid_argument(fmt::format("evrace train: stage {} needs --init (a trained {} model: {})", info.name,
                                            info.init_architecture, info.description));
  }
  nn::ModelConfig config = o.config;
  fs::path init;
  std::string init_arch;
  if (!o.init.empty()) {
    init = resolve_init(o.init);
    const nn::ModelFileHeader header = nn::read_model_header(init);
    const std::string wanted = info.init_architecture[0] != '\0' ? info.init_architecture : arch;
    if (header.architecture != wanted) {
      throw std::runtime_error(fmt::format("--init {}: architecture {}, stage {} needs {}", init.string(),
                                           header.architecture, info.name, wanted));
    }
    config = header.config;
    init_arch = header.architecture;
  }
  LaneModel model(arch, config);
  model.model().initialize(o.seed);
  if (init.empty()) {
    if (o.output_init_std > 0.0) {
      nn::Random rng(o.seed ^ 0x6f75747075745f69ULL);  // its own stream: the rest stays as initialise() made it
      for (const nn::Parameter& p : model.model().parameters()) {
        if (p.name == "head.fc2.weight") nn::fill_normal(*p.value, rng, o.output_init_std);
      }
    }
  } else {
    if (init_arch != arch) {
      LaneModel source = LaneModel::load(init);
      nn::carry_over_weights(source.model(), model.model());
    } else {
      nn::load_model(init, model.model());
    }
  }

  std::vector<nn::Parameter> trained;
  for (const nn::Parameter& p : model.model().parameters()) {
    if (!(o.freeze_backbone && is_backbone(p.name))) trained.push_back(p);
  }
  nn::Adam adam(trained, {o.learning_rate});
  {
    std::vector<std::string> names;
    for (const nn::Parameter& p : trained) names.push_back(p.name);
    adam.set_learning_rate_scales(learning_rate_scales(o.lr_scales, names));
  }

  LaneStreamer streamer(recordings, o.lanes, o.seed, o.window);
  const int64_t steps_per_update = info.recurrent ? o.tbptt : 1;
  const int64_t epoch_windows = static_cast<int64_t>(streamer.total_windows());
  const int64_t wanted_windows =
      o.windows > 0 ? o.windows : std::max<int64_t>(1, std::llround(o.epochs * static_cast<double>(epoch_windows)));
  const int64_t steps_total = (wanted_windows + o.lanes - 1) / o.lanes;
  const int64_t updates_total = (steps_total + steps_per_update - 1) / steps_per_update;

  CheckpointMeta meta;
  meta.stage = info.name;
  meta.architecture = arch;
  meta.config = config;
  meta.seed = o.seed;
  meta.lanes = o.lanes;
  meta.tbptt = static_cast<int32_t>(steps_per_update);
  meta.window_events = o.window.window_events;
  meta.mapping = mapping_name(o.window.mapping);
  meta.freeze_backbone = o.freeze_backbone;
  for (const LrScale& s : o.lr_scales) {
    meta.lr_scales += fmt::format("{}{}={}", meta.lr_scales.empty() ? "" : ",", s.prefix, s.factor);
  }
  meta.recycle_dormant_every = o.recycle_dormant_every;
  for (const Recording& r : recordings) meta.recordings.push_back(r.stem);
  std::optional<DormantUnitRecycler> recycler;
  if (o.recycle_dormant_every > 0) recycler.emplace(model);

  fs::create_directories(o.out);
  const fs::path checkpoint_dir = o.out / "checkpoint";
  if (o.resume) {
    const CheckpointMeta saved = read_checkpoint_meta(checkpoint_dir);
    check_resumable(saved, meta, checkpoint_dir);
    load_checkpoint_state(checkpoint_dir, model, adam);
    streamer.restore(saved.positions);
    meta.update = saved.update;
    meta.step = saved.step;
    meta.losses = saved.losses;
    meta.validation = saved.validation;
    meta.recycles = saved.recycles;
    if (recycler) {
      try {
        recycler->restore(saved.dormant_fired, saved.dormant_windows);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(fmt::format("{}: {}", (checkpoint_dir / "state.json").string(), e.what()));
      }
    }
  } else if (fs::exists(checkpoint_dir)) {
    throw std::runtime_error(fmt::format("{} already exists: pass --resume to continue it, or choose another --out",
                                         checkpoint_dir.string()));
  }

  nn::ThreadPool pool(o.threads);
  const nn::RunOptions run{true, true, &pool};
  const nn::YoloGeometry geometry = model.geometry();
  const double windows_per_epoch = static_cast<double>(epoch_windows);
  auto epoch_at = [&](int64_t step) { return static_cast<double>(step * o.lanes) / windows_per_epoch; };
  double next_val_epoch = std::floor(epoch_at(meta.step)) + 1.0;

  auto save = [&] {
    meta.positions = streamer.positions();
    if (recycler) {
      meta.dormant_fired = recycler->fired();
      meta.dormant_windows = recycler->windows_observed();
    }
    save_checkpoint(checkpoint_dir, model, adam, meta);
    write_loss_csv(o.out / "loss.csv", meta.losses);
    if (!meta.validation.empty()) write_val_csv(o.out / "val.csv", meta.validation);
  };

  // A frozen backbone is a fixed function of the window: its output is computed once per window.
  std::optional<FeatureCache> cache;
  double cache_seconds = 0.0;
  if (info.recurrent && o.freeze_backbone) {
    const auto t0 = std::chrono::steady_clock::now();
    cache = FeatureCache::build(model.model(), recordings, o.window, &pool, o.caching_progress);
    cache_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  LaneBatch batch;
  std::vector<nn::Tensor> grads;
  std::vector<uint64_t> lane_windows(static_cast<size_t>(o.lanes));
  std::vector<std::vector<nn::Box>> truth(static_cast<size_t>(o.lanes));
  bool stopped = false;
  nn::Tensor last_input;
  const int64_t windows_at_start = meta.step * o.lanes;
  while (meta.update < updates_total) {
    if ((o.stop_after_updates > 0 && meta.update >= o.stop_after_updates) || (o.interrupted && o.interrupted())) {
      stopped = true;
      break;
    }
    model.model().zero_grad();
    grads.clear();
    LossRecord rec;
    for (int64_t s = 0; s < steps_per_update; ++s) {
      streamer.next(batch);
      std::vector<const std::vector<events::Event>*> windows;
      for (size_t l = 0; l < batch.windows.size(); ++l) {
        windows.push_back(&batch.windows[l].events);
        truth[l] = batch.windows[l].labels;
      }
      const bool last_step = meta.update + 1 == updates_total && s + 1 == steps_per_update;
      nn::Tensor y;
      if (cache) {
        for (size_t l = 0; l < batch.windows.size(); ++l) lane_windows[l] = batch.windows[l].index;
        y = model.forward_features(cache->gather(batch.recordings, lane_windows), batch.starts, run);
        if (last_step) last_input = make_batch_input(windows, batch.mappings);  // head check
      } else {
        const nn::Tensor x = make_batch_input(windows, batch.mappings);
        if (last_step) last_input = x;  // head check
        y = model.forward(x, batch.starts, run);
      }
      if (recycler) recycler->observe_last_step();
      const nn::YoloLoss loss = nn::yolo_loss(y.values.cast<double>(), truth, geometry);
      y.values = (loss.gradient / static_cast<double>(steps_per_update)).cast<float>();
      if (model.recurrent()) {
        grads.push_back(std::move(y));
      } else {
        model.backward({y}, run);
      }
      const double k = static_cast<double>(steps_per_update);
      rec.total += loss.total / k;
      rec.coord += loss.coord / k;
      rec.size += loss.size / k;
      rec.confidence += loss.confidence / k;
      rec.noobj += loss.noobj / k;
      rec.classification += loss.classification / k;
      rec.truth_boxes += loss.truth_boxes;
      ++meta.step;
    }
    if (model.recurrent()) model.backward(grads, run);
    const double lr = learning_rate_at(o, meta.update);
    adam.set_learning_rate(lr);
    adam.step();
    ++meta.update;
    if (recycler && meta.update % o.recycle_dormant_every == 0 && meta.update < updates_total) {
      // The new weights depend on the seed and the update only (any thread count, any resume).
      const uint64_t seed = o.seed ^ 0x7265646f5f756e69ULL ^ (static_cast<uint64_t>(meta.update) * 0x9e3779b97f4a7c15ULL);
      meta.recycles.emplace_back(meta.update, recycler->recycle(adam, seed));
    }
    rec.update = meta.update;
    rec.windows = meta.step * o.lanes;
    rec.epoch = epoch_at(meta.step);
    rec.learning_rate = lr;
    meta.losses.push_back(rec);
    if (progress) {
      progress({meta.update, updates_total, rec.windows, updates_total * steps_per_update * o.lanes, windows_at_start,
                rec.total, rec.epoch});
    }
    if (!val.empty() && rec.epoch >= next_val_epoch) {
      meta.validation.push_back(validate(model, val, o, meta.update, rec.epoch));
      next_val_epoch = std::floor(rec.epoch) + 1.0;
    }
    if (o.checkpoint_every > 0 && meta.update % o.checkpoint_every == 0) save();
  }
  const bool finished = !stopped;
  if (finished && !val.empty() && (meta.validation.empty() || meta.validation.back().update != meta.update)) {
    meta.validation.push_back(validate(model, val, o, meta.update, epoch_at(meta.step)));
  }
  save();
  write_loss_png(o.out / "loss.png", meta.losses);
  if (finished) {
    nn::save_model(o.out / "model.evnn", model.model(), o.fp16 ? nn::StorageType::kFloat16 : nn::StorageType::kFloat32,
                   model_metadata(o, recordings));
  }

  TrainResult result;
  result.losses = meta.losses;
  result.validation = meta.validation;
  result.updates = meta.update;
  result.updates_total = updates_total;
  result.finished = finished;
  result.recycles = meta.recycles;
  if (last_input.sites != nullptr) result.head = head_activity(model, last_input);
  result.config = config;
  result.architecture = arch;
  if (cache) {
    result.feature_windows = cache->windows();
    result.feature_bytes = cache->bytes();
    result.feature_seconds = cache_seconds;
  }
  return result;
}

}  // namespace evrace::train
