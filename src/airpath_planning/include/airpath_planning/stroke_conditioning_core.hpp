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
  /// 60 deg (the figure) over 5 cm: a shorter window measures more of the tremor and
  /// the detector's noise where the hand slows (0.3 px is 1.5 mm at 5 mm/px). On the corpus
  /// (seeds 1-3) both 2.5 and 5 cm find exactly the designed corners at 0.3 px of tremor; at
  /// 1 px 2.5 cm found up to 8 in the corner-free spiral, 5 cm up to 5. The glyphs' tightest
  /// arcs (15 cm radius) turn 19 deg over 5 cm, their corners 90 deg and more.
  double corner_angle_rad = std::numbers::pi / 3;
  double corner_window_m = 0.05;
  /// A corner needs at least this much drawn path on either side (a shorter end is smoothed
  /// through: a finger coming to rest sideways is no corner).
  double min_segment_m = 0.01;
  /// A hook is a reversal by more than hook_angle_rad within hook_length_m of either end (and
  /// shorter than what remains, and no other turn above corner_angle_rad within twice its
  /// length beyond it: that is a zigzag's first tooth): the points before (after) it are
  /// removed.
  /// A finger's flick is about 6 % of a 300 px glyph (the corpus's 18 px, stroke_corpus.hpp):
  /// 6 cm on the floor at fit_size_m 1.0, 9 cm at the deploy's 1.5 m.
  double hook_angle_rad = 2.0 * std::numbers::pi / 3;  // 120 deg
  double hook_length_m = 0.12;
  /// Tremor smoothing between corners: a local quadratic fit, tricube weights over
  /// +-smoothing_window_m of arc length (0: no smoothing), each point moved by at most
  /// smoothing_max_m; corners and the stroke's ends stay where they were drawn.
  /// 10 cm: where the hand is fast the camera's points are 7 cm apart on the floor (15 px at
  /// 5 mm/px), and a window of 1.5 cm held no neighbour to fit: the spline went through the
  /// detector's 1.5 mm of noise and the plan crawled on its curvature changes (the corpus
  /// at 0.3 m/s: 28-107 s, max |kappa| 41-190 1/m; with 10 cm and 2 cm knots 18-64 s, 8-26).
  double smoothing_window_m = 0.1;
  double smoothing_max_m = 0.002;
  /// The smoothed points the spline passes through are at least this far apart (the ends and
  /// corners always kept; 0: all): an interpolating spline turns what wobble is left between
  /// close points into curvature (0.1 mm over 3 mm is ~90 1/m).
  double knot_spacing_m = 0.02;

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
