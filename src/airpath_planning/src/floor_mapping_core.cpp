// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_planning/floor_mapping_core.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace airpath::planning {

std::string_view to_string(Scaling s) { return s == Scaling::kFit ? "fit" : "fixed"; }
std::string_view to_string(Anchor a) { return a == Anchor::kRobot ? "robot" : "fixed"; }

Scaling parse_scaling(std::string_view text) {
  if (text == "fit") {
    return Scaling::kFit;
  }
  if (text == "fixed") {
    return Scaling::kFixed;
  }
  throw std::invalid_argument("unknown scaling '" + std::string(text) +
                              "' (expected fit or fixed)");
}

Anchor parse_anchor(std::string_view text) {
  if (text == "robot") {
    return Anchor::kRobot;
  }
  if (text == "fixed") {
    return Anchor::kFixed;
  }
  throw std::invalid_argument("unknown anchor '" + std::string(text) +
                              "' (expected robot or fixed)");
}

void FloorMapping::validate() const {
  if (!(std::isfinite(fit_size_m) && fit_size_m > 0.0)) {
    throw std::invalid_argument("fit_size_m must be a positive number of metres");
  }
  if (!(std::isfinite(scale_m_per_px) && scale_m_per_px > 0.0)) {
    throw std::invalid_argument("scale_m_per_px must be a positive number of metres per pixel");
  }
  if (!std::isfinite(fixed_pose.x_m) || !std::isfinite(fixed_pose.y_m) ||
      !std::isfinite(fixed_pose.yaw_rad)) {
    throw std::invalid_argument("the fixed placement (x_m, y_m, yaw_rad) must be finite");
  }
}

double scale_m_per_px(std::span<const Vec2> image_px, const FloorMapping& mapping) {
  if (mapping.scaling == Scaling::kFixed) {
    return mapping.scale_m_per_px;
  }
  if (image_px.empty()) {
    throw MappingError("cannot fit an empty drawing to " + std::to_string(mapping.fit_size_m) +
                       " m");
  }
  const auto [xmin, xmax] = std::minmax_element(image_px.begin(), image_px.end(),
                                                [](Vec2 a, Vec2 b) { return a.x < b.x; });
  const auto [ymin, ymax] = std::minmax_element(image_px.begin(), image_px.end(),
                                                [](Vec2 a, Vec2 b) { return a.y < b.y; });
  const double side_px = std::max(xmax->x - xmin->x, ymax->y - ymin->y);
  if (!(side_px > 0.0)) {
    throw MappingError("the drawing has zero size; nothing to fit to " +
                       std::to_string(mapping.fit_size_m) + " m");
  }
  return mapping.fit_size_m / side_px;
}

std::vector<Vec2> map_to_floor(std::span<const Vec2> image_px, const FloorMapping& mapping,
                               const std::optional<Pose2>& robot) {
  if (mapping.anchor == Anchor::kRobot && !robot) {
    throw MappingError("no robot pose to anchor the drawing to (anchor 'robot'); "
                       "wait for robot/pose or configure anchor 'fixed'");
  }
  std::vector<Vec2> out;
  if (image_px.empty()) {
    return out;
  }
  const double scale = scale_m_per_px(image_px, mapping);
  const Pose2 anchor = mapping.anchor == Anchor::kRobot ? *robot : mapping.fixed_pose;
  const double c = std::cos(anchor.yaw_rad);
  const double s = std::sin(anchor.yaw_rad);
  const Vec2 origin = image_px.front();
  out.reserve(image_px.size());
  for (const Vec2 p : image_px) {
    // Drawing frame: right and up as the user sees the drawing, m.
    const double right = (mapping.mirror ? origin.x - p.x : p.x - origin.x) * scale;
    const double up = (origin.y - p.y) * scale;
    // Anchor frame (forward, left) = (up, -right); then rotate by the heading into `map`.
    const double forward = up;
    const double left = -right;
    out.push_back({anchor.x_m + c * forward - s * left, anchor.y_m + s * forward + c * left});
  }
  return out;
}

}  // namespace airpath::planning
