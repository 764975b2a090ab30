#include "p3dx/report/run_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "p3dx/map/occupancy_grid.hpp"
#include "p3dx/report/plot.hpp"

namespace p3dx::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Style solid(int color, int thickness = 2) {
  return Style{paletteColor(color), thickness, false};
}
Style dashed(int color, int thickness = 2) {
  return Style{paletteColor(color), thickness, true};
}

/// Collects one field of every state as a series.
template <class F>
std::vector<double> column(const std::vector<p3dx::state_t>& states, F f) {
  std::vector<double> out;
  out.reserve(states.size());
  for (const auto& s : states) out.push_back(f(s));
  return out;
}

bool saveFigure(const Figure& figure, const std::filesystem::path& path, FigureLog& log) {
  if (!figure.save(path.string())) {
    log.failed.push_back(path.string());
    return false;
  }
  log.written.push_back(path.string());
  return true;
}

// What the avoidance step saw and did (P3DX_AVOIDANCE), drawn on the map: every cell the local
// layer held as static (a bench, a box: once each), the places it waited, each detour's path
// and where it bumped.
void drawAvoidance(const RunRecord& run, Panel& p) {
  if (run.avoidances.empty()) return;
  std::vector<double> cx, cy, wx, wy, bx, by, dx, dy;
  std::set<std::pair<long, long>> seen;
  const auto near = [](const std::vector<double>& xs, const std::vector<double>& ys, double x,
                       double y, double d) {
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (std::hypot(xs[i] - x, ys[i] - y) < d) return true;
    }
    return false;
  };
  std::int32_t bumps = 0;
  double detour_x = kNaN, detour_y = kNaN;
  for (const p3dx::avoidance_t& a : run.avoidances) {
    const double cell = a.cell_size > 0.0 ? a.cell_size : 0.1;
    for (std::size_t i = 0; i < a.cell_static.size() && i < a.cell_x.size() && i < a.cell_y.size();
         ++i) {
      if (a.cell_static[i] == 0) continue;
      const std::pair<long, long> key{std::lround(a.cell_x[i] / cell),
                                      std::lround(a.cell_y[i] / cell)};
      if (!seen.insert(key).second) continue;
      cx.push_back(a.cell_x[i]);
      cy.push_back(a.cell_y[i]);
    }
    const bool waiting =
        a.mode == p3dx::avoidance_t::MODE_WAITING || a.mode == p3dx::avoidance_t::MODE_GIVING_WAY;
    if (waiting && !near(wx, wy, a.pose_x, a.pose_y, 0.3)) {
      wx.push_back(a.pose_x);
      wy.push_back(a.pose_y);
    }
    if (a.bumps > bumps) {
      bx.push_back(a.pose_x);
      by.push_back(a.pose_y);
      bumps = a.bumps;
    }
    // A new detour (its first point moved): its path, NaN-separated from the others.
    if (a.detour != p3dx::avoidance_t::DETOUR_NONE && !a.detour_x.empty() &&
        a.detour_x.size() == a.detour_y.size() &&
        !(a.detour_x.front() == detour_x && a.detour_y.front() == detour_y)) {
      detour_x = a.detour_x.front();
      detour_y = a.detour_y.front();
      dx.insert(dx.end(), a.detour_x.begin(), a.detour_x.end());
      dy.insert(dy.end(), a.detour_y.begin(), a.detour_y.end());
      dx.push_back(kNaN);
      dy.push_back(kNaN);
    }
  }
  if (!cx.empty()) p.markers(cx, cy, solid(3), 2, "obstacles the sonars saw");
  if (!dx.empty()) p.line(dx, dy, solid(4, 2), "detours");
  if (!wx.empty()) p.markers(wx, wy, solid(7), 6, "waited");
  if (!bx.empty()) p.markers(bx, by, solid(3), 8, "bumps");
}

bool drawMap(const RunRecord& run, const MapImage* map, const std::filesystem::path& out,
             FigureLog& log) {
  Figure figure(1400, 1000, "Paths of the run");
  Panel& p = figure.addPanel();
  p.setEqualAspect(true);
  p.setLabels("x (m)", "y (m)");
  const auto& st = run.states;
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  auto extend = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) continue;
      x_lo = std::min(x_lo, xs[i]);
      x_hi = std::max(x_hi, xs[i]);
      y_lo = std::min(y_lo, ys[i]);
      y_hi = std::max(y_hi, ys[i]);
    }
  };
  if (run.has_plan) {
    p.line(run.plan.x, run.plan.y, Style{cv::Scalar(40, 40, 40), 2, true}, "reference");
    extend(run.plan.x, run.plan.y);
  }
  const bool truth = !st.empty() && st.front().has_truth;
  const bool estimate = !st.empty() && st.back().has_estimate;
  const auto ox = column(st, [](const auto& s) { return s.odom_x; });
  const auto oy = column(st, [](const auto& s) { return s.odom_y; });
  p.line(ox, oy, solid(1), "odometry");
  extend(ox, oy);
  if (truth) {
    const auto tx = column(st, [](const auto& s) { return s.has_truth ? s.true_x : kNaN; });
    const auto ty = column(st, [](const auto& s) { return s.has_truth ? s.true_y : kNaN; });
    p.line(tx, ty, solid(0, 3), "true");
    extend(tx, ty);
  }
  if (estimate) {
    const auto ex = column(st, [](const auto& s) { return s.has_estimate ? s.pose_x : kNaN; });
    const auto ey = column(st, [](const auto& s) { return s.has_estimate ? s.pose_y : kNaN; });
    p.line(ex, ey, solid(2, 1), "estimate");  // thin, on top of the truth
    extend(ex, ey);
  }
  drawAvoidance(run, p);
  if (run.has_plan && !run.plan.waypoint_x.empty()) {
    p.markers(run.plan.waypoint_x, run.plan.waypoint_y, solid(5), 6, "waypoints");
    extend(run.plan.waypoint_x, run.plan.waypoint_y);
  }
  if (!st.empty()) {
    const auto& a = st.front();
    const auto& b = st.back();
    p.markers({truth ? a.true_x : a.pose_x}, {truth ? a.true_y : a.pose_y}, solid(6), 7, "start");
    p.markers({truth ? b.true_x : b.pose_x}, {truth ? b.true_y : b.pose_y}, solid(3), 7, "end");
  }
  const double margin = std::max(1.0, 0.05 * std::max(x_hi - x_lo, y_hi - y_lo));
  p.setLimits(x_lo - margin, x_hi + margin, y_lo - margin, y_hi + margin);
  if (map != nullptr) p.background(map->bgr, map->resolution, map->origin_x, map->origin_y);
  return saveFigure(figure, out / "map.png", log);
}

bool drawSeries(const RunRecord& run, const std::filesystem::path& out, FigureLog& log) {
  const auto& st = run.states;
  const auto t = column(st, [&](const auto& s) { return secondsSince(s.utime, run.t0_us); });
  bool ok = true;
  {
    Figure figure(1400, 600, "Angular velocity: reference vs commanded vs measured");
    Panel& p = figure.addPanel();
    p.setLabels("t (s)", "omega (rad/s)");
    p.line(t, column(st, [](const auto& s) { return s.omega_ref; }), dashed(7), "omega_ref");
    p.line(t, column(st, [](const auto& s) { return s.omega_cmd; }), solid(1), "omega commanded");
    p.line(t, column(st, [](const auto& s) { return s.omega_meas; }), solid(0), "omega measured");
    p.autoLimits(0.05, true);
    ok = saveFigure(figure, out / "omega.png", log) && ok;
  }
  {
    Figure figure(1400, 600, "Linear velocity");
    Panel& p = figure.addPanel();
    p.setLabels("t (s)", "v (m/s)");
    p.line(t, column(st, [](const auto& s) { return s.v_ref; }), dashed(7), "v_ref");
    p.line(t, column(st, [](const auto& s) { return s.v_cmd; }), solid(1), "v commanded");
    p.line(t, column(st, [](const auto& s) { return s.v_meas; }), solid(0), "v measured");
    p.autoLimits(0.05, true);
    ok = saveFigure(figure, out / "v.png", log) && ok;
  }
  {
    Figure figure(1400, 600, "Cross-track error");
    Panel& p = figure.addPanel();
    p.setLabels("t (s)", "error (m)");
    p.hline(0.0, Style{cv::Scalar(120, 120, 120), 1, false}, "");
    p.line(t, column(st, [](const auto& s) { return s.e_y; }), solid(1), "e_y (controller)");
    if (!st.empty() && st.front().has_truth) {
      // Lateral offset of the reference from the true pose, in the reference's frame: the same
      // sign convention as e_y, without the localization error.
      p.line(t,
             column(st,
                    [](const auto& s) {
                      if (!s.has_truth) return kNaN;
                      return (s.true_x - s.ref_x) * std::sin(s.ref_theta) -
                             (s.true_y - s.ref_y) * std::cos(s.ref_theta);
                    }),
             solid(0), "cross-track (true pose)");
    }
    p.autoLimits(0.05, true);
    ok = saveFigure(figure, out / "cross_track.png", log) && ok;
  }
  {
    Figure figure(1400, 1000, "Sonar ranges and the angular velocity");
    Panel& top = figure.addPanel(1.4);
    top.setLabels("t (s)", "range (m)", "front sonars (5 m = no echo)");
    static const char* kNames[8] = {"s0 +90", "s1 +50", "s2 +30", "s3 +10",
                                    "s4 -10", "s5 -30", "s6 -50", "s7 -90"};
    std::vector<double> ts;
    for (const auto& s : run.sonars) ts.push_back(secondsSince(s.utime, run.t0_us));
    double range_max = 0.6;
    for (int i = 0; i < 8; ++i) {
      std::vector<double> r;
      for (const auto& s : run.sonars) {
        r.push_back(s.range[i]);
        if (s.range[i] < 4.99) range_max = std::max(range_max, s.range[i]);
      }
      top.line(ts, r, Style{paletteColor(i), 1, false}, kNames[i]);
    }
    top.hline(0.45, Style{cv::Scalar(0, 160, 255), 2, true}, "level 1: 0.45 m");
    top.hline(0.35, Style{cv::Scalar(0, 0, 230), 2, true}, "level 2: 0.35 m");
    top.hline(0.25, Style{cv::Scalar(0, 0, 120), 2, true}, "level 2 (+-90): 0.25 m");
    Panel& bottom = figure.addPanel(1.0);
    bottom.setLabels("t (s)", "omega (rad/s)", "angular velocity and the sonar turn-away term");
    bottom.line(t, column(st, [](const auto& s) { return s.omega_cmd; }), solid(1),
                "omega commanded");
    bottom.line(t, column(st, [](const auto& s) { return s.sonar_adjust; }), solid(3),
                "sonar_adjust");
    bottom.line(t, column(st, [](const auto& s) { return 0.1 * s.danger_level; }),
                Style{cv::Scalar(0, 0, 200), 1, true}, "danger level x 0.1");
    bottom.autoLimits(0.05, true);
    // The range of the times, not the first and last: one message's utime may be anything.
    double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo;
    for (const std::vector<double>& times : {std::cref(t), std::cref(ts)}) {
      for (double x : times) {
        if (!std::isfinite(x)) continue;
        t_lo = std::min(t_lo, x);
        t_hi = std::max(t_hi, x);
      }
    }
    if (!(t_lo <= t_hi)) {
      t_lo = 0.0;
      t_hi = 1.0;
    }
    top.setLimits(t_lo, t_hi, 0.0, std::min(5.2, range_max * 1.1));
    bottom.setXLimits(t_lo, t_hi);
    ok = saveFigure(figure, out / "sonar.png", log) && ok;
  }
  return ok;
}

}  // namespace

MapImage loadMapImage(const std::string& yaml_path) {
  // The map as the planner and the daemon read it (map::loadMap), drawn free white, occupied
  // black and unknown grey as in a map_server image.
  const map::OccupancyGrid grid = map::loadMap(yaml_path);
  cv::Mat gray(grid.height(), grid.width(), CV_8UC1);
  for (int r = 0; r < grid.height(); ++r) {
    for (int c = 0; c < grid.width(); ++c) {
      const map::CellState state = grid.at(c, r);
      gray.at<std::uint8_t>(r, c) = state == map::CellState::kFree       ? 254
                                    : state == map::CellState::kOccupied ? 0
                                                                         : 205;
    }
  }
  MapImage m;
  m.resolution = grid.resolution();
  m.origin_x = grid.origin().x;
  m.origin_y = grid.origin().y;
  // Lighten it so the paths stand out: free stays white, walls become mid grey.
  gray.convertTo(gray, CV_8U, 0.55, 255 * 0.45);
  cv::cvtColor(gray, m.bgr, cv::COLOR_GRAY2BGR);
  return m;
}

bool writeRunFigures(const RunRecord& run, const MapImage* map, const std::filesystem::path& dir,
                     FigureLog& log) {
  bool ok = drawMap(run, map, dir, log);
  ok = drawSeries(run, dir, log) && ok;
  return ok;
}

}  // namespace p3dx::report
