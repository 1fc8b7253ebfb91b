// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_PLANNING__DEVIATION_CORE_HPP_
#define AIRPATH_PLANNING__DEVIATION_CORE_HPP_

#include <span>
#include <vector>

#include "airpath_planning/spline_core.hpp"

namespace airpath::planning {

/// Shortest distance from points to a planned curve given as a dense polyline (the trajectory's
/// arc-length samples, 5 mm apart by default), as the seed measured its runs: each actual point
/// counts with its distance to the nearest point of the curve, wherever along the curve that is.
///
/// Between samples the curve is taken as the chord; for a 5 mm step and the tightest radius the
/// planner allows (~0.1 m) the chord is within L^2 kappa / 8 = 0.03 mm of the arc.
/// Queries use a uniform grid of the segments, so a run of m points against n samples costs
/// O(m + n) for paths that do not fold onto themselves densely.
class PolylineDistance {
 public:
  /// Throws std::invalid_argument for fewer than one point or non-finite coordinates.
  explicit PolylineDistance(std::span<const Vec2> curve);

  /// Distance from 'p' to the nearest point of the polyline, m.
  double distance(Vec2 p) const;

  /// Length of the polyline, m.
  double length_m() const noexcept { return length_m_; }

 private:
  double segment_distance(size_t i, Vec2 p) const;

  std::vector<Vec2> curve_;
  double length_m_ = 0.0;
  // Grid over the bounding box; cell -> segment indices touching it (segment i: curve_[i..i+1]).
  double cell_m_ = 1.0;
  Vec2 origin_{};
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<uint32_t>> cells_;
};

/// Summary of the distances of 'actual' to 'curve'.
struct Deviation {
  double rms_m = 0.0;
  double max_m = 0.0;
  double mean_m = 0.0;
  size_t samples = 0;
  size_t max_index = 0;  ///< index of the point with the largest distance
};

/// RMS, maximum and mean distance of every point of 'actual' to 'curve'.
/// Throws std::invalid_argument if 'actual' is empty (see PolylineDistance for 'curve').
Deviation deviation(std::span<const Vec2> curve, std::span<const Vec2> actual);

/// Length of the polyline through 'points', m (0 for fewer than two).
double polyline_length(std::span<const Vec2> points);

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__DEVIATION_CORE_HPP_
