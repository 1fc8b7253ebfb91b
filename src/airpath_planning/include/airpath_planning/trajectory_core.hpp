// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_PLANNING__TRAJECTORY_CORE_HPP_
#define AIRPATH_PLANNING__TRAJECTORY_CORE_HPP_

#include <numbers>
#include <span>
#include <vector>

#include "airpath_planning/arc_length_core.hpp"

namespace airpath::planning {

/// Motion limits of the speed profile; the defaults are the Kobuki's
/// (../shared/reference/kobuki.md §4 unless noted).
struct TrajectoryLimits {
  double v_max_m_s = 0.7;                  ///< spec maximum translational speed
  double w_max_rad_s = std::numbers::pi;   ///< spec maximum rotational speed, 180 deg/s
  /// Lateral acceleration v^2 |kappa|; no Kobuki figure exists, 0.5 m/s^2 is the value of the
  /// simulated comparison in ../shared/reference/control_spline_vision.md §1.7.
  double a_lat_max_m_s2 = 0.5;
  double a_accel_m_s2 = 0.5;  ///< kobuki_core AccelerationLimiter, +0.5 m/s^2
  double a_decel_m_s2 = 0.6;  ///< kobuki_core AccelerationLimiter, -0.6 m/s^2
  /// Share of w_max the path's curvature may use (v <= margin w_max / |kappa|), leaving the
  /// follower room to correct (control_spline_vision.md §1, c = 0.6-0.8).
  double curvature_margin = 0.8;

  /// Throws std::invalid_argument naming the first non-positive or non-finite limit, or a
  /// margin outside (0, 1].
  void validate() const;
};

/// One arc-length sample of a floor path.
struct PathSample {
  double s_m = 0.0;        ///< arc length from the start
  double u = 0.0;          ///< spline parameter
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;    ///< tangent direction, atan2 in (-pi, pi]
  double kappa_1_m = 0.0;  ///< signed curvature, left turn positive
};

/// One sample of a timed trajectory (the fields of airpath::msg::TrajectoryPoint).
struct TrajectorySample {
  double s_m = 0.0;
  double t_s = 0.0;        ///< time from the start
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double kappa_1_m = 0.0;
  double v_m_s = 0.0;
  double a_m_s2 = 0.0;     ///< over the segment that starts here; 0 at the last sample
};

/// Samples 'table' at equal arc-length steps no longer than 'spacing_m' (the length divided
/// into at least two steps), first and last sample exactly at the ends.
/// Throws std::invalid_argument if 'spacing_m' is not positive.
std::vector<PathSample> resample_by_arc_length(const ArcLengthTable& table, double spacing_m);

/// v_lim(kappa) = min(v_max, margin w_max / |kappa|, sqrt(a_lat / |kappa|)).
double speed_limit(double kappa_1_m, const TrajectoryLimits& limits);

/// Speed profile over 'path': the curvature limit at every sample, then a forward pass
/// (v_i^2 <= v_{i-1}^2 + 2 a_accel ds) from rest and a backward pass (deceleration) to rest at
/// the end; time stamps from constant acceleration on each segment, dt = 2 ds / (v_i + v_{i+1})
/// (a two-sample path is timed as one accelerate-then-brake move).
/// Needs at least two samples; throws std::invalid_argument otherwise.
std::vector<TrajectorySample> time_parametrise(std::span<const PathSample> path,
                                               const TrajectoryLimits& limits);

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__TRAJECTORY_CORE_HPP_
