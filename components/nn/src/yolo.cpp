// YOLO decoding, NMS and loss (SPEC.md section 4).

#include "evrace/nn/yolo.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>

namespace evrace::nn {

namespace {

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// -log(sigmoid(x)) without overflow.
double neg_log_sigmoid(double x) { return x > 0 ? std::log1p(std::exp(-x)) : -x + std::log1p(std::exp(x)); }

int64_t channel_index(const YoloGeometry& g, int32_t r, int32_t c, int32_t k) {
  return (int64_t{r} * g.grid_cols + c) * YoloGeometry::kCellChannels + k;
}

template <class Get>
Box box_from(Get get, const YoloGeometry& g, int32_t r, int32_t c, int32_t j) {
  const double cy = (r + get(channel_index(g, r, c, j))) * g.cell_height();
  const double cx = (c + get(channel_index(g, r, c, 2 + j))) * g.cell_width();
  const double hs = get(channel_index(g, r, c, 4 + j));
  const double ws = get(channel_index(g, r, c, 6 + j));
  const double h = hs * hs * g.plane_rows;
  const double w = ws * ws * g.plane_cols;
  return {cy - h / 2.0, cx - w / 2.0, h, w};
}

}  // namespace

double iou(const Box& a, const Box& b) {
  const double dy = std::max(0.0, std::min(a.row + a.height, b.row + b.height) - std::max(a.row, b.row));
  const double dx = std::max(0.0, std::min(a.col + a.width, b.col + b.width) - std::max(a.col, b.col));
  const double inter = dy * dx;
  const double uni = a.area() + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

Box decode_box(const float* sample, const YoloGeometry& g, int32_t r, int32_t c, int32_t j) {
  return box_from([&](int64_t i) { return static_cast<double>(sample[i]); }, g, r, c, j);
}

std::vector<Detection> non_maximum_suppression(std::vector<Detection> detections, double iou_threshold) {
  std::stable_sort(detections.begin(), detections.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<Detection> kept;
  for (const Detection& d : detections) {
    bool suppressed = false;
    for (const Detection& k : kept) {
      if (iou(d.box, k.box) > iou_threshold) {
        suppressed = true;
        break;
      }
    }
    if (!suppressed) kept.push_back(d);
  }
  return kept;
}

std::vector<Detection> decode(const float* sample, int64_t size, const YoloGeometry& g,
                              const DecodeOptions& options) {
  if (size != g.outputs()) {
    throw std::invalid_argument("yolo decode: " + std::to_string(size) + " outputs per sample, the " +
                                std::to_string(g.grid_rows) + " x " + std::to_string(g.grid_cols) +
                                " grid needs " + std::to_string(g.outputs()));
  }
  std::vector<Detection> candidates;
  for (int32_t r = 0; r < g.grid_rows; ++r)
    for (int32_t c = 0; c < g.grid_cols; ++c)
      for (int32_t j = 0; j < YoloGeometry::kBoxes; ++j) {
        const double score = sigmoid(sample[channel_index(g, r, c, 8 + j)]);
        if (!(score > options.confidence_threshold)) continue;
        Box b = decode_box(sample, g, r, c, j);
        const double top = std::clamp(b.row, 0.0, static_cast<double>(g.plane_rows));
        const double left = std::clamp(b.col, 0.0, static_cast<double>(g.plane_cols));
        const double bottom = std::clamp(b.row + b.height, 0.0, static_cast<double>(g.plane_rows));
        const double right = std::clamp(b.col + b.width, 0.0, static_cast<double>(g.plane_cols));
        if (bottom <= top || right <= left) continue;
        candidates.push_back(
            {{top, left, bottom - top, right - left}, score, 0, sample[channel_index(g, r, c, 10)]});
      }
  return non_maximum_suppression(std::move(candidates), options.nms_iou_threshold);
}

YoloLoss yolo_loss(const Eigen::MatrixXd& outputs, const std::vector<std::vector<Box>>& truth,
                   const YoloGeometry& g, const YoloLossWeights& weights) {
  if (outputs.cols() != g.outputs()) {
    throw std::invalid_argument("yolo loss: " + std::to_string(outputs.cols()) + " outputs per sample, the grid needs " +
                                std::to_string(g.outputs()));
  }
  if (static_cast<size_t>(outputs.rows()) != truth.size()) {
    throw std::invalid_argument("yolo loss: " + std::to_string(outputs.rows()) + " samples but truth for " +
                                std::to_string(truth.size()));
  }
  YoloLoss loss;
  loss.gradient = Eigen::MatrixXd::Zero(outputs.rows(), outputs.cols());

  struct Match {
    Eigen::Index b;
    int32_t r, c, j;
    double ty, tx, th, tw, iou;
  };
  std::vector<Match> matches;
  std::set<std::tuple<Eigen::Index, int32_t, int32_t, int32_t>> responsible;
  for (Eigen::Index b = 0; b < outputs.rows(); ++b) {
    const auto get = [&](int64_t i) { return outputs(b, i); };
    for (const Box& t : truth[static_cast<size_t>(b)]) {
      const double cy = t.row + t.height / 2.0, cx = t.col + t.width / 2.0;
      const bool valid = t.height > 0.0 && t.width > 0.0 && cy >= 0.0 && cy < g.plane_rows && cx >= 0.0 &&
                         cx < g.plane_cols;
      if (!valid) continue;
      const auto r = std::min(static_cast<int32_t>(cy / g.cell_height()), g.grid_rows - 1);
      const auto c = std::min(static_cast<int32_t>(cx / g.cell_width()), g.grid_cols - 1);
      double best = -1.0;
      int32_t best_j = 0;
      for (int32_t j = 0; j < YoloGeometry::kBoxes; ++j) {
        const double v = iou(box_from(get, g, r, c, j), t);
        if (v > best) {
          best = v;
          best_j = j;
        }
      }
      matches.push_back({b, r, c, best_j, cy / g.cell_height() - r, cx / g.cell_width() - c,
                         std::sqrt(t.height / g.plane_rows), std::sqrt(t.width / g.plane_cols), best});
      responsible.insert({b, r, c, best_j});
    }
  }
  loss.truth_boxes = static_cast<int32_t>(matches.size());
  if (!matches.empty()) {
    const double n = static_cast<double>(matches.size());
    for (const Match& m : matches) {
      const auto at = [&](int32_t k) -> std::pair<double, double*> {
        const int64_t i = channel_index(g, m.r, m.c, k);
        return {outputs(m.b, i), &loss.gradient(m.b, i)};
      };
      // Offsets and sqrt sizes: squared errors.
      const std::pair<int32_t, double> coord_terms[] = {{m.j, m.ty}, {2 + m.j, m.tx}};
      for (const auto& [k, target] : coord_terms) {
        auto [v, grad] = at(k);
        loss.coord += weights.coord * (v - target) * (v - target) / n;
        *grad += weights.coord * 2.0 * (v - target) / n;
      }
      const std::pair<int32_t, double> size_terms[] = {{4 + m.j, m.th}, {6 + m.j, m.tw}};
      for (const auto& [k, target] : size_terms) {
        auto [v, grad] = at(k);
        loss.size += weights.coord * (v - target) * (v - target) / n;
        *grad += weights.coord * 2.0 * (v - target) / n;
      }
      {
        auto [v, grad] = at(8 + m.j);
        const double s = sigmoid(v);
        loss.confidence += (s - m.iou) * (s - m.iou) / n;
        *grad += 2.0 * (s - m.iou) * s * (1.0 - s) / n;
      }
      {
        auto [v, grad] = at(10);
        loss.classification += weights.classification * neg_log_sigmoid(v) / n;
        *grad += weights.classification * (sigmoid(v) - 1.0) / n;
      }
    }
  }
  const int64_t predictors = outputs.rows() * int64_t{g.grid_rows} * g.grid_cols * YoloGeometry::kBoxes;
  const int64_t others = predictors - static_cast<int64_t>(responsible.size());
  if (others > 0) {
    const double m = static_cast<double>(others);
    for (Eigen::Index b = 0; b < outputs.rows(); ++b)
      for (int32_t r = 0; r < g.grid_rows; ++r)
        for (int32_t c = 0; c < g.grid_cols; ++c)
          for (int32_t j = 0; j < YoloGeometry::kBoxes; ++j) {
            if (responsible.count({b, r, c, j}) != 0) continue;
            const int64_t i = channel_index(g, r, c, 8 + j);
            const double s = sigmoid(outputs(b, i));
            loss.noobj += weights.noobj * s * s / m;
            loss.gradient(b, i) += weights.noobj * 2.0 * s * s * (1.0 - s) / m;
          }
  }
  loss.total = loss.coord + loss.size + loss.confidence + loss.noobj + loss.classification;
  return loss;
}

}  // namespace evrace::nn
