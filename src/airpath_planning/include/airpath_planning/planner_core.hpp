// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_PLANNING__PLANNER_CORE_HPP_
#define AIRPATH_PLANNING__PLANNER_CORE_HPP_

#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "airpath_planning/arc_length_core.hpp"
#include "airpath_planning/floor_mapping_core.hpp"
#include "airpath_planning/spline_core.hpp"
#include "airpath_planning/stroke_conditioning_core.hpp"
#include "airpath_planning/trajectory_core.hpp"

namespace airpath::planning {

/// Everything that turns one drawn stroke into a trajectory.
struct PlannerSettings {
  Parametrisation parametrisation = kDefaultParametrisation;
  /// Image points closer than this to the previous kept one are dropped as jitter (px); 0
  /// keeps all but exact repeats (control_spline_vision.md §2.5 suggests 1-2 px).
  double min_point_spacing_px = 1.0;
  FloorMapping mapping;
  StrokeConditioning conditioning;       ///< hooks, corners and tremor, on the floor
  double spacing_m = 0.005;              ///< arc-length step of the trajectory (§2.6: 1-5 mm)
  size_t arc_length_subdivisions = 16;   ///< arc-length table steps per knot span
  TrajectoryLimits limits;

  /// Throws std::invalid_argument naming the first bad setting.
  void validate() const;
};

/// The result of planning one stroke.
struct Plan {
  std::vector<Vec2> floor_points;  ///< the kept points, m, `map` frame (before conditioning)
  /// Arc-length samples with the speed profile, segment after segment: at a corner the
  /// segment's last sample (v = 0) is followed by the next one's first, same place and s_m.
  std::vector<TrajectorySample> trajectory;
  std::vector<TrajectoryCorner> corners;     ///< in order of index
  size_t input_points = 0;
  size_t hook_points = 0;  ///< floor points removed as hooks (both ends)
  double length_m = 0.0;
  double duration_s = 0.0;
  double max_abs_kappa_1_m = 0.0;
  /// Distances of the drawn floor points (hooks excluded) to the planned path, mm.
  double fidelity_rms_mm = 0.0;
  double fidelity_max_mm = 0.0;
};

/// Image stroke -> jitter filter -> floor mapping -> conditioning (hooks, corners, tremor) ->
/// per segment: spline -> arc-length resampling -> speed profile from rest to rest, joined by
/// turns in place. Plain computation: no DDS, no clock, no logging.
class PlannerCore {
 public:
  /// Throws std::invalid_argument if 'settings' do not validate.
  explicit PlannerCore(PlannerSettings settings);

  const PlannerSettings& settings() const noexcept { return settings_; }

  /// Plans the stroke 'image_px' (px, x right, y down) from the robot's pose 'robot' (`map`;
  /// needed only with Anchor::kRobot). Throws SplineInputError (too few distinct points,
  /// non-finite values) or MappingError (no pose to anchor to, zero-size drawing).
  Plan plan(std::span<const Vec2> image_px, const std::optional<Pose2>& robot) const;

 private:
  PlannerSettings settings_;
};

/// When a stroke anchored at the robot may be planned: the follower brakes to rest for a new
/// gesture, and a path anchored at a robot still moving starts where the robot no longer is
/// (13-17 mm measured in deploy/sim.yaml).
struct RestGateSettings {
  /// The newest robot/pose shows rest when |v_m_s| and |w_rad_s| are at most these (odometry's
  /// speeds: zero at rest but for the gyro's noise, 0.05 deg/s in SimKobukiCore).
  double rest_v_m_s = 0.005;
  double rest_w_rad_s = 0.02;
  /// The longest wait for rest; then the stroke is planned anyway (0: never wait). Braking
  /// from the Kobuki's 0.7 m/s at 0.6 m/s^2 takes 1.2 s, plus the dead time.
  double rest_timeout_s = 3.0;

  /// Throws std::invalid_argument naming the first bad setting.
  void validate() const;
  bool at_rest(double v_m_s, double w_rad_s) const noexcept;
};

/// A stroke waiting for the robot to come to rest.
struct HeldStroke {
  uint32_t stroke_id = 0;
  std::vector<Vec2> points_px;
  int64_t since_ns = 0;  ///< when it was held
};

/// Holds the newest stroke while the robot moves and releases it once a pose shows rest, or
/// once it has waited rest_timeout_s. No clock of its own: the times come from the caller.
class RestGate {
 public:
  /// Throws std::invalid_argument if 'settings' do not validate.
  explicit RestGate(const RestGateSettings& settings);

  /// Holds 'stroke' (its since_ns set by the caller); returns the stroke it replaces, if one
  /// was held (a newer gesture makes it obsolete).
  std::optional<HeldStroke> hold(HeldStroke stroke);
  /// The held stroke, to be planned now, if the robot is at rest ('v_m_s', 'w_rad_s' of the
  /// newest pose) or it has waited rest_timeout_s by 'now_ns' ('*timed_out' tells which).
  std::optional<HeldStroke> release(int64_t now_ns, double v_m_s, double w_rad_s,
                                    bool* timed_out);
  /// Drops the held stroke (returned, if there was one).
  std::optional<HeldStroke> drop() noexcept { return std::exchange(held_, std::nullopt); }
  bool holding() const noexcept { return held_.has_value(); }
  const RestGateSettings& settings() const noexcept { return settings_; }

 private:
  RestGateSettings settings_;
  std::optional<HeldStroke> held_;
};

/// Drops points closer than 'min_spacing' to the previously kept one (the first is kept);
/// non-finite points are kept so that the spline reports them.
std::vector<Vec2> drop_jitter(std::span<const Vec2> points, double min_spacing);

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__PLANNER_CORE_HPP_
