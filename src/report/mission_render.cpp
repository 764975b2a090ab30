#include "p3dx/report/mission_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "p3dx/image/png.hpp"
#include "p3dx/io/files.hpp"
#include "p3dx/report/plot.hpp"

namespace p3dx::report {
namespace {

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kRawPath(0, 140, 255);     // orange
const cv::Scalar kWaypoint(40, 40, 220);    // red
const cv::Scalar kLeafLine(170, 190, 170);  // grey-green
const cv::Vec3b kFree(255, 255, 255);
const cv::Vec3b kOccupied(0, 0, 0);
const cv::Vec3b kUnknown(150, 150, 150);
const cv::Vec3b kInflated(215, 215, 250);  // light pink: free, but too close for the robot
const cv::Vec3b kFreeLeaf(222, 245, 222);  // light green: free quadtree leaf
constexpr int kTop = 34;                   // title strip, px
constexpr int kBottom = 96;                // legend strip, px

cv::Scalar speedColour(const cv::Mat& lut, double f) {
  const int i = std::clamp(static_cast<int>(std::lround(f * 255.0)), 0, 255);
  const cv::Vec3b c = lut.at<cv::Vec3b>(i, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5,
          const cv::Scalar& colour = kBlack, int thickness = 1) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

}  // namespace

void renderMission(const RenderInput& in, const std::string& png_path) {
  const map::OccupancyGrid& grid = in.cspace->grid();
  const int w = grid.width();
  const int h = grid.height();
  // Native-resolution base: map states, inflation zone, free leaves.
  cv::Mat base(h, w, CV_8UC3);
  const std::vector<std::uint8_t>& free = in.cspace->freeMask();
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      cv::Vec3b px = kFree;
      switch (grid.at(c, r)) {
        case map::CellState::kOccupied:
          px = kOccupied;
          break;
        case map::CellState::kUnknown:
          px = kUnknown;
          break;
        case map::CellState::kFree:
          px = free[static_cast<std::size_t>(r) * static_cast<std::size_t>(w) +
                    static_cast<std::size_t>(c)]
                   ? kFree
                   : kInflated;
          break;
      }
      base.at<cv::Vec3b>(r, c) = px;
    }
  }
  if (in.tree != nullptr) {
    for (const planning::QuadLeaf& leaf : in.tree->leaves()) {
      if (!leaf.free) continue;
      const cv::Rect rect =
          cv::Rect(leaf.col, leaf.row, leaf.size, leaf.size) & cv::Rect(0, 0, w, h);
      base(rect).setTo(kFreeLeaf);
    }
  }
  const double scale = std::clamp(1600.0 / std::max(w, h), 0.25, 4.0);
  const int sw = static_cast<int>(std::lround(w * scale));
  const int sh = static_cast<int>(std::lround(h * scale));
  const int width = std::max(sw, 900);
  cv::Mat img(sh + kTop + kBottom, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat scaled;
  cv::resize(base, scaled, cv::Size(sw, sh), 0, 0,
             scale >= 1.0 ? cv::INTER_NEAREST : cv::INTER_AREA);
  scaled.copyTo(img(cv::Rect(0, kTop, sw, sh)));

  auto toPx = [&](const Eigen::Vector2d& p_world) {
    const Eigen::Vector2d uv = grid.worldToGrid(p_world);
    return cv::Point2d(uv.x() * scale, uv.y() * scale + kTop);
  };
  constexpr int kShift = 4;  // sub-pixel drawing
  auto fixed = [&](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x * (1 << kShift))),
                     static_cast<int>(std::lround(p.y * (1 << kShift))));
  };

  if (in.tree != nullptr) {
    for (const planning::QuadLeaf& leaf : in.tree->leaves()) {
      if (!leaf.free || leaf.size * scale < 4.0) continue;
      const cv::Point2d a(leaf.col * scale, leaf.row * scale + kTop);
      const cv::Point2d b((leaf.col + leaf.size) * scale, (leaf.row + leaf.size) * scale + kTop);
      cv::rectangle(img, fixed(a), fixed(b), kLeafLine, 1, cv::LINE_8, kShift);
    }
  }
  const mission::MissionResult& res = *in.result;
  for (std::size_t i = 1; i < res.raw_path.size(); ++i) {
    cv::line(img, fixed(toPx(res.raw_path[i - 1])), fixed(toPx(res.raw_path[i])), kRawPath, 2,
             cv::LINE_AA, kShift);
  }
  cv::Mat lut(256, 1, CV_8UC1);
  for (int i = 0; i < 256; ++i) lut.at<std::uint8_t>(i, 0) = static_cast<std::uint8_t>(i);
  cv::applyColorMap(lut, lut, cv::COLORMAP_TURBO);
  const trajectory::Trajectory& traj = res.trajectory;
  for (std::size_t i = 1; i < traj.size(); ++i) {
    const double f = 0.5 * (traj[i - 1].v + traj[i].v) / in.cruise_speed;
    cv::line(img, fixed(toPx({traj[i - 1].x, traj[i - 1].y})), fixed(toPx({traj[i].x, traj[i].y})),
             speedColour(lut, f), 2, cv::LINE_AA, kShift);
  }
  // Waypoints; coincident ones share a marker ("3/12").
  const std::vector<Eigen::Vector2d>& wps = *in.waypoints;
  std::vector<bool> done(wps.size(), false);
  for (std::size_t i = 0; i < wps.size(); ++i) {
    if (done[i]) continue;
    std::string label = std::to_string(i + 1);
    for (std::size_t j = i + 1; j < wps.size(); ++j) {
      if (!done[j] && (wps[j] - wps[i]).norm() < 0.2) {
        done[j] = true;
        label += "/" + std::to_string(j + 1);
      }
    }
    const cv::Point2d p = toPx(wps[i]);
    cv::circle(img, fixed(p), 7 << kShift, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA,
               kShift);
    cv::circle(img, fixed(p), 7 << kShift, kWaypoint, 2, cv::LINE_AA, kShift);
    const cv::Point at(static_cast<int>(p.x) + 9, static_cast<int>(p.y) - 8);
    text(img, label, at, 0.55, cv::Scalar(255, 255, 255), 4);
    text(img, label, at, 0.55, kWaypoint, 2);
  }

  text(img, in.title, cv::Point(8, 23), 0.6);
  // Legend strip.
  const int y0 = kTop + sh + 10;
  int x = 10;
  auto swatch = [&](const cv::Vec3b& c, const std::string& label) {
    cv::rectangle(img, cv::Rect(x, y0, 18, 14), cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
    cv::rectangle(img, cv::Rect(x, y0, 18, 14), cv::Scalar(90, 90, 90), 1);
    text(img, label, cv::Point(x + 24, y0 + 12), 0.45);
    int baseline = 0;
    x += 40 + cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width;
  };
  swatch(kFree, "free");
  swatch(kOccupied, "occupied");
  swatch(kUnknown, "unknown");
  swatch(kInflated, "too close (radius + margin)");
  if (in.tree != nullptr) swatch(kFreeLeaf, "free quadtree leaf");
  // Second row: raw path, waypoints, speed scale, scale bar.
  const int y1 = y0 + 34;
  x = 10;
  cv::line(img, cv::Point(x, y1 + 7), cv::Point(x + 30, y1 + 7), kRawPath, 2, cv::LINE_AA);
  text(img, "raw planner path", cv::Point(x + 36, y1 + 12), 0.45);
  x += 180;
  cv::circle(img, cv::Point(x + 8, y1 + 7), 7, kWaypoint, 2, cv::LINE_AA);
  text(img, "waypoint (visit order)", cv::Point(x + 22, y1 + 12), 0.45);
  x += 210;
  text(img, "trajectory speed 0", cv::Point(x, y1 + 12), 0.45);
  x += 150;
  for (int i = 0; i < 120; ++i) {
    cv::line(img, cv::Point(x + i, y1), cv::Point(x + i, y1 + 14), speedColour(lut, i / 119.0), 1);
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f m/s", in.cruise_speed);
  text(img, buf, cv::Point(x + 126, y1 + 12), 0.45);
  // Scale bar: a round length near a fifth of the map width.
  const double map_w_m = w * grid.resolution();
  double bar_m = 1.0;
  for (const double c : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0}) {
    if (c <= map_w_m / 5.0) bar_m = c;
  }
  const int bar_px = static_cast<int>(std::lround(bar_m / grid.resolution() * scale));
  const int bx = width - bar_px - 20;
  const int by = y1 + 40;
  cv::rectangle(img, cv::Rect(bx, by - 6, bar_px, 6), kBlack, cv::FILLED);
  cv::rectangle(img, cv::Rect(bx, by - 6, bar_px / 2, 6), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, cv::Rect(bx, by - 6, bar_px, 6), kBlack, 1);
  std::snprintf(buf, sizeof buf, "%g m", bar_m);
  text(img, "0", cv::Point(bx - 4, by - 10), 0.45);
  text(img, buf, cv::Point(bx + bar_px - 12, by - 10), 0.45);

  std::vector<std::uint8_t> png;
  try {
    png = encodeBgrPng(img);
  } catch (const image::PngError& e) {
    throw std::runtime_error(png_path + ": cannot encode the render (" + e.what() + ")");
  }
  if (png.empty()) throw std::runtime_error(png_path + ": cannot encode the render");
  // A full disk or a closed pipe is an error, and never leaves half a PNG (docs/robustness.md).
  io::writeFileAtomic(png_path, {reinterpret_cast<const char*>(png.data()), png.size()});
}

}  // namespace p3dx::report
