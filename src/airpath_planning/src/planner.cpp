// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_planning/planner.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace airpath::planning {

PlannerSettings Planner::Config::settings() const {
  try {
    PlannerSettings s;
    s.parametrisation = parse_parametrisation(parametrisation);
    s.min_point_spacing_px = min_point_spacing_px;
    s.mapping.scaling = parse_scaling(scaling);
    s.mapping.fit_size_m = fit_size_m;
    s.mapping.scale_m_per_px = scale_m_per_px;
    s.mapping.mirror = mirror;
    s.mapping.anchor = parse_anchor(anchor);
    s.mapping.fixed_pose = {fixed_x_m, fixed_y_m, fixed_yaw_rad};
    s.spacing_m = spacing_m;
    s.arc_length_subdivisions = arc_length_subdivisions;
    s.limits = {v_max_m_s, w_max_rad_s, a_lat_max_m_s2, a_accel_m_s2, a_decel_m_s2,
                curvature_margin};
    s.validate();
    return s;
  } catch (const std::invalid_argument& e) {
    throw core::ConfigError(e.what());
  }
}

void Planner::Config::validate() const {
  (void)settings();
  AIRPATH_CONFIG_CHECK(std::isfinite(pose_max_age_s) && pose_max_age_s > 0.0,
                       "pose_max_age_s must be a positive number of seconds");
  AIRPATH_CONFIG_CHECK(robot_id >= -1 && robot_id <= std::numeric_limits<uint32_t>::max(),
                       "robot_id must be -1 (any) or a Pose2D robot_id (0..4294967295)");
}

void Planner::configure(core::Context& ctx) {
  ctx_ = &ctx;
  config_ = ctx.params<Config>();
  core_.emplace(config_.settings());
  if (core_->settings().mapping.anchor == Anchor::kRobot) {
    pose_reader_ = ctx.create_reader<msg::Pose2D>("robot/pose", "pose");
  }
  trajectory_writer_ = ctx.create_writer<msg::Trajectory>("plan/trajectory", "latched");
  path_writer_ = ctx.create_writer<msg::Path>("plan/path", "latched");
  stroke_reader_ = ctx.create_reader<msg::Gesture>(
    "gesture/stroke", "latched",
    [this](const msg::Gesture& m, const dds_sample_info_t&) { on_stroke(m); });
}

void Planner::cleanup() {
  stroke_reader_.reset();
  pose_reader_.reset();
  path_writer_.reset();
  trajectory_writer_.reset();
  core_.reset();
}

std::optional<Planner::AnchorPose> Planner::robot_pose(uint32_t stroke_id) {
  std::optional<AnchorPose> newest;
  int64_t newest_ns = std::numeric_limits<int64_t>::min();
  // read(), not take(): keep-last-1 per robot, so the latest pose stays for the next stroke.
  pose_reader_->read([&](const msg::Pose2D& p, const dds_sample_info_t&) {
    if (config_.robot_id >= 0 && p.robot_id != static_cast<uint32_t>(config_.robot_id)) {
      return;
    }
    if (p.header.stamp_ns > newest_ns) {
      newest_ns = p.header.stamp_ns;
      newest = AnchorPose{{p.x_m, p.y_m, p.yaw_rad},
                          p.header.frame_id != nullptr ? p.header.frame_id : ""};
    }
  });
  if (!newest) {
    ctx_->log().error("stroke {} not planned: no robot pose on '{}' yet (anchor 'robot'); start "
                      "pose fusion or set anchor: fixed", stroke_id, pose_reader_->topic_name());
    return std::nullopt;
  }
  const double age_s = static_cast<double>(ctx_->clock().now_ns() - newest_ns) * 1e-9;
  if (age_s > config_.pose_max_age_s) {
    ctx_->log().error("stroke {} not planned: the newest robot pose on '{}' is {:.2f} s old "
                      "(pose_max_age_s {}); is pose fusion running?", stroke_id,
                      pose_reader_->topic_name(), age_s, config_.pose_max_age_s);
    return std::nullopt;
  }
  return newest;
}

void Planner::on_stroke(const msg::Gesture& stroke) {
  std::optional<AnchorPose> anchor;
  if (pose_reader_) {
    anchor = robot_pose(stroke.stroke_id);
    if (!anchor) {
      return;
    }
  }
  std::vector<Vec2> points(stroke.points._length);
  for (uint32_t i = 0; i < stroke.points._length; ++i) {
    points[i] = {stroke.points._buffer[i].x_px, stroke.points._buffer[i].y_px};
  }
  const auto started = std::chrono::steady_clock::now();
  Plan plan;
  try {
    plan = core_->plan(points, anchor ? std::optional<Pose2>(anchor->pose) : std::nullopt);
  } catch (const std::exception& e) {
    ctx_->log().error("stroke {} not planned: {}", stroke.stroke_id, e.what());
    return;
  }
  const double planning_ms =
    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  publish(stroke, plan, anchor && !anchor->frame_id.empty() ? anchor->frame_id : "map");
  ctx_->log().info("stroke {} -> trajectory {}: {} points ({} used), path {:.3f} m, {:.2f} s, "
                   "{} samples, max |kappa| {:.2f} 1/m, planned in {:.2f} ms",
                   stroke.stroke_id, trajectory_id_, plan.input_points, plan.floor_points.size(),
                   plan.length_m, plan.duration_s, plan.trajectory.size(),
                   plan.max_abs_kappa_1_m, planning_ms);
}

void Planner::publish(const msg::Gesture& stroke, const Plan& plan, const std::string& frame_id) {
  ++trajectory_id_;
  const int64_t now_ns = ctx_->clock().now_ns();
  std::vector<msg::TrajectoryPoint> points(plan.trajectory.size());
  std::vector<msg::PathPoint> path_points(plan.trajectory.size());
  for (size_t i = 0; i < plan.trajectory.size(); ++i) {
    const TrajectorySample& q = plan.trajectory[i];
    points[i] = {q.s_m, q.t_s, q.x_m, q.y_m, q.yaw_rad, q.kappa_1_m, q.v_m_s, q.a_m_s2};
    path_points[i] = {q.s_m, q.x_m, q.y_m, q.yaw_rad, q.kappa_1_m};
  }
  msg::Trajectory t{};
  t.header.stamp_ns = now_ns;
  t.header.frame_id = const_cast<char*>(frame_id.c_str());
  t.trajectory_id = trajectory_id_;
  t.stroke_id = stroke.stroke_id;
  t.length_m = plan.length_m;
  t.duration_s = plan.duration_s;
  t.points._buffer = points.data();
  t.points._length = t.points._maximum = static_cast<uint32_t>(points.size());
  t.points._release = false;
  msg::Path p{};
  p.header = t.header;
  p.path_id = trajectory_id_;
  p.points._buffer = path_points.data();
  p.points._length = p.points._maximum = static_cast<uint32_t>(path_points.size());
  p.points._release = false;
  // The path first: a plotter that sees the trajectory can then rely on its path being there.
  path_writer_->write(p);
  trajectory_writer_->write(t);
}

}  // namespace airpath::planning

AIRPATH_REGISTER_COMPONENT(airpath::planning::Planner, "airpath_planning::Planner")
