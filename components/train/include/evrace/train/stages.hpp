#pragma once
// The paper's Algorithm 1 as named stages (SPEC.md section 5) and the two "real data only"
// variants of Table I.

#include <string>

namespace evrace::train {

enum class Stage { kSimVgg, kRealVgg, kRnnTransfer, kRealOnlyVgg, kRealOnlyRnn };

struct StageInfo {
  Stage stage;
  const char* name;         // command-line name
  bool recurrent;           // trains the RecurrentDetector (else SparseVgg)
  bool needs_init;          // must start from a trained model (--init)
  const char* init_architecture;  // what --init must be ("" if none)
  const char* description;
};

const StageInfo& stage_info(Stage stage);
// Throws std::invalid_argument listing the stage names.
Stage parse_stage(const std::string& name);
std::string stage_names();  // "sim-vgg, real-vgg, ..."

}  // namespace evrace::train
