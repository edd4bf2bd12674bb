#pragma once
// Training checkpoints: RUN_DIR/checkpoint/ holds model.evnn (fp32 weights and batch-norm
// statistics), adam.bin (optimiser moments and step), hidden.bin (the recurrent state of every
// lane, recurrent stages only) and state.json (stage, sizes, seed, step, lane positions, the loss
// and validation history). Training draws no random numbers after initialisation (lane order is
// a function of the seed and the epoch), so these files are the whole state: a resumed run
// continues bit-identically. Written into checkpoint.partial/ and renamed, so an interrupted
// write leaves the previous checkpoint intact.

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "evrace/nn/adam.hpp"
#include "evrace/nn/models.hpp"
#include "evrace/train/lane_model.hpp"
#include "evrace/train/lane_streamer.hpp"

namespace evrace::train {

struct LossRecord {
  int64_t update = 0;   // optimiser steps so far (after this one)
  int64_t windows = 0;  // windows trained on so far (all lanes)
  double epoch = 0.0;   // windows / windows per epoch
  double learning_rate = 0.0;
  double total = 0.0;   // mean over the update's steps of the YOLO loss terms
  double coord = 0.0;
  double size = 0.0;
  double confidence = 0.0;
  double noobj = 0.0;
  double classification = 0.0;
  int64_t truth_boxes = 0;
};

struct ValRecord {
  int64_t update = 0;
  double epoch = 0.0;
  double ap = 0.0;  // NaN if the validation set has no truth box
  int64_t true_positives = 0;
  int64_t false_positives = 0;
};

struct CheckpointMeta {
  // Identity: a resume must match these.
  std::string stage;
  std::string architecture;
  nn::ModelConfig config;
  uint64_t seed = 0;
  int32_t lanes = 0;
  int32_t tbptt = 0;
  uint64_t window_events = 0;
  std::string mapping;  // "pad" / "resize"
  bool freeze_backbone = false;
  std::string lr_scales;  // --lr-scale as given, "PREFIX=FACTOR" joined by ","; "" for none
  int64_t recycle_dormant_every = 0;  // --recycle-dormant (updates; 0: off)
  std::vector<std::string> recordings;  // training stems, in data-set order
  // Progress.
  int64_t update = 0;
  int64_t step = 0;
  std::vector<LanePosition> positions;
  std::vector<LossRecord> losses;
  std::vector<ValRecord> validation;
  // --recycle-dormant: per head unit, the windows it fired on since the last recycle, the windows
  // seen, and each recycle's (update, units recycled).
  std::vector<int64_t> dormant_fired;
  int64_t dormant_windows = 0;
  std::vector<std::pair<int64_t, int64_t>> recycles;
};

void save_checkpoint(const std::filesystem::path& dir, LaneModel& model, const nn::Adam& adam,
                     const CheckpointMeta& meta);
// Throws std::runtime_error naming the file (missing, unreadable, bad key).
CheckpointMeta read_checkpoint_meta(const std::filesystem::path& dir);
// Throws std::runtime_error naming the first identity key that differs, with both values.
void check_resumable(const CheckpointMeta& saved, const CheckpointMeta& now, const std::filesystem::path& dir);
// Loads weights, optimiser and recurrent state (errors name the file).
void load_checkpoint_state(const std::filesystem::path& dir, LaneModel& model, nn::Adam& adam);

}  // namespace evrace::train
