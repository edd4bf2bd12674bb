#pragma once
// `evrace train`: one stage of the paper's Algorithm 1 (stages.hpp) over an N-AU-DR folder.
// Lanes (lane_streamer.hpp) give one window per lane per step; the YOLO loss of each step's batch
// is back-propagated and Adam steps once per update: every step for the non-recurrent network,
// every `tbptt` steps (truncated BPTT through the recorded steps, state carried detached into the
// next chunk) for the recurrent one. The per-update loss is the mean of its steps' losses.
//
// Writes into the run folder: checkpoint/ (checkpoint.hpp; every `checkpoint_every` updates and
// at the end), model.evnn (final weights, fp16 parameters if asked), loss.csv + loss.png, and with
// a val split val.csv (AP per epoch). Deterministic for the same data, options and seed at any
// thread count (the engine is); resume continues bit-identically.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "evrace/nn/models.hpp"
#include "evrace/train/checkpoint.hpp"
#include "evrace/train/evaluator.hpp"
#include "evrace/train/stages.hpp"

namespace evrace::train {

// A learning-rate multiplier for the parameters whose names start with `prefix` ("head.fc1",
// "block", "gru."). Where several prefixes match, the longest decides.
struct LrScale {
  std::string prefix;
  double factor = 1.0;
};
// "PREFIX=FACTOR" (the --lr-scale syntax); throws std::invalid_argument naming the text.
LrScale parse_lr_scale(const std::string& text);

struct TrainOptions {
  Stage stage = Stage::kSimVgg;
  std::filesystem::path data;  // folder with train/ (and val/) splits, or a flat folder of recordings
  std::filesystem::path out;   // run folder (created)
  std::filesystem::path init;  // model file, run folder or checkpoint folder (stages that need it)
  // Recurrent stages: train only the GRU and the head. The backbone is then a fixed function of
  // the window, run once per window in eval mode (running batch-norm statistics) and its output
  // kept in memory (feature_cache.hpp): every later epoch costs only the GRU and the head.
  bool freeze_backbone = false;
  int64_t windows = 0;           // total windows over all lanes; 0: use epochs
  double epochs = 1.0;
  double learning_rate = 1e-4;
  int64_t lr_step_updates = 0;  // multiply the rate by lr_gamma every this many updates (0: constant)
  double lr_gamma = 0.1;
  // Linear warm-up: the rate ramps from learning_rate/warmup to learning_rate over the first
  // warmup updates (0: none). Adam's first steps move every weight by about the full rate; on the
  // 8960-wide head layer that overshoots and kills ReLU units before the gradients settle.
  int64_t warmup_updates = 0;
  // Per-layer rates: each trained parameter's rate is the schedule's times the factor of its
  // longest matching prefix (1 where none matches). A prefix that matches no trained parameter is
  // an error. The wide head layer (head.fc1, 9.2 M of the 14.9 M weights) overshoots at rates the
  // convolutions and the GRU take.
  std::vector<LrScale> lr_scales;
  // > 0: a stage that starts from scratch draws the YOLO output layer's weights (head.fc2) from
  // normal(0, output_init_std) instead of He's normal(0, sqrt(2/1024)). He's scale makes the first
  // outputs large (loss about 40); the gradient that shrinks them pushes every fc1 unit below zero
  // and the 1024 ReLUs die (docs/MODEL.md). 0: the model's own initialisation.
  double output_init_std = 0.0;
  // > 0: every this many updates, the head's hidden units that fired on none of the windows since
  // the last recycle get fresh incoming and zero outgoing weights (dormant_units.hpp, ReDo). Most
  // of the 1,024 ReLUs after head.fc1 die during training and never come back by themselves.
  int64_t recycle_dormant_every = 0;
  uint64_t seed = 1;
  int32_t threads = 2;
  nn::ModelConfig config = nn::ModelConfig::paper();  // ignored when --init fixes it
  int32_t lanes = 15;
  int32_t tbptt = 20;
  WindowOptions window;
  // Recorded in model.evnn (detector/model_contract.hpp) with the window, mapping, sensor and label
  // policy: the name of the recipe this run belongs to ("": "evrace train --stage <stage>").
  std::string recipe;
  int64_t checkpoint_every = 0;  // updates; 0: only at the end
  bool fp16 = false;             // model.evnn parameters stored as fp16
  bool validate = true;          // AP on the val split after each epoch and at the end
  uint64_t val_max_windows = 0;  // per recording; 0: all
  bool resume = false;           // continue from out/checkpoint
  int64_t stop_after_updates = 0;  // stop early (as if interrupted) after this many updates in total
  // Checked before every update: when it returns true the run stops with a checkpoint, as with
  // stop_after_updates (Ctrl-C in `evrace train`; --resume continues exactly).
  std::function<bool()> interrupted;
  // With freeze_backbone: called as the backbone features are computed (windows done, total).
  std::function<void(uint64_t, uint64_t)> caching_progress;
};

// The learning rate of update `update` (0-based): the warm-up ramp, then the step schedule.
double learning_rate_at(const TrainOptions& o, int64_t update);

// The multiplier of each parameter named in `names` (in order) under `scales`; throws
// std::invalid_argument for a prefix that matches none of them.
std::vector<double> learning_rate_scales(const std::vector<LrScale>& scales, const std::vector<std::string>& names);

struct TrainProgress {
  int64_t update = 0;
  int64_t updates_total = 0;
  int64_t windows = 0;
  int64_t windows_total = 0;
  int64_t windows_at_start = 0;  // windows done before this session (a resumed run)
  double loss = 0.0;
  double epoch = 0.0;
};

struct TrainResult {
  std::vector<LossRecord> losses;
  std::vector<ValRecord> validation;
  int64_t updates = 0;
  int64_t updates_total = 0;
  bool finished = false;  // false when stopped by stop_after_updates
  HeadActivity head;      // on the last batch, after the last update (eval mode)
  std::vector<std::pair<int64_t, int64_t>> recycles;  // --recycle-dormant: (update, units recycled)
  nn::ModelConfig config;
  std::string architecture;
  // With freeze_backbone: the feature cache built before the first update.
  uint64_t feature_windows = 0;
  uint64_t feature_bytes = 0;
  double feature_seconds = 0.0;
};

// Throws std::runtime_error / std::invalid_argument with the file or option at fault (no
// recordings, missing --init, an --init of the wrong architecture, a checkpoint that does not
// match). `progress` is called after every update.
TrainResult run_training(const TrainOptions& options, const std::function<void(const TrainProgress&)>& progress = {});

// loss.csv (header + one row per update) and the PNG of total and per-term losses.
void write_loss_csv(const std::filesystem::path& path, const std::vector<LossRecord>& losses);
void write_loss_png(const std::filesystem::path& path, const std::vector<LossRecord>& losses);

}  // namespace evrace::train
