// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_VISION__GESTURE_PATH_HPP_
#define AIRPATH_VISION__GESTURE_PATH_HPP_

#include <opencv2/core.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace airpath::vision {

/// Built-in figures a synthetic gesture can draw.
enum class Figure {
  kCircle,       ///< one turn, counter-clockwise on screen, starting at the right
  kFigureEight,  ///< a lying eight (Gerono lemniscate), both lobes once
  kSCurve,       ///< one period of a sine from left to right: a lying S
  kLine,         ///< a straight stroke from left to right
};

/// "circle", "figure_eight", "s_curve", "line".
std::string_view to_string(Figure figure);
/// The figure called 'name'; throws std::invalid_argument listing the known names.
Figure parse_figure(std::string_view name);

/// One sample of a path: time since the start of the stroke and position in image px.
struct PathPoint {
  double t_s = 0.0;
  cv::Point2d p_px;
};

/// A stroke in image coordinates (px, x right, y down) over time, linear between samples.
class GesturePath {
 public:
  /// 'figure' centred in an image of 'size', drawn at constant parameter speed in 'duration_s'.
  /// The figure spans 60 % of the smaller image side (the eight and the curves 90 % of the
  /// width at most). Throws std::invalid_argument for a non-positive duration or empty size.
  static GesturePath figure(Figure figure, cv::Size size, double duration_s);

  /// Samples 'points' (at least 2, times strictly increasing; shifted to start at 0).
  /// Throws std::invalid_argument.
  static GesturePath from_points(std::vector<PathPoint> points);

  /// A CSV file of rows `x,y` (px) or `x,y,t_s`, optionally after one header line; empty
  /// lines and lines starting with '#' are skipped. Without times the points are spaced at
  /// 'speed_px_s' along the polyline (repeated points dropped). Throws std::invalid_argument
  /// as "file:line: problem".
  static GesturePath from_csv(const std::string& file, double speed_px_s);

  /// Position at 't_s' (clamped to the ends).
  cv::Point2d at(double t_s) const;
  double duration_s() const noexcept { return points_.back().t_s; }
  const std::vector<PathPoint>& points() const noexcept { return points_; }

 private:
  explicit GesturePath(std::vector<PathPoint> points) : points_(std::move(points)) {}
  std::vector<PathPoint> points_;
};

}  // namespace airpath::vision

#endif  // AIRPATH_VISION__GESTURE_PATH_HPP_
