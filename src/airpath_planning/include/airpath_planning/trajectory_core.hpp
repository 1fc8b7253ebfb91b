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
  /// Each wheel's speed |v| + (b/2)|w| (kobuki.md §4: 0.70 m/s; the simulator saturates each
  /// wheel there).
  double wheel_max_m_s = 0.7;
  double wheel_base_m = 0.230;  ///< b, kobuki.md §4 ("bias")
  /// Angular acceleration |dw/dt| (kobuki_core AccelerationLimiter: +3.5 / -4.2 rad/s^2; the
  /// smaller). The profile uses curvature_margin of it, half for v^2 dkappa/ds and half for
  /// a kappa, and so does a turn in place.
  double alpha_max_rad_s2 = 3.5;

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
  /// Bounds of |kappa| (1/m) and |dkappa/ds| (1/m^2) over the step to the next sample, from a
  /// dense re-evaluation of the spline (0 at the last sample); 0 elsewhere: |kappa_1_m| only.
  double kappa_bound_1_m = 0.0;
  double dkappa_bound_1_m2 = 0.0;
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

/// A planned stop with a turn in place (the fields of airpath::msg::TrajectoryCorner): sample
/// 'index' of the trajectory is the corner (v = 0, yaw the incoming heading) and sample
/// 'index' + 1 the same place and arc length with the outgoing heading, 'turn_s' later.
struct TrajectoryCorner {
  size_t index = 0;
  double turn_rad = 0.0;  ///< heading change turned in place, counter-clockwise positive
  double turn_s = 0.0;    ///< planned time of the turn
};

/// Samples 'table' at equal arc-length steps no longer than 'spacing_m' (the length divided
/// into at least two steps), first and last sample exactly at the ends. Each step is
/// re-evaluated at kBoundSubsteps parameters for the curvature bounds of PathSample.
/// Throws std::invalid_argument if 'spacing_m' is not positive.
std::vector<PathSample> resample_by_arc_length(const ArcLengthTable& table, double spacing_m);

/// Sub-steps per sample step of the curvature bounds.
inline constexpr int kBoundSubsteps = 8;

/// v_lim(kappa) = min(v_max, margin w_max / |kappa|, sqrt(a_lat / |kappa|)).
double speed_limit(double kappa_1_m, const TrajectoryLimits& limits);

/// speed_limit() and the robot's other limits at curvature 'kappa_1_m' changing at
/// 'dkappa_1_m2' per metre: the wheels, v (1 + b |kappa| / 2) <= wheel_max, and the angular
/// acceleration v^2 |dkappa/ds| <= margin alpha_max / 2.
double profile_speed_limit(double kappa_1_m, double dkappa_1_m2, const TrajectoryLimits& limits);

/// The time to turn 'turn_rad' in place from rest to rest at margin w_max (and the wheels'
/// limit) and margin alpha_max: a triangular or trapezoidal yaw-rate profile.
double turn_in_place_s(double turn_rad, const TrajectoryLimits& limits);

/// Speed profile over 'path': profile_speed_limit() at every sample with the larger bounds of
/// its two steps (v^2 is linear in s on a step, so the limits hold between samples too), then
/// a forward pass (v_i^2 <= v_{i-1}^2 + 2 a ds) from rest and a backward pass (deceleration)
/// to rest at the end, where a step's a_accel and a_decel are capped at margin alpha_max /
/// (2 kappa_bound) (the a kappa share of dw/dt); time stamps from constant acceleration on
/// each segment, dt = 2 ds / (v_i + v_{i+1}) (a two-sample path is timed as one
/// accelerate-then-brake move).
/// Needs at least two samples; throws std::invalid_argument otherwise.
std::vector<TrajectorySample> time_parametrise(std::span<const PathSample> path,
                                               const TrajectoryLimits& limits);

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__TRAJECTORY_CORE_HPP_
