#include "p3dx/report/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "p3dx/image/png.hpp"
#include "p3dx/io/files.hpp"

namespace p3dx::report {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.45;
constexpr double kLabelScale = 0.55;
constexpr int kMarginLeft = 86;
constexpr int kMarginRight = 24;
constexpr int kMarginTop = 34;
constexpr int kMarginBottom = 56;
constexpr int kShift = 4;             // sub-pixel bits of cv::line coordinates
constexpr double kDashOn = 10.0;      // px drawn of each dash period
constexpr double kDashPeriod = 16.0;  // px
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);

/// A value in pixels, as fixed point for cv drawing, clamped so that int never overflows.
int fixedPoint(double px) {
  px = std::clamp(px, -1e5, 1e5);
  return static_cast<int>(std::lround(px * (1 << kShift)));
}

cv::Point toPoint(double u, double v) {
  return {fixedPoint(u), fixedPoint(v)};
}

void text(cv::Mat& img, const std::string& s, cv::Point org, double scale, int thickness = 1,
          const cv::Scalar& color = kBlack) {
  cv::putText(img, s, org, kFont, scale, color, thickness, cv::LINE_AA);
}

cv::Size textSize(const std::string& s, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &baseline);
}

/// Clips the segment to the rectangle [lo, hi]^2 (Liang-Barsky); false when nothing is left.
bool clip(double& u0, double& v0, double& u1, double& v1, double u_lo, double v_lo, double u_hi,
          double v_hi) {
  const double du = u1 - u0, dv = v1 - v0;
  double a = 0.0, b = 1.0;
  const double p[4] = {-du, du, -dv, dv};
  const double q[4] = {u0 - u_lo, u_hi - u0, v0 - v_lo, v_hi - v0};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) {
      a = std::max(a, r);
    } else {
      b = std::min(b, r);
    }
  }
  if (a > b) return false;
  const double su = u0, sv = v0;
  u0 = su + a * du;
  v0 = sv + a * dv;
  u1 = su + b * du;
  v1 = sv + b * dv;
  return true;
}

/// Draws a dashed or solid segment (ROI pixel coordinates, doubles). The segment is first
/// clipped to the image (with a margin for the line width), so the dash loop is bounded by the
/// panel whatever the data: a point 10^13 px away (one state with a huge utime) made it spin.
void segment(cv::Mat& img, double u0, double v0, double u1, double v1, const Style& style,
             double& dash_phase) {
  if (!std::isfinite(u0) || !std::isfinite(v0) || !std::isfinite(u1) || !std::isfinite(v1)) return;
  const double pad = 2.0 * style.thickness + 2.0;
  const double len_before = std::hypot(u1 - u0, v1 - v0);
  if (!clip(u0, v0, u1, v1, -pad, -pad, img.cols + pad, img.rows + pad)) {
    if (std::isfinite(len_before)) dash_phase = std::fmod(dash_phase + len_before, kDashPeriod);
    return;
  }
  if (!style.dashed) {
    cv::line(img, toPoint(u0, v0), toPoint(u1, v1), style.color, style.thickness, cv::LINE_AA,
             kShift);
    return;
  }
  const double on = kDashOn, period = kDashPeriod;
  const double len = std::hypot(u1 - u0, v1 - v0);
  double d = 0.0;
  while (d < len) {
    const double phase = std::fmod(dash_phase + d, period);
    const double step =
        phase < on ? std::min(on - phase, len - d) : std::min(period - phase, len - d);
    if (phase < on) {
      const double a = d / len, b = (d + step) / len;
      cv::line(img, toPoint(u0 + a * (u1 - u0), v0 + a * (v1 - v0)),
               toPoint(u0 + b * (u1 - u0), v0 + b * (v1 - v0)), style.color, style.thickness,
               cv::LINE_AA, kShift);
    }
    d += std::max(step, 1e-9);
  }
  dash_phase = std::fmod(dash_phase + len, period);
}

}  // namespace

std::vector<double> niceTicks(double lo, double hi, int target, double& step) {
  std::vector<double> ticks;
  const double span = hi - lo;
  if (!(span > 0) || !std::isfinite(span) || target < 1) {
    step = 1.0;
    return ticks;
  }
  const double raw = span / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  step = (norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0) * mag;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double t = first; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
    if (ticks.size() > 100) break;
  }
  return ticks;
}

std::string formatTick(double value, double step) {
  int decimals = 0;
  if (step > 0 && step < 1) decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  decimals = std::clamp(decimals, 0, 6);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}

void Panel::setLimits(double x_lo, double x_hi, double y_lo, double y_hi) {
  auto widen = [](double& lo, double& hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      lo = 0.0;
      hi = 1.0;
    }
    if (hi - lo < 1e-9) {
      const double pad = std::max(std::abs(lo) * 0.1, 0.5);
      lo -= pad;
      hi += pad;
    }
  };
  widen(x_lo, x_hi);
  widen(y_lo, y_hi);
  x_lo_ = x_lo;
  x_hi_ = x_hi;
  y_lo_ = y_lo;
  y_hi_ = y_hi;
}

void Panel::autoLimits(double margin, bool include_zero_y) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  for (const auto& s : series_) {
    for (std::size_t i = 0; i < s.ys.size(); ++i) {
      if (!std::isfinite(s.ys[i])) continue;
      y_lo = std::min(y_lo, s.ys[i]);
      y_hi = std::max(y_hi, s.ys[i]);
      if (s.kind != Series::kHLine && i < s.xs.size() && std::isfinite(s.xs[i])) {
        x_lo = std::min(x_lo, s.xs[i]);
        x_hi = std::max(x_hi, s.xs[i]);
      }
    }
  }
  if (include_zero_y) {
    y_lo = std::min(y_lo, 0.0);
    y_hi = std::max(y_hi, 0.0);
  }
  const double mx = (x_hi - x_lo) * margin, my = (y_hi - y_lo) * margin;
  setLimits(x_lo - mx, x_hi + mx, y_lo - my, y_hi + my);
}

void Panel::setLabels(std::string x_label, std::string y_label, std::string title) {
  x_label_ = std::move(x_label);
  y_label_ = std::move(y_label);
  title_ = std::move(title);
}

void Panel::line(std::vector<double> xs, std::vector<double> ys, Style style, std::string label) {
  series_.push_back({std::move(xs), std::move(ys), style, std::move(label), Series::kLine, 0});
}

void Panel::hline(double y, Style style, std::string label) {
  series_.push_back({{}, {y}, style, std::move(label), Series::kHLine, 0});
}

void Panel::markers(std::vector<double> xs, std::vector<double> ys, Style style, int radius,
                    std::string label) {
  series_.push_back(
      {std::move(xs), std::move(ys), style, std::move(label), Series::kMarkers, radius});
}

void Panel::background(cv::Mat image, double resolution, double origin_x, double origin_y) {
  background_ = std::move(image);
  bg_resolution_ = resolution;
  bg_origin_x_ = origin_x;
  bg_origin_y_ = origin_y;
}

void Panel::draw(cv::Mat& canvas, const cv::Rect& area) const {
  // The legend goes right of the plot, outside it, so that it never hides a path or the map.
  std::vector<const Series*> entries;
  int legend_w = 0;
  for (const auto& s : series_) {
    if (s.label.empty()) continue;
    entries.push_back(&s);
    legend_w = std::max(legend_w, textSize(s.label, kTickScale).width);
  }
  const int box_w = entries.empty() ? 0 : legend_w + 50;
  const int right = kMarginRight + (entries.empty() ? 0 : box_w + 8);
  const cv::Rect plot(area.x + kMarginLeft, area.y + kMarginTop,
                      std::max(10, area.width - kMarginLeft - right),
                      std::max(10, area.height - kMarginTop - kMarginBottom));
  double x_lo = x_lo_, x_hi = x_hi_, y_lo = y_lo_, y_hi = y_hi_;
  if (equal_aspect_) {
    const double scale = std::min(plot.width / (x_hi - x_lo), plot.height / (y_hi - y_lo));
    const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
    x_lo = cx - 0.5 * plot.width / scale;
    x_hi = cx + 0.5 * plot.width / scale;
    y_lo = cy - 0.5 * plot.height / scale;
    y_hi = cy + 0.5 * plot.height / scale;
  }
  const double kx = plot.width / (x_hi - x_lo), ky = plot.height / (y_hi - y_lo);
  auto u = [&](double x) { return (x - x_lo) * kx; };
  auto v = [&](double y) { return plot.height - (y - y_lo) * ky; };
  cv::Mat roi = canvas(plot);

  if (!background_.empty() && bg_resolution_ > 0) {
    const double res = bg_resolution_;
    const double rows = background_.rows;
    cv::Mat m = (cv::Mat_<double>(2, 3) << kx * res, 0.0, kx * (bg_origin_x_ + 0.5 * res - x_lo),
                 0.0, ky * res, plot.height - ky * (bg_origin_y_ + (rows - 0.5) * res - y_lo));
    cv::warpAffine(background_, roi, m, roi.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
  }

  // Grid and ticks.
  double x_step = 1, y_step = 1;
  const auto x_ticks = niceTicks(x_lo, x_hi, std::max(2, plot.width / 110), x_step);
  const auto y_ticks = niceTicks(y_lo, y_hi, std::max(2, plot.height / 60), y_step);
  const bool grid = background_.empty();
  for (double t : x_ticks) {
    const double px = u(t);
    if (grid) cv::line(roi, toPoint(px, 0), toPoint(px, plot.height), kGrid, 1, cv::LINE_8, kShift);
    const int sx = plot.x + static_cast<int>(std::lround(px));
    cv::line(canvas, {sx, plot.y + plot.height}, {sx, plot.y + plot.height + 5}, kBlack, 1);
    const std::string s = formatTick(t, x_step);
    const cv::Size ts = textSize(s, kTickScale);
    text(canvas, s, {sx - ts.width / 2, plot.y + plot.height + 8 + ts.height}, kTickScale);
  }
  for (double t : y_ticks) {
    const double py = v(t);
    if (grid) cv::line(roi, toPoint(0, py), toPoint(plot.width, py), kGrid, 1, cv::LINE_8, kShift);
    const int sy = plot.y + static_cast<int>(std::lround(py));
    cv::line(canvas, {plot.x - 5, sy}, {plot.x, sy}, kBlack, 1);
    const std::string s = formatTick(t, y_step);
    const cv::Size ts = textSize(s, kTickScale);
    text(canvas, s, {plot.x - 8 - ts.width, sy + ts.height / 2}, kTickScale);
  }

  // Series.
  for (const auto& s : series_) {
    double phase = 0.0;
    if (s.kind == Series::kHLine) {
      if (!s.ys.empty()) segment(roi, 0, v(s.ys[0]), plot.width, v(s.ys[0]), s.style, phase);
    } else if (s.kind == Series::kMarkers) {
      for (std::size_t i = 0; i < s.xs.size() && i < s.ys.size(); ++i) {
        if (!std::isfinite(s.xs[i]) || !std::isfinite(s.ys[i])) continue;
        cv::circle(roi, toPoint(u(s.xs[i]), v(s.ys[i])), s.radius << kShift, s.style.color,
                   cv::FILLED, cv::LINE_AA, kShift);
        cv::circle(roi, toPoint(u(s.xs[i]), v(s.ys[i])), s.radius << kShift, kBlack, 1, cv::LINE_AA,
                   kShift);
      }
    } else {
      const std::size_t n = std::min(s.xs.size(), s.ys.size());
      for (std::size_t i = 1; i < n; ++i) {
        const double x0 = s.xs[i - 1], y0 = s.ys[i - 1], x1 = s.xs[i], y1 = s.ys[i];
        if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) {
          continue;
        }
        segment(roi, u(x0), v(y0), u(x1), v(y1), s.style, phase);
      }
    }
  }
  cv::rectangle(canvas, plot, kBlack, 1);

  // Labels and title.
  if (!title_.empty()) {
    const cv::Size ts = textSize(title_, 0.6, 1);
    text(canvas, title_, {plot.x + (plot.width - ts.width) / 2, area.y + kMarginTop - 10}, 0.6, 1);
  }
  if (!x_label_.empty()) {
    const cv::Size ts = textSize(x_label_, kLabelScale);
    text(canvas, x_label_, {plot.x + (plot.width - ts.width) / 2, plot.y + plot.height + 46},
         kLabelScale);
  }
  if (!y_label_.empty()) {
    const cv::Size ts = textSize(y_label_, kLabelScale);
    cv::Mat label(ts.height + 10, ts.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    text(label, y_label_, {2, ts.height + 3}, kLabelScale);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x0 = area.x + 4;
    const int y0 = std::max(area.y, plot.y + (plot.height - rotated.rows) / 2);
    const cv::Rect dst(x0, y0, rotated.cols, std::min(rotated.rows, canvas.rows - y0));
    if (dst.height > 0 && dst.x + dst.width <= canvas.cols) {
      rotated(cv::Rect(0, 0, dst.width, dst.height)).copyTo(canvas(dst));
    }
  }

  // Legend, right of the plot at its top.
  if (!entries.empty()) {
    const int row_h = 18;
    const int box_h = static_cast<int>(entries.size()) * row_h + 8;
    const cv::Rect box(plot.x + plot.width + 8, plot.y, box_w, box_h);
    cv::rectangle(canvas, box, cv::Scalar(160, 160, 160), 1);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Series& s = *entries[i];
      const int y = box.y + 4 + static_cast<int>(i) * row_h + row_h / 2;
      double phase = 0.0;
      if (s.kind == Series::kMarkers) {
        cv::circle(canvas, {box.x + 20, y}, std::max(3, s.radius), s.style.color, cv::FILLED,
                   cv::LINE_AA);
      } else {
        segment(canvas, box.x + 6, y, box.x + 36, y, s.style, phase);
      }
      text(canvas, s.label, {box.x + 42, y + 5}, kTickScale);
    }
  }
}

Figure::Figure(int width, int height, std::string title)
    : width_(width), height_(height), title_(std::move(title)) {}

Panel& Figure::addPanel(double weight) {
  panels_.emplace_back();
  weights_.push_back(weight);
  return panels_.back();
}

std::vector<std::uint8_t> encodeBgrPng(const cv::Mat& bgr) {
  if (bgr.depth() != CV_8U ||
      !(bgr.channels() == 1 || bgr.channels() == 3 || bgr.channels() == 4)) {
    throw image::PngError("cannot encode a picture that is not 8-bit grey, BGR or BGRA");
  }
  return image::encodePng(bgr.data, bgr.cols, bgr.rows, bgr.channels(), true, bgr.step[0]);
}

cv::Mat Figure::render() const {
  cv::Mat canvas(height_, width_, CV_8UC3, cv::Scalar(255, 255, 255));
  const int title_h = 40;
  const cv::Size ts = textSize(title_, 0.8, 2);
  text(canvas, title_, {(width_ - ts.width) / 2, 28}, 0.8, 2);
  double total = 0;
  for (double w : weights_) total += w;
  double y = title_h;
  for (std::size_t i = 0; i < panels_.size(); ++i) {
    const double h = (height_ - title_h) * weights_[i] / total;
    const cv::Rect area(0, static_cast<int>(y), width_, static_cast<int>(h));
    panels_[i].draw(canvas, area);
    y += h;
  }
  return canvas;
}

bool Figure::save(const std::string& path) const {
  std::vector<std::uint8_t> png;
  try {
    png = encodeBgrPng(render());
  } catch (const std::exception&) {
    return false;
  }
  // Checked and whole: a full disk is an error, never half a PNG (docs/robustness.md).
  try {
    io::writeFileAtomic(path, {reinterpret_cast<const char*>(png.data()), png.size()});
  } catch (const io::FileError&) {
    return false;
  }
  return true;
}

cv::Scalar paletteColor(int index) {
  // Okabe-Ito, BGR.
  static const cv::Scalar kColors[] = {{178, 114, 0},  {0, 94, 213},    {115, 158, 0},
                                       {0, 159, 230},  {167, 121, 204}, {233, 180, 86},
                                       {66, 228, 240}, {60, 60, 60}};
  return kColors[static_cast<std::size_t>(index) % 8];
}

}  // namespace p3dx::report
