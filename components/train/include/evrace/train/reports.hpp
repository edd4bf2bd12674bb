#pragma once
// Evaluation reports in the shape of the paper's tables: Table I (AP per light level, per model)
// and Table II (AP, TP, FP per model), as text, as JSON, and the precision/recall curves as PNG.

#include <filesystem>
#include <string>
#include <vector>

#include "evrace/train/evaluator.hpp"

namespace evrace::train {

// Table I: one row per model, one column per light group (100%, 50%, varied/other) present.
std::string table_one(const std::vector<EvalReport>& reports);
// Table II: one row per model: pooled AP, mean per-recording AP, TP, FP, truth boxes, windows.
std::string table_two(const std::vector<EvalReport>& reports);
// Per model and box size (size_bins()): truth boxes, recall, detections, precision, at the
// detection threshold `threshold` (for the heading).
std::string size_table(const std::vector<EvalReport>& reports, double threshold);
// Per recording: AP, TP, FP, truth boxes, windows.
std::string recording_table(const EvalReport& report);

// The whole evaluation as JSON text (options, per model: overall, per light, per recording;
// NaN AP (no truth) is null). `mode` names the ranking/scoring mode.
std::string report_json(const std::vector<EvalReport>& reports, const EvalOptions& options);

// One precision/recall curve per model (pooled detections). Throws naming the path on failure.
void write_pr_curves(const std::filesystem::path& path, const std::vector<EvalReport>& reports);
// Recall and precision per size bin (size_table's figures), two lines per model. Throws naming the
// path on failure.
void write_size_curves(const std::filesystem::path& path, const std::vector<EvalReport>& reports, double threshold);

}  // namespace evrace::train
