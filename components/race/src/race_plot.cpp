#include "evrace/race/race_plot.hpp"

#include <fmt/core.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace evrace::race {

namespace {

constexpr int kScale = 60;   // [px/m]
constexpr int kMargin = 40;  // [px]

struct View {
  cv::Rect area;  // where the room is drawn
  double height_m = 0;
  // World (horizontal a, vertical b in metres, b up) -> pixel.
  cv::Point at(double a, double b) const {
    return {area.x + static_cast<int>(std::lround(a * kScale)),
            area.y + area.height - static_cast<int>(std::lround(b * kScale))};
  }
};

cv::Scalar path_colour(planner::TargetState s) {
  switch (s) {
    case planner::TargetState::Tracking: return {40, 160, 40};
    case planner::TargetState::Holding: return {0, 140, 255};
    default: return {150, 150, 150};
  }
}

void draw_gates(cv::Mat& img, const View& top, const View& side, const flightsim::Track& track) {
  for (size_t g = 0; g < track.gates.size(); ++g) {
    const sim::Gate& gate = track.gates[g];
    const Eigen::Vector3d l = gate.lateral();
    const double o = 0.5 * gate.outer_m(), i = 0.5 * gate.inner_m;
    const Eigen::Vector3d c = gate.centre;
    cv::line(img, top.at(c.x() - o * l.x(), c.y() - o * l.y()), top.at(c.x() + o * l.x(), c.y() + o * l.y()),
             {0, 0, 0}, 5);
    cv::line(img, top.at(c.x() - i * l.x(), c.y() - i * l.y()), top.at(c.x() + i * l.x(), c.y() + i * l.y()),
             {255, 255, 255}, 3);
    const cv::Point n = top.at(c.x() + 0.6 * std::cos(gate.yaw), c.y() + 0.6 * std::sin(gate.yaw));
    cv::arrowedLine(img, top.at(c.x(), c.y()), n, {90, 90, 90}, 1);
    cv::putText(img, std::to_string(g), top.at(c.x() + 0.3, c.y() + 0.3), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                {0, 0, 0}, 1);
    // Side view: the frame's x extent and height; the opening inside.
    const double dx = std::abs(l.x());
    cv::rectangle(img, side.at(c.x() - o * dx - 0.05, c.z() + o), side.at(c.x() + o * dx + 0.05, c.z() - o),
                  {0, 0, 0}, 2);
    cv::rectangle(img, side.at(c.x() - i * dx, c.z() + i), side.at(c.x() + i * dx, c.z() - i), {200, 200, 200}, 1);
    cv::putText(img, std::to_string(g), side.at(c.x() - 0.1, c.z() + o + 0.15), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                {0, 0, 0}, 1);
  }
}

}  // namespace

void write_race_plot(const flightsim::Track& track, const RaceResult& r, const std::filesystem::path& png) {
  const sim::Room& room = track.room;
  const int w = static_cast<int>(room.length_m * kScale), top_h = static_cast<int>(room.width_m * kScale);
  const int side_h = static_cast<int>(room.height_m * kScale);
  cv::Mat img(kMargin * 4 + top_h + side_h, w + 2 * kMargin, CV_8UC3, cv::Scalar(255, 255, 255));
  const View top{{kMargin, 2 * kMargin, w, top_h}, room.width_m};
  const View side{{kMargin, 3 * kMargin + top_h, w, side_h}, room.height_m};
  for (const View* v : {&top, &side}) cv::rectangle(img, v->area, {0, 0, 0}, 1);
  cv::putText(img, fmt::format("{} ({}): {} - {} of {} gates in order, {:.1f} s", r.track, r.gate_source,
                               race_end_name(r.end), r.gates_in_order, r.gates_total, r.sim_time_s),
              {kMargin, kMargin}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1);
  cv::putText(img, "top view (x right, y up) [1 m grid]", {kMargin, 2 * kMargin - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              {60, 60, 60}, 1);
  cv::putText(img, "side view (x right, z up)", {kMargin, 3 * kMargin + top_h - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              {60, 60, 60}, 1);
  for (int m = 1; m < static_cast<int>(room.length_m); ++m) {
    cv::line(img, top.at(m, 0), top.at(m, room.width_m), {235, 235, 235}, 1);
    cv::line(img, side.at(m, 0), side.at(m, room.height_m), {235, 235, 235}, 1);
  }
  draw_gates(img, top, side, track);
  for (size_t k = 1; k < r.path.size(); ++k) {
    const PathSample& a = r.path[k - 1];
    const PathSample& b = r.path[k];
    const cv::Scalar colour = path_colour(b.target);
    cv::line(img, top.at(a.position.x(), a.position.y()), top.at(b.position.x(), b.position.y()), colour, 2);
    cv::line(img, side.at(a.position.x(), a.position.z()), side.at(b.position.x(), b.position.z()), colour, 2);
  }
  auto position_at = [&](double t) {
    Eigen::Vector3d p = r.path.empty() ? track.start : r.path.back().position;
    for (const PathSample& s : r.path) {
      if (s.t_s >= t) return s.position;
    }
    return p;
  };
  for (const auto& c : r.crossings) {
    const Eigen::Vector3d p = position_at(c.t_s);
    const cv::Scalar colour = c.in_order ? cv::Scalar(200, 80, 0) : cv::Scalar(0, 0, 200);
    cv::circle(img, top.at(p.x(), p.y()), 6, colour, -1);
    cv::circle(img, side.at(p.x(), p.z()), 6, colour, -1);
  }
  cv::drawMarker(img, top.at(track.start.x(), track.start.y()), {0, 0, 0}, cv::MARKER_TRIANGLE_UP, 14, 2);
  if (r.end == RaceEnd::Crashed && !r.path.empty()) {
    const Eigen::Vector3d& p = r.path.back().position;
    cv::drawMarker(img, top.at(p.x(), p.y()), {0, 0, 255}, cv::MARKER_TILTED_CROSS, 22, 3);
    cv::drawMarker(img, side.at(p.x(), p.z()), {0, 0, 255}, cv::MARKER_TILTED_CROSS, 22, 3);
  }
  const int ly = img.rows - 14;
  const std::pair<const char*, cv::Scalar> legend[] = {{"gate detected", {40, 160, 40}},
                                                       {"holding last box", {0, 140, 255}},
                                                       {"no target", {150, 150, 150}},
                                                       {"gate passed", {200, 80, 0}}};
  int x = kMargin;
  for (const auto& [text, colour] : legend) {
    cv::line(img, {x, ly - 4}, {x + 24, ly - 4}, colour, 3);
    cv::putText(img, text, {x + 30, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1);
    x += 190;
  }
  if (!cv::imwrite(png.string(), img)) {
    throw std::runtime_error(fmt::format("{}: cannot write the race picture", png.string()));
  }
}

}  // namespace evrace::race
