// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_PLANNING__FLOOR_MAPPING_CORE_HPP_
#define AIRPATH_PLANNING__FLOOR_MAPPING_CORE_HPP_

#include <optional>
#include <span>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "airpath_planning/spline_core.hpp"

namespace airpath::planning {

/// A planar pose in the `map` frame: position and heading (counter-clockwise from +X).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

/// How image pixels become metres.
enum class Scaling {
  kFit,    ///< the drawing's larger bounding-box side becomes fit_size_m
  kFixed,  ///< every pixel is scale_m_per_px
};

/// Where the drawing is put on the floor.
enum class Anchor {
  kRobot,  ///< first point at the robot, the drawing's "up" along the robot's heading
  kFixed,  ///< first point at fixed_pose, "up" along fixed_pose.yaw_rad
};

/// "fit" | "fixed", "robot" | "fixed"; the parsers throw std::invalid_argument listing them.
std::string_view to_string(Scaling s);
std::string_view to_string(Anchor a);
Scaling parse_scaling(std::string_view text);
Anchor parse_anchor(std::string_view text);

/// The mapping from image points (px, x right, y down) to a floor path (m, `map` frame).
struct FloorMapping {
  Scaling scaling = Scaling::kFit;
  double fit_size_m = 1.0;        ///< with kFit: the larger side of the drawing, m
  double scale_m_per_px = 0.002;  ///< with kFixed, m/px
  /// The camera faces the user, so their rightward stroke runs leftward in the image; mirroring
  /// gives the shape as the user drew it.
  bool mirror = true;
  Anchor anchor = Anchor::kRobot;
  Pose2 fixed_pose;  ///< with kFixed: where the first point goes and where "up" points

  /// Throws std::invalid_argument for a non-positive or non-finite size or scale.
  void validate() const;
};

/// Raised when the mapping cannot be applied (no robot pose to anchor to, zero-size drawing).
class MappingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The metres per pixel 'mapping' gives for 'image_px' (with kFit, from its bounding box).
/// Throws MappingError if the fit is asked for a drawing of zero size.
double scale_m_per_px(std::span<const Vec2> image_px, const FloorMapping& mapping);

/// Maps 'image_px' to the floor: relative to the first point, y flipped to point up, mirrored
/// if configured, scaled, then "up" turned onto the anchor's heading and "right" onto its
/// right-hand side (a proper rotation, so the drawn shape keeps its handedness), and moved to
/// the anchor. 'robot' is the robot's current pose in `map`, needed with Anchor::kRobot.
/// Throws MappingError (no robot pose with kRobot, zero-size drawing with kFit).
std::vector<Vec2> map_to_floor(std::span<const Vec2> image_px, const FloorMapping& mapping,
                               const std::optional<Pose2>& robot);

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__FLOOR_MAPPING_CORE_HPP_
