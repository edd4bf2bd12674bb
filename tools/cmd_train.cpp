// `evrace train`: one stage of the paper's training recipe (components/train, SPEC.md section 5).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "evrace/events/window.hpp"
#include "evrace/events/window_truth.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/nn/allocator_tuning.hpp"
#include "evrace/train/trainer.hpp"
#include "progress.hpp"

namespace evrace::tools {

namespace {

namespace tr = evrace::train;

struct TrainCli {
  std::string stage;
  std::string data;
  std::string out;
  std::string init;
  bool freeze_backbone = false;
  int64_t windows = 0;
  double epochs = 1.0;
  double lr = 1e-4;
  int64_t lr_step = 0;
  double lr_gamma = 0.1;
  int64_t warmup = 0;
  std::vector<std::string> lr_scales;
  double output_init_std = 0.0;
  int64_t recycle_dormant = 0;
  uint64_t seed = 1;
  int threads = 2;
  std::string config = "paper";
  int lanes = 15;
  int tbptt = 20;
  size_t window_events = events::kDefaultWindowEvents;
  std::string mapping = "pad";
  std::string labels = "interpolate";
  std::string recipe;
  int64_t checkpoint_every = 100;
  bool fp16 = false;
  bool no_val = false;
  uint64_t val_windows = 0;
  bool resume = false;
  int64_t stop_after = 0;
  bool progress = false;
  bool no_progress = false;
};

// The bar of tools/progress.hpp with the current loss in its label; redrawn at most 10 times a second.
class TrainBar {
 public:
  TrainBar(std::string stage, ProgressBar::Mode mode)
      : stage_(std::move(stage)),
        enabled_(mode == ProgressBar::Mode::Always || (mode == ProgressBar::Mode::Auto && isatty(fileno(stderr)))),
        start_(std::chrono::steady_clock::now()) {}
  void update(const tr::TrainProgress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (p.update < p.updates_total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::string label = fmt::format("{} update {}/{} loss {:.4f} epoch {:.2f}", stage_, p.update, p.updates_total,
                                          p.loss, p.epoch);
    // Rates and ETA count the windows of this session only (a resumed run starts part-way).
    const uint64_t done = static_cast<uint64_t>(p.windows - p.windows_at_start);
    const uint64_t total = static_cast<uint64_t>(p.windows_total - p.windows_at_start);
    std::string line = ProgressBar::render(label, done, total, ProgressBar::Unit::Items, "windows", elapsed);
    if (line.size() < width_) line.append(width_ - line.size(), ' ');
    width_ = line.size();
    std::fprintf(stderr, "\r%s", line.c_str());
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_ && width_ > 0) std::fprintf(stderr, "\n");
  }
  // Rates and ETA from now on (after the backbone features of a frozen run are computed).
  void restart() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::string stage_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
  size_t width_ = 0;
};

void run(const TrainCli& c) {
  tr::TrainOptions o;
  o.stage = tr::parse_stage(c.stage);
  o.data = c.data;
  o.out = c.out;
  o.init = c.init;
  o.freeze_backbone = c.freeze_backbone;
  o.windows = c.windows;
  o.epochs = c.epochs;
  o.learning_rate = c.lr;
  o.lr_step_updates = c.lr_step;
  o.lr_gamma = c.lr_gamma;
  o.warmup_updates = c.warmup;
  for (const std::string& text : c.lr_scales) o.lr_scales.push_back(tr::parse_lr_scale(text));
  o.output_init_std = c.output_init_std;
  o.recycle_dormant_every = c.recycle_dormant;
  o.seed = c.seed;
  o.threads = c.threads;
  o.config = tr::model_preset(c.config);
  o.lanes = c.lanes;
  o.tbptt = c.tbptt;
  o.window.window_events = c.window_events;
  o.window.mapping = c.mapping == "resize" ? events::PlaneMapping::Mode::NearestResize : events::PlaneMapping::Mode::Pad;
  o.window.labels = *events::parse_label_policy(c.labels);
  o.recipe = c.recipe;
  o.checkpoint_every = c.checkpoint_every;
  o.fp16 = c.fp16;
  o.validate = !c.no_val;
  o.val_max_windows = c.val_windows;
  o.resume = c.resume;
  o.stop_after_updates = c.stop_after;
  // Ctrl-C (or SIGTERM) ends the current update, writes the checkpoint and stops; a second
  // signal exits at once (ShutdownSignal), losing only the updates since the last checkpoint.
  core::ShutdownSignal shutdown;
  o.interrupted = [&shutdown] { return shutdown.stop_requested(); };
  nn::tune_allocator_for_inference();

  TrainBar bar(c.stage, progress_mode(c.progress, c.no_progress));
  std::optional<ProgressBar> caching;
  o.caching_progress = [&](uint64_t done, uint64_t total) {
    if (!caching) caching.emplace("backbone features", total, ProgressBar::Unit::Items,
                                  progress_mode(c.progress, c.no_progress), stderr, "windows");
    caching->update(done);
    if (done == total) {
      caching->finish();
      bar.restart();
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  const tr::TrainResult r = run_training(o, [&](const tr::TrainProgress& p) { bar.update(p); });
  bar.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int64_t windows = r.losses.empty() ? 0 : r.losses.back().windows;
  if (r.feature_windows > 0) {
    fmt::print("frozen backbone: features of {} windows ({:.0f} MB) computed once in {:.1f} s\n", r.feature_windows,
               static_cast<double>(r.feature_bytes) / 1e6, r.feature_seconds);
  }
  fmt::print("{} ({}): {} of {} updates, {} windows, {:.1f} s", c.stage, r.architecture, r.updates, r.updates_total,
             windows, seconds - r.feature_seconds);
  if (r.feature_windows > 0) fmt::print(" after the features");
  if (!r.losses.empty()) fmt::print(", loss {:.4f} -> {:.4f}", r.losses.front().total, r.losses.back().total);
  fmt::print("\n");
  if (!r.validation.empty()) {
    const tr::ValRecord& v = r.validation.back();
    fmt::print("validation AP {} (TP {}, FP {}) at epoch {:.2f}\n", std::isnan(v.ap) ? "-" : fmt::format("{:.3f}", v.ap),
               v.true_positives, v.false_positives, v.epoch);
  }
  if (r.head.units > 0) {
    fmt::print("head: {} of {} hidden units fire on the last batch\n", r.head.units_firing, r.head.units);
    if (!r.recycles.empty()) {
      // At most the first 8 recycles and the last one, and the total.
      std::string list;
      int64_t total = 0;
      for (size_t i = 0; i < r.recycles.size(); ++i) {
        const auto& [update, units] = r.recycles[i];
        total += units;
        if (i < 8 || i + 1 == r.recycles.size()) {
          list += fmt::format("{}{} at {}", list.empty() ? "" : ", ", units, update);
        } else if (i == 8) {
          list += ", ...";
        }
      }
      fmt::print("dormant head units recycled: {} in {} recycles (units at update: {})\n", total, r.recycles.size(), list);
    }
    // Fewer than a tenth alive: the outputs hardly depend on the input any more (docs/MODEL.md).
    if (r.head.units_firing * 10 < r.head.units) {
      std::fflush(stdout);
      fmt::print(stderr,
                 "WARNING: the head collapsed ({} of {} units fire): its boxes barely depend on the events. "
                 "Retrain with a lower --lr, --warmup and --output-init-std 0.01 (docs/MODEL.md)\n",
                 r.head.units_firing, r.head.units);
    }
  }
  fmt::print("wrote {}/{{checkpoint/, loss.csv, loss.png{}}}\n", c.out, r.finished ? ", model.evnn" : "");
  if (!r.finished && shutdown.stop_requested()) {
    fmt::print("interrupted at update {} of {}: continue with the same command and --resume\n", r.updates,
               r.updates_total);
  }
}

}  // namespace

void register_train(CLI::App& app) {
  auto c = std::make_shared<TrainCli>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Train one stage of the paper's recipe (sim-vgg -> real-vgg -> rnn-transfer; real-only-vgg/-rnn)");
  cmd->add_option("--stage", c->stage, "Stage: " + tr::stage_names())->required();
  cmd->add_option("--data", c->data, "Data set folder (train/ and optional val/ splits, or a flat folder)")->required();
  cmd->add_option("--out", c->out, "Run folder: checkpoint/, model.evnn, loss.csv, loss.png, val.csv")->required();
  cmd->add_option("--init", c->init, "Start from this model file / run folder / checkpoint folder (real-vgg, rnn-transfer)");
  cmd->add_flag("--freeze-backbone", c->freeze_backbone,
                "Recurrent stages: train only the GRU and the head; the backbone runs once per window (eval mode) "
                "and its features stay in memory, so every epoch costs only the GRU and the head");
  cmd->add_option("--windows", c->windows, "Windows to train on, over all lanes (overrides --epochs)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--epochs", c->epochs, "Epochs over the training split (default 1)");
  cmd->add_option("--lr", c->lr, "Adam learning rate (default 1e-4)");
  cmd->add_option("--lr-step", c->lr_step, "Multiply the learning rate by --lr-gamma every N updates (0: constant)");
  cmd->add_option("--lr-gamma", c->lr_gamma, "Factor of the step schedule (default 0.1)");
  cmd->add_option("--warmup", c->warmup, "Ramp the learning rate up linearly over the first N updates (default 0: none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--lr-scale", c->lr_scales,
                  "PREFIX=FACTOR: multiply the rate of the parameters whose names start with PREFIX (e.g. "
                  "head.fc1=0.3, block=3, gru.=3); repeatable, the longest matching prefix decides");
  cmd->add_option("--output-init-std", c->output_init_std,
                  "Stages from scratch: draw the YOLO output layer's weights from normal(0, S) (default 0: He init)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--recycle-dormant", c->recycle_dormant,
                  "Every N updates, give the head's hidden units that fired on no window since the last "
                  "recycle fresh incoming and zero outgoing weights (ReDo; default 0: off)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", c->seed, "Seed of the initialisation and the lane order (default 1)");
  cmd->add_option("--threads", c->threads, "Engine threads (default 2)")->check(CLI::PositiveNumber);
  cmd->add_option("--config", c->config, "Network size when not fixed by --init: tiny or paper (default paper)")
      ->check(CLI::IsMember({"tiny", "paper"}));
  cmd->add_option("--lanes", c->lanes, "Parallel lanes = batch size (default 15)")->check(CLI::PositiveNumber);
  cmd->add_option("--tbptt", c->tbptt, "Recurrent stages: windows per truncated-BPTT chunk (default 20)")->check(CLI::PositiveNumber);
  cmd->add_option("--window-events", c->window_events,
                  fmt::format("Events per window (default {})", events::kDefaultWindowEvents))
      ->check(CLI::PositiveNumber);
  cmd->add_option("--labels", c->labels,
                  "Truth of a window: interpolate (default: each track at the window's middle), nearest (the tick "
                  "nearest the middle) or inside (the old rule, ticks inside the window only)")
      ->check(CLI::IsMember({"interpolate", "nearest", "inside"}));
  cmd->add_option("--recipe", c->recipe, "Recipe name recorded in model.evnn (default: \"evrace train --stage S\")");
  cmd->add_option("--mapping", c->mapping, "Sensor to network plane: pad (default) or resize (the reference's stretch)")
      ->check(CLI::IsMember({"pad", "resize"}));
  cmd->add_option("--checkpoint-every", c->checkpoint_every, "Write the checkpoint every N updates (default 100; 0: at the end only)");
  cmd->add_flag("--fp16", c->fp16, "Store the final model.evnn parameters as fp16");
  cmd->add_flag("--no-val", c->no_val, "Skip the validation AP after each epoch");
  cmd->add_option("--val-windows", c->val_windows, "Validation: at most N windows per recording (0: all)");
  cmd->add_flag("--resume", c->resume, "Continue the run in --out from its checkpoint (same stage, sizes, seed, data)");
  cmd->add_option("--stop-after", c->stop_after, "Stop (with a checkpoint) after N updates in total, to resume later");
  cmd->add_flag("--progress", c->progress, "Show the progress bar even when stderr is not a terminal");
  cmd->add_flag("--no-progress", c->no_progress, "Never show the progress bar");
  cmd->callback([c] { run(*c); });
}

}  // namespace evrace::tools
