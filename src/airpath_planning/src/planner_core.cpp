// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_planning/planner_core.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "airpath_planning/deviation_core.hpp"

namespace airpath::planning {
namespace {

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

}  // namespace

void PlannerSettings::validate() const {
  if (!(std::isfinite(min_point_spacing_px) && min_point_spacing_px >= 0.0)) {
    throw std::invalid_argument("min_point_spacing_px must be a number >= 0");
  }
  if (!(std::isfinite(spacing_m) && spacing_m > 0.0)) {
    throw std::invalid_argument("spacing_m must be a positive number of metres");
  }
  if (arc_length_subdivisions < 1) {
    throw std::invalid_argument("arc_length_subdivisions must be at least 1");
  }
  mapping.validate();
  conditioning.validate();
  limits.validate();
}

PlannerCore::PlannerCore(PlannerSettings settings) : settings_(std::move(settings)) {
  settings_.validate();
}

std::vector<Vec2> drop_jitter(std::span<const Vec2> points, double min_spacing) {
  std::vector<Vec2> out;
  out.reserve(points.size());
  for (const Vec2 p : points) {
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y);
    if (!out.empty() && finite && norm(p - out.back()) < min_spacing) {
      continue;
    }
    out.push_back(p);
  }
  return out;
}

Plan PlannerCore::plan(std::span<const Vec2> image_px, const std::optional<Pose2>& robot) const {
  for (size_t i = 0; i < image_px.size(); ++i) {
    if (!std::isfinite(image_px[i].x) || !std::isfinite(image_px[i].y)) {
      // Checked before the mapping, whose bounding box would spread one bad value to all.
      throw SplineInputError("image point " + std::to_string(i) +
                             " is not finite; every coordinate must be a number");
    }
  }
  const std::vector<Vec2> kept = drop_jitter(image_px, settings_.min_point_spacing_px);
  if (kept.size() < 2) {
    throw SplineInputError("the stroke has " + std::to_string(kept.size()) +
                           " usable point(s); a path needs at least 2 distinct points");
  }
  Plan plan;
  plan.input_points = image_px.size();
  plan.floor_points = map_to_floor(kept, settings_.mapping, robot);
  const ConditionedStroke stroke = condition_stroke(plan.floor_points, settings_.conditioning);
  plan.hook_points = stroke.hook_points_start + stroke.hook_points_end;
  for (const std::vector<Vec2>& segment : stroke.segments) {
    const ArcLengthTable table(CubicBSpline::interpolate(segment, settings_.parametrisation),
                               settings_.arc_length_subdivisions);
    const std::vector<PathSample> path = resample_by_arc_length(table, settings_.spacing_m);
    std::vector<TrajectorySample> timed = time_parametrise(path, settings_.limits);
    if (plan.trajectory.empty()) {
      plan.trajectory = std::move(timed);
    } else {
      // A corner: at rest, turn in place from the incoming to the outgoing heading.
      const TrajectorySample corner = plan.trajectory.back();
      const double turn = wrap_angle(timed.front().yaw_rad - corner.yaw_rad);
      const double turn_s = turn_in_place_s(turn, settings_.limits);
      plan.corners.push_back({plan.trajectory.size() - 1, turn, turn_s});
      for (TrajectorySample& q : timed) {
        q.s_m += corner.s_m;
        q.t_s += corner.t_s + turn_s;
      }
      timed.front().x_m = corner.x_m;  // the same point (both splines end there), bit for bit
      timed.front().y_m = corner.y_m;
      plan.trajectory.insert(plan.trajectory.end(), timed.begin(), timed.end());
    }
    plan.length_m += table.length();
  }
  plan.duration_s = plan.trajectory.back().t_s;
  std::vector<Vec2> curve(plan.trajectory.size());
  for (size_t i = 0; i < curve.size(); ++i) {
    const TrajectorySample& q = plan.trajectory[i];
    curve[i] = {q.x_m, q.y_m};
    plan.max_abs_kappa_1_m = std::max(plan.max_abs_kappa_1_m, std::abs(q.kappa_1_m));
  }
  const Deviation fidelity = deviation(curve, stroke.drawn);
  plan.fidelity_rms_mm = 1e3 * fidelity.rms_m;
  plan.fidelity_max_mm = 1e3 * fidelity.max_m;
  return plan;
}

void RestGateSettings::validate() const {
  if (!(std::isfinite(rest_v_m_s) && rest_v_m_s >= 0.0)) {
    throw std::invalid_argument("rest_v_m_s must be a number >= 0");
  }
  if (!(std::isfinite(rest_w_rad_s) && rest_w_rad_s >= 0.0)) {
    throw std::invalid_argument("rest_w_rad_s must be a number >= 0");
  }
  if (!(std::isfinite(rest_timeout_s) && rest_timeout_s >= 0.0 && rest_timeout_s <= 60.0)) {
    throw std::invalid_argument("rest_timeout_s must be a number of seconds in [0, 60]");
  }
}

bool RestGateSettings::at_rest(double v_m_s, double w_rad_s) const noexcept {
  return std::abs(v_m_s) <= rest_v_m_s && std::abs(w_rad_s) <= rest_w_rad_s;
}

RestGate::RestGate(const RestGateSettings& settings) : settings_(settings) {
  settings_.validate();
}

std::optional<HeldStroke> RestGate::hold(HeldStroke stroke) {
  std::optional<HeldStroke> replaced = std::move(held_);
  held_ = std::move(stroke);
  return replaced;
}

std::optional<HeldStroke> RestGate::release(int64_t now_ns, double v_m_s, double w_rad_s,
                                            bool* timed_out) {
  if (!held_) {
    return std::nullopt;
  }
  const bool rest = settings_.at_rest(v_m_s, w_rad_s);
  const bool waited = static_cast<double>(now_ns - held_->since_ns) * 1e-9 >=
                      settings_.rest_timeout_s;
  if (!rest && !waited) {
    return std::nullopt;
  }
  if (timed_out != nullptr) {
    *timed_out = !rest;
  }
  std::optional<HeldStroke> out = std::move(held_);
  held_.reset();
  return out;
}

}  // namespace airpath::planning
