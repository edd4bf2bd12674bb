#include "evrace/train/stages.hpp"

#include <stdexcept>

namespace evrace::train {

namespace {

const StageInfo kStages[] = {
    {Stage::kSimVgg, "sim-vgg", false, false, "", "1: non-recurrent network on the simulated set, from scratch"},
    {Stage::kRealVgg, "real-vgg", false, true, "sparse_vgg", "2: fine-tune the stage-1 network on the real(-like) set"},
    {Stage::kRnnTransfer, "rnn-transfer", true, true, "sparse_vgg",
     "3: insert the GRU, carry the stage-2 weights over, train on the real(-like) set"},
    {Stage::kRealOnlyVgg, "real-only-vgg", false, false, "", "Table I baseline: non-recurrent, real data only"},
    {Stage::kRealOnlyRnn, "real-only-rnn", true, false, "", "Table I baseline: recurrent, real data only"},
};

}  // namespace

const StageInfo& stage_info(Stage stage) {
  for (const StageInfo& s : kStages) {
    if (s.stage == stage) return s;
  }
  throw std::logic_error("unknown stage");
}

std::string stage_names() {
  std::string out;
  for (const StageInfo& s : kStages) out += (out.empty() ? "" : ", ") + std::string(s.name);
  return out;
}

Stage parse_stage(const std::string& name) {
  for (const StageInfo& s : kStages) {
    if (name == s.name) return s.stage;
  }
  throw std::invalid_argument("stage '" + name + "' is not one of: " + stage_names());
}

}  // namespace evrace::train
