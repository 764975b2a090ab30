// The mission picture's drawing (mission_draw.hpp), the only code of
// libp3dx_report_mission_draw.so: OpenCV over the scene renderMission prepared.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "mission_draw.hpp"

namespace p3dx::report {
namespace {

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kRawPath(0, 140, 255);     // orange
const cv::Scalar kWaypoint(40, 40, 220);    // red
const cv::Scalar kLeafLine(170, 190, 170);  // grey-green
cv::Vec3b vec(const std::array<std::uint8_t, 3>& c) {
  return {c[0], c[1], c[2]};
}
const cv::Vec3b kFree = vec(mission_draw::kFree);
const cv::Vec3b kOccupied = vec(mission_draw::kOccupied);
const cv::Vec3b kUnknown = vec(mission_draw::kUnknown);
const cv::Vec3b kInflated = vec(mission_draw::kInflated);  // light pink: free, but too close
const cv::Vec3b kFreeLeaf = vec(mission_draw::kFreeLeaf);  // light green: free quadtree leaf
constexpr int kTop = 34;                                   // title strip, px
constexpr int kBottom = 96;                                // legend strip, px

cv::Scalar speedColour(const cv::Mat& lut, double f) {
  const int i = std::clamp(static_cast<int>(std::lround(f * 255.0)), 0, 255);
  const cv::Vec3b c = lut.at<cv::Vec3b>(i, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5,
          const cv::Scalar& colour = kBlack, int thickness = 1) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

void drawScene(const mission_draw::Scene& scene, mission_draw::Picture& out) {
  const int w = scene.width;
  const int h = scene.height;
  const cv::Mat base(h, w, CV_8UC3, const_cast<std::uint8_t*>(scene.base_bgr.data()));
  const double scale = std::clamp(1600.0 / std::max(w, h), 0.25, 4.0);
  const int sw = static_cast<int>(std::lround(w * scale));
  const int sh = static_cast<int>(std::lround(h * scale));
  const int width = std::max(sw, 900);
  cv::Mat img(sh + kTop + kBottom, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat scaled;
  cv::resize(base, scaled, cv::Size(sw, sh), 0, 0,
             scale >= 1.0 ? cv::INTER_NEAREST : cv::INTER_AREA);
  scaled.copyTo(img(cv::Rect(0, kTop, sw, sh)));

  auto toPx = [&](const Eigen::Vector2d& uv) {
    return cv::Point2d(uv.x() * scale, uv.y() * scale + kTop);
  };
  constexpr int kShift = 4;  // sub-pixel drawing
  auto fixed = [&](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x * (1 << kShift))),
                     static_cast<int>(std::lround(p.y * (1 << kShift))));
  };

  for (const auto& [col, row, size] : scene.free_leaves) {
    if (size * scale < 4.0) continue;
    const cv::Point2d a(col * scale, row * scale + kTop);
    const cv::Point2d b((col + size) * scale, (row + size) * scale + kTop);
    cv::rectangle(img, fixed(a), fixed(b), kLeafLine, 1, cv::LINE_8, kShift);
  }
  const std::vector<Eigen::Vector2d>& raw = scene.raw_path;
  for (std::size_t i = 1; i < raw.size(); ++i) {
    cv::line(img, fixed(toPx(raw[i - 1])), fixed(toPx(raw[i])), kRawPath, 2, cv::LINE_AA, kShift);
  }
  cv::Mat lut(256, 1, CV_8UC1);
  for (int i = 0; i < 256; ++i) lut.at<std::uint8_t>(i, 0) = static_cast<std::uint8_t>(i);
  cv::applyColorMap(lut, lut, cv::COLORMAP_TURBO);
  const std::vector<Eigen::Vector2d>& traj = scene.trajectory;
  const std::vector<double>& v = scene.speed;
  for (std::size_t i = 1; i < traj.size(); ++i) {
    const double f = 0.5 * (v[i - 1] + v[i]) / scene.cruise_speed;
    cv::line(img, fixed(toPx(traj[i - 1])), fixed(toPx(traj[i])), speedColour(lut, f), 2,
             cv::LINE_AA, kShift);
  }
  for (std::size_t i = 0; i < scene.waypoints.size(); ++i) {
    const std::string& label = scene.waypoint_labels[i];
    const cv::Point2d p = toPx(scene.waypoints[i]);
    cv::circle(img, fixed(p), 7 << kShift, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA,
               kShift);
    cv::circle(img, fixed(p), 7 << kShift, kWaypoint, 2, cv::LINE_AA, kShift);
    const cv::Point at(static_cast<int>(p.x) + 9, static_cast<int>(p.y) - 8);
    text(img, label, at, 0.55, cv::Scalar(255, 255, 255), 4);
    text(img, label, at, 0.55, kWaypoint, 2);
  }

  text(img, scene.title, cv::Point(8, 23), 0.6);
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
  if (scene.tree) swatch(kFreeLeaf, "free quadtree leaf");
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
  std::snprintf(buf, sizeof buf, "%.2f m/s", scene.cruise_speed);
  text(img, buf, cv::Point(x + 126, y1 + 12), 0.45);
  // Scale bar: a round length near a fifth of the map width.
  const double map_w_m = w * scene.resolution;
  double bar_m = 1.0;
  for (const double c : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0}) {
    if (c <= map_w_m / 5.0) bar_m = c;
  }
  const int bar_px = static_cast<int>(std::lround(bar_m / scene.resolution * scale));
  const int bx = width - bar_px - 20;
  const int by = y1 + 40;
  cv::rectangle(img, cv::Rect(bx, by - 6, bar_px, 6), kBlack, cv::FILLED);
  cv::rectangle(img, cv::Rect(bx, by - 6, bar_px / 2, 6), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, cv::Rect(bx, by - 6, bar_px, 6), kBlack, 1);
  std::snprintf(buf, sizeof buf, "%g m", bar_m);
  text(img, "0", cv::Point(bx - 4, by - 10), 0.45);
  text(img, buf, cv::Point(bx + bar_px - 12, by - 10), 0.45);

  out.width = img.cols;
  out.height = img.rows;
  out.bgr.assign(img.data, img.data + img.total() * img.elemSize());
}

}  // namespace
}  // namespace p3dx::report

extern "C" __attribute__((visibility("default"))) void p3dx_draw_mission(
    const p3dx::report::mission_draw::Scene& scene, p3dx::report::mission_draw::Picture& out) {
  p3dx::report::drawScene(scene, out);
}
