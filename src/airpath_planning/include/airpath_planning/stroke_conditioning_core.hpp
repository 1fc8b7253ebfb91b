// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_PLANNING__STROKE_CONDITIONING_CORE_HPP_
#define AIRPATH_PLANNING__STROKE_CONDITIONING_CORE_HPP_

#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

#include "airpath_planning/spline_core.hpp"

namespace airpath::planning {

/// How a drawn stroke on the floor (m, `map`) is cleaned up before the spline: a hand's stroke
/// has a hook where the finger started, sharp corners and tremor (issue 22: a "2" reached
/// 352 1/m). The thresholds are floor distances, after the mapping.
struct StrokeConditioning {
  /// Off: one segment through the floor points, exactly as before conditioning existed.
  bool enabled = true;
  /// A corner turns by more than corner_angle_rad between the chords over corner_window_m
  /// (half before, half after the point); corners closer than the window keep the sharpest.
  double corner_angle_rad = std::numbers::pi / 3;  // 60 deg within 2.5 cm (the figures)
  double corner_window_m = 0.025;
  /// A corner needs at least this much drawn path on either side (a shorter end is smoothed
  /// through: a finger coming to rest sideways is no corner).
  double min_segment_m = 0.01;
  /// A hook is a reversal by more than hook_angle_rad within hook_length_m of either end (and
  /// shorter than what remains): the points before (after) it are removed.
  double hook_angle_rad = 2.0 * std::numbers::pi / 3;  // 120 deg
  double hook_length_m = 0.04;
  /// Tremor smoothing between corners: a local quadratic fit, tricube weights over
  /// +-smoothing_window_m of arc length (0: no smoothing), each point moved by at most
  /// smoothing_max_m; corners and the stroke's ends stay where they were drawn.
  double smoothing_window_m = 0.015;
  double smoothing_max_m = 0.002;
  /// The smoothed points the spline passes through are at least this far apart (the ends and
  /// corners always kept; 0: all): an interpolating spline turns what wobble is left between
  /// close points into curvature (0.1 mm over 3 mm is ~90 1/m).
  double knot_spacing_m = 0.008;

  /// Throws std::invalid_argument naming the first bad setting.
  void validate() const;
};

/// A stroke split at its corners.
struct ConditionedStroke {
  /// The smoothed points of each segment, knot_spacing_m apart; segment k ends and segment
  /// k + 1 starts at the same corner point. Each has at least two distinct points.
  std::vector<std::vector<Vec2>> segments;
  /// The drawn turn at each corner (chord to chord over corner_window_m), rad, left positive.
  std::vector<double> corner_turns_rad;
  /// The drawn points without the hooks (repeats kept): what the plan is measured against.
  std::vector<Vec2> drawn;
  size_t hook_points_start = 0;  ///< drawn points removed as the start's hook
  size_t hook_points_end = 0;    ///< and as the end's
};

/// Removes hooks, finds corners, smooths each segment. Disabled: one segment, the points as
/// given. Throws SplineInputError if fewer than two distinct points remain.
ConditionedStroke condition_stroke(std::span<const Vec2> floor_m,
                                   const StrokeConditioning& settings);

/// The signed turn at every point of 'points' between the chord from the point 'half_window_m'
/// of arc length before it and the chord to the one as far after it (clipped at the ends;
/// 0 at the ends themselves), rad in (-pi, pi].
std::vector<double> turning_angles(std::span<const Vec2> points, double half_window_m);

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__STROKE_CONDITIONING_CORE_HPP_
