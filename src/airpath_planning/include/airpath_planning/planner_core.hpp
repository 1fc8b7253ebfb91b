// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_PLANNING__PLANNER_CORE_HPP_
#define AIRPATH_PLANNING__PLANNER_CORE_HPP_

#include <optional>
#include <span>
#include <vector>

#include "airpath_planning/arc_length_core.hpp"
#include "airpath_planning/floor_mapping_core.hpp"
#include "airpath_planning/spline_core.hpp"
#include "airpath_planning/trajectory_core.hpp"

namespace airpath::planning {

/// Everything that turns one drawn stroke into a trajectory.
struct PlannerSettings {
  Parametrisation parametrisation = kDefaultParametrisation;
  /// Image points closer than this to the previous kept one are dropped as jitter (px); 0
  /// keeps all but exact repeats (control_spline_vision.md §2.5 suggests 1-2 px).
  double min_point_spacing_px = 1.0;
  FloorMapping mapping;
  double spacing_m = 0.005;              ///< arc-length step of the trajectory (§2.6: 1-5 mm)
  size_t arc_length_subdivisions = 16;   ///< arc-length table steps per knot span
  TrajectoryLimits limits;

  /// Throws std::invalid_argument naming the first bad setting.
  void validate() const;
};

/// The result of planning one stroke.
struct Plan {
  std::vector<Vec2> floor_points;            ///< the kept points, m, `map` frame
  std::vector<TrajectorySample> trajectory;  ///< arc-length samples with the speed profile
  size_t input_points = 0;
  double length_m = 0.0;
  double duration_s = 0.0;
  double max_abs_kappa_1_m = 0.0;
};

/// Image stroke -> jitter filter -> floor mapping -> spline -> arc-length resampling -> speed
/// profile. Plain computation: no DDS, no clock, no logging.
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

/// Drops points closer than 'min_spacing' to the previously kept one (the first is kept);
/// non-finite points are kept so that the spline reports them.
std::vector<Vec2> drop_jitter(std::span<const Vec2> points, double min_spacing);

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__PLANNER_CORE_HPP_
