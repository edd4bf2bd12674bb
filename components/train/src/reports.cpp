#include "evrace/train/reports.hpp"

#include <cmath>
#include <set>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "evrace/viz/plot.hpp"

namespace evrace::train {

namespace {

std::string ap_text(double ap) { return std::isnan(ap) ? "-" : fmt::format("{:.3f}", ap); }

nlohmann::json ap_json(double ap) { return std::isnan(ap) ? nlohmann::json() : nlohmann::json(ap); }

nlohmann::json result_json(const ApResult& r) {
  return {{"ap", ap_json(r.ap)},
          {"tp", r.true_positives},
          {"fp", r.false_positives},
          {"truth_boxes", r.truth_boxes}};
}

std::vector<std::string> light_groups(const std::vector<EvalReport>& reports) {
  // The paper's order first, then anything else.
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const EvalReport& r : reports)
    for (const auto& [g, unused] : r.per_light) seen.insert(g);
  for (const char* g : {"100%", "50%", "varied/other"}) {
    if (seen.erase(g)) out.emplace_back(g);
  }
  out.insert(out.end(), seen.begin(), seen.end());
  return out;
}

size_t name_width(const std::vector<EvalReport>& reports) {
  size_t w = 5;
  for (const EvalReport& r : reports) w = std::max(w, r.model.size());
  return w;
}

}  // namespace

std::string table_one(const std::vector<EvalReport>& reports) {
  const std::vector<std::string> groups = light_groups(reports);
  const size_t w = name_width(reports);
  std::string out = fmt::format("Table I: AP per light level (pooled detections)\n{:<{}}", "model", w);
  for (const std::string& g : groups) out += fmt::format("  {:>12}", g);
  out += "\n";
  for (const EvalReport& r : reports) {
    out += fmt::format("{:<{}}", r.model, w);
    for (const std::string& g : groups) {
      auto it = r.per_light.find(g);
      out += fmt::format("  {:>12}", it == r.per_light.end() ? "-" : ap_text(it->second.ap));
    }
    out += "\n";
  }
  return out;
}

std::string table_two(const std::vector<EvalReport>& reports) {
  const size_t w = name_width(reports);
  std::string out = fmt::format("Table II: all recordings\n{:<{}}  {:>7}  {:>9}  {:>8}  {:>8}  {:>8}  {:>8}\n", "model", w,
                                "AP", "mean AP", "TP", "FP", "truth", "windows");
  for (const EvalReport& r : reports) {
    out += fmt::format("{:<{}}  {:>7}  {:>9}  {:>8}  {:>8}  {:>8}  {:>8}\n", r.model, w, ap_text(r.overall.ap),
                       ap_text(r.mean_recording_ap), r.overall.true_positives, r.overall.false_positives,
                       r.overall.truth_boxes, r.windows);
  }
  out += "AP = AP of the pooled detections of all recordings; mean AP = mean of the per-recording APs.\n";
  return out;
}

namespace {
std::string bin_name(const SizeBin& b) {
  if (b.min_px == 0.0) return fmt::format("<{:g}", b.max_px);
  if (std::isinf(b.max_px)) return fmt::format(">={:g}", b.min_px);
  return fmt::format("{:g}-{:g}", b.min_px, b.max_px);
}
// part / whole, NaN for an empty bin.
double share(int64_t part, int64_t whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : std::nan("");
}
std::string share_text(int64_t part, int64_t whole) {
  return whole > 0 ? fmt::format("{:.3f}", share(part, whole)) : "-";
}
}  // namespace

std::string size_table(const std::vector<EvalReport>& reports, double threshold) {
  const size_t w = name_width(reports);
  std::string out = fmt::format(
      "By box size (sqrt of the area, sensor px), detections above {:g}: recall of the truth boxes, precision of the "
      "detections\n{:<{}}  {:>7}  {:>7}  {:>7}  {:>10}  {:>9}\n",
      threshold, "model", w, "size", "truth", "recall", "detections", "precision");
  for (const EvalReport& r : reports) {
    for (const SizeBin& b : r.sizes) {
      out += fmt::format("{:<{}}  {:>7}  {:>7}  {:>7}  {:>10}  {:>9}\n", r.model, w, bin_name(b), b.truth_boxes,
                         share_text(b.truth_matched, b.truth_boxes), b.detections,
                         share_text(b.true_positives, b.detections));
    }
  }
  return out;
}

std::string recording_table(const EvalReport& report) {
  size_t w = 9;
  for (const RecordingScore& s : report.recordings) w = std::max(w, s.stem.size());
  std::string out = fmt::format("{}: per recording\n{:<{}}  {:>7}  {:>6}  {:>6}  {:>6}  {:>7}  {:>6}\n", report.model,
                                "recording", w, "AP", "TP", "FP", "truth", "windows", "light");
  for (const RecordingScore& s : report.recordings) {
    out += fmt::format("{:<{}}  {:>7}  {:>6}  {:>6}  {:>6}  {:>7}  {:>6}\n", s.stem, w, ap_text(s.result.ap),
                       s.result.true_positives, s.result.false_positives, s.result.truth_boxes, s.windows,
                       s.light.empty() ? "-" : s.light);
  }
  return out;
}

std::string report_json(const std::vector<EvalReport>& reports, const EvalOptions& options) {
  nlohmann::json j;
  j["options"] = {{"confidence_threshold", options.confidence_threshold},
                  {"nms_iou_threshold", options.nms_iou_threshold},
                  {"match_iou_threshold", options.match_iou_threshold},
                  {"window_events", options.windows.window_events},
                  {"mode", options.reference_compatible ? "reference-compatible (rank by class logit, windows "
                                                          "without truth not scored)"
                                                        : "default (rank by confidence, every window scored)"}};
  j["ap_definitions"] = {{"overall.ap", "VOC all-points AP of the pooled detections of all recordings"},
                         {"mean_recording_ap", "mean of the per-recording APs over recordings with truth boxes"},
                         {"by_size", "per sqrt(area) bin in sensor px [min_px, max_px) (null: no upper edge), at the "
                                     "detection threshold: truth boxes and those matched, detections and true positives"}};
  nlohmann::json models = nlohmann::json::array();
  for (const EvalReport& r : reports) {
    nlohmann::json m;
    m["model"] = r.model;
    m["windows"] = r.windows;
    m["overall"] = result_json(r.overall);
    m["mean_recording_ap"] = ap_json(r.mean_recording_ap);
    nlohmann::json light = nlohmann::json::object();
    for (const auto& [g, res] : r.per_light) light[g] = result_json(res);
    m["per_light"] = light;
    nlohmann::json sizes = nlohmann::json::array();
    for (const SizeBin& b : r.sizes) {
      sizes.push_back({{"min_px", b.min_px},
                       {"max_px", std::isinf(b.max_px) ? nlohmann::json(nullptr) : nlohmann::json(b.max_px)},
                       {"truth_boxes", b.truth_boxes},
                       {"truth_matched", b.truth_matched},
                       {"detections", b.detections},
                       {"true_positives", b.true_positives}});
    }
    m["by_size"] = sizes;
    nlohmann::json recs = nlohmann::json::array();
    for (const RecordingScore& s : r.recordings) {
      nlohmann::json x = result_json(s.result);
      x["recording"] = s.stem;
      x["light"] = s.light;
      x["windows"] = s.windows;
      x["scored_windows"] = s.scored_windows;
      recs.push_back(x);
    }
    m["recordings"] = recs;
    models.push_back(m);
  }
  j["models"] = models;
  return j.dump(2);
}

void write_pr_curves(const std::filesystem::path& path, const std::vector<EvalReport>& reports) {
  std::vector<viz::Series> series;
  for (const EvalReport& r : reports) {
    viz::Series s;
    s.name = fmt::format("{} (AP {})", r.model, ap_text(r.overall.ap));
    for (const PrPoint& p : r.overall.curve) {
      s.x.push_back(p.recall);
      s.y.push_back(p.precision);
    }
    series.push_back(std::move(s));
  }
  viz::PlotOptions o;
  o.title = "Precision / recall (IoU 0.5)";
  o.x_label = "recall";
  o.y_label = "precision";
  o.x_min = 0.0;
  o.x_max = 1.0;
  o.y_min = 0.0;
  o.y_max = 1.02;
  viz::write_line_plot(path, series, o);
}

void write_size_curves(const std::filesystem::path& path, const std::vector<EvalReport>& reports, double threshold) {
  std::vector<viz::Series> series;
  for (const EvalReport& r : reports) {
    viz::Series recall{r.model + " recall", {}, {}}, precision{r.model + " precision", {}, {}};
    for (const SizeBin& b : r.sizes) {
      // The bin's centre; the open last bin is drawn at 1.25 x its lower edge.
      const double x = std::isinf(b.max_px) ? 1.25 * b.min_px : 0.5 * (b.min_px + b.max_px);
      recall.x.push_back(x);
      recall.y.push_back(share(b.truth_matched, b.truth_boxes));
      precision.x.push_back(x);
      precision.y.push_back(share(b.true_positives, b.detections));
    }
    series.push_back(std::move(recall));
    series.push_back(std::move(precision));
  }
  viz::PlotOptions o;
  o.title = fmt::format("Recall and precision by box size (detections above {:g}, IoU 0.5)", threshold);
  o.x_label = "box size: sqrt of the area, sensor px (bin centres)";
  o.y_label = "recall / precision";
  o.x_min = 0.0;
  o.y_min = 0.0;
  o.y_max = 1.02;
  viz::write_line_plot(path, series, o);
}

}  // namespace evrace::train
