#pragma once
/// @file
/// A small plotting helper over OpenCV for the figures of a run (p3report): a figure of stacked
/// panels, each with axes, "nice" ticks (1-2-5 steps), a grid, labelled axes with units, lines,
/// horizontal reference lines, markers, an optional raster background (a map) and a legend.

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace p3dx::report {

/// A line style.
struct Style {
  cv::Scalar color{0, 0, 0};  ///< BGR
  int thickness = 2;          ///< pixels
  bool dashed = false;        ///< drawn as dashes
};

/// A drawn picture (8-bit grey, BGR or BGRA, as OpenCV draws) as PNG bytes.
/// @throws image::PngError for any other kind of cv::Mat.
std::vector<std::uint8_t> encodeBgrPng(const cv::Mat& bgr);

/// Tick positions between @p lo and @p hi at a 1-2-5 step giving about @p target ticks; the
/// step is returned in @p step.
std::vector<double> niceTicks(double lo, double hi, int target, double& step);

/// Formats a tick value with as many decimals as @p step needs.
std::string formatTick(double value, double step);

/// One panel: a data rectangle mapped to a pixel rectangle of the figure.
class Panel {
 public:
  /// Sets the data limits. An empty or degenerate range is widened around its value.
  void setLimits(double x_lo, double x_hi, double y_lo, double y_hi);
  /// Sets the limits to the bounds of every series added so far, plus @p margin (a fraction of
  /// the span) on each side. @p include_zero_y keeps y = 0 visible.
  void autoLimits(double margin = 0.05, bool include_zero_y = false);
  /// Sets the x limits only (e.g. to align stacked panels after autoLimits()).
  void setXLimits(double x_lo, double x_hi) { setLimits(x_lo, x_hi, y_lo_, y_hi_); }
  /// Keeps one data unit the same length on both axes (for maps); widens a range to fit.
  void setEqualAspect(bool equal) { equal_aspect_ = equal; }

  /// Axis labels (with units, "t (s)") and the panel title.
  void setLabels(std::string x_label, std::string y_label, std::string title = "");

  /// A polyline through (xs[i], ys[i]); NaN values break the line. Listed in the legend when
  /// @p label is not empty.
  void line(std::vector<double> xs, std::vector<double> ys, Style style, std::string label);
  /// A horizontal line at @p y across the panel.
  void hline(double y, Style style, std::string label);
  /// Markers (filled circles of @p radius pixels) at the points.
  void markers(std::vector<double> xs, std::vector<double> ys, Style style, int radius,
               std::string label);
  /// A grayscale or colour raster drawn under everything: pixel (c, r) covers world
  /// x in origin_x + [c, c+1) * resolution, y in origin_y + [rows-1-r, rows-r) * resolution.
  void background(cv::Mat image, double resolution, double origin_x, double origin_y);

 private:
  friend class Figure;
  struct Series {
    std::vector<double> xs, ys;
    Style style;
    std::string label;
    enum Kind { kLine, kHLine, kMarkers } kind = kLine;
    int radius = 0;
  };
  void draw(cv::Mat& canvas, const cv::Rect& area) const;

  std::vector<Series> series_;
  double x_lo_ = 0, x_hi_ = 1, y_lo_ = 0, y_hi_ = 1;
  bool equal_aspect_ = false;
  std::string x_label_, y_label_, title_;
  cv::Mat background_;
  double bg_resolution_ = 0, bg_origin_x_ = 0, bg_origin_y_ = 0;
};

/// A figure of panels stacked top to bottom.
class Figure {
 public:
  /// A white @p width x @p height canvas with @p title on top.
  Figure(int width, int height, std::string title);
  /// Adds a panel taking @p weight shares of the height; the reference stays valid for the
  /// figure's lifetime.
  Panel& addPanel(double weight = 1.0);
  /// Renders every panel.
  cv::Mat render() const;
  /// Renders and writes a PNG. Returns false when the file cannot be written.
  bool save(const std::string& path) const;

 private:
  int width_, height_;
  std::string title_;
  std::deque<Panel> panels_;  // deque: references stay valid as panels are added
  std::vector<double> weights_;
};

/// Colours for successive series (a colour-blind-friendly palette, BGR).
cv::Scalar paletteColor(int index);

}  // namespace p3dx::report
