// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "airpath_planning/planner_core.hpp"

using airpath::planning::Anchor;
using airpath::planning::MappingError;
using airpath::planning::Plan;
using airpath::planning::PlannerCore;
using airpath::planning::PlannerSettings;
using airpath::planning::Pose2;
using airpath::planning::SplineInputError;
using airpath::planning::Vec2;

namespace {

constexpr double kPi = std::numbers::pi;

// A stroke drawn straight up the image (y decreasing), 300 px, one point per 3 px.
std::vector<Vec2> upward_stroke() {
  std::vector<Vec2> px;
  for (int i = 0; i <= 100; ++i) {
    px.push_back({320.0, 400.0 - 3.0 * i});
  }
  return px;
}

// 1 px = 1 mm on the floor, as drawn (no mirror), the first point at the origin of `map`.
PlannerSettings millimetre_settings() {
  PlannerSettings s;
  s.mapping.scaling = airpath::planning::Scaling::kFixed;
  s.mapping.scale_m_per_px = 0.001;
  s.mapping.mirror = false;
  s.mapping.anchor = Anchor::kFixed;
  return s;
}

// Image points every 2 px along the polyline 'corners' (px) with a sideways tremor of
// 'tremor_px' (two incommensurate sines, wavelengths 7 and 11 px).
std::vector<Vec2> trembling(const std::vector<Vec2>& corners, double tremor_px) {
  std::vector<Vec2> out;
  double s = 0.0;
  for (size_t k = 0; k + 1 < corners.size(); ++k) {
    const Vec2 d = corners[k + 1] - corners[k];
    const double len = std::hypot(d.x, d.y);
    const int steps = static_cast<int>(std::round(len / 2.0));
    for (int i = k == 0 ? 0 : 1; i <= steps; ++i) {
      s += i == 0 ? 0.0 : len / steps;
      const double w = tremor_px * (0.6 * std::sin(2 * kPi * s / 7) +
                                    0.4 * std::sin(2 * kPi * s / 11 + 1.0));
      out.push_back(corners[k] + (static_cast<double>(i) / steps) * d +
                    (w / len) * Vec2{-d.y, d.x});
    }
  }
  return out;
}

// A smooth S, 300 px tall, a point every ~2 px.
std::vector<Vec2> s_stroke() {
  std::vector<Vec2> px;
  for (int i = 0; i <= 200; ++i) {
    const double f = i / 200.0;
    px.push_back({320 + 60 * std::sin(2 * kPi * f), 400 - 300 * f});
  }
  return px;
}

// Every sample within the limits, time increasing but for the turns in place, at rest at the
// ends and at every corner; the sample after a corner at the same place and arc length.
void expect_drivable(const Plan& p, const airpath::planning::TrajectoryLimits& l) {
  ASSERT_GE(p.trajectory.size(), 2u);
  EXPECT_EQ(p.trajectory.front().v_m_s, 0.0);
  EXPECT_EQ(p.trajectory.back().v_m_s, 0.0);
  for (size_t i = 0; i < p.trajectory.size(); ++i) {
    const auto& q = p.trajectory[i];
    const double w = q.v_m_s * std::abs(q.kappa_1_m);
    ASSERT_TRUE(std::isfinite(q.t_s) && std::isfinite(q.v_m_s)) << i;
    ASSERT_LE(q.v_m_s + 0.5 * l.wheel_base_m * w, l.wheel_max_m_s * (1 + 1e-9)) << i;
    ASSERT_LE(w, l.curvature_margin * l.w_max_rad_s * (1 + 1e-9)) << i;
    ASSERT_LE(q.v_m_s * w, l.a_lat_max_m_s2 * (1 + 1e-9)) << i;
    if (i + 1 < p.trajectory.size()) {
      ASSERT_GE(p.trajectory[i + 1].t_s, q.t_s) << i;
      ASSERT_GE(p.trajectory[i + 1].s_m, q.s_m) << i;
      ASSERT_GE(q.a_m_s2, -l.a_decel_m_s2 * (1 + 1e-9)) << i;
      ASSERT_LE(q.a_m_s2, l.a_accel_m_s2 * (1 + 1e-9)) << i;
    }
  }
  for (const auto& c : p.corners) {
    ASSERT_LT(c.index + 1, p.trajectory.size());
    const auto& at = p.trajectory[c.index];
    const auto& next = p.trajectory[c.index + 1];
    EXPECT_EQ(at.v_m_s, 0.0);
    EXPECT_EQ(next.v_m_s, 0.0);
    EXPECT_EQ(at.x_m, next.x_m);
    EXPECT_EQ(at.y_m, next.y_m);
    EXPECT_EQ(at.s_m, next.s_m);
    EXPECT_NEAR(next.t_s - at.t_s, c.turn_s, 1e-12);
    EXPECT_NEAR(c.turn_s, airpath::planning::turn_in_place_s(c.turn_rad, l), 1e-12);
    EXPECT_NEAR(std::remainder(next.yaw_rad - at.yaw_rad - c.turn_rad, 2 * kPi), 0.0, 1e-9);
  }
}

template <class E>
std::string error_of(const PlannerCore& core, const std::vector<Vec2>& px,
                     const std::optional<Pose2>& pose) {
  try {
    (void)core.plan(px, pose);
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

// Fit to 1 m, anchored at the robot: a straight stroke up the image becomes 1 m straight
// ahead of the robot, starting where it stands, at rest at both ends.
TEST(PlannerCore, plans_an_upward_stroke_as_a_straight_drive_ahead_of_the_robot) {
  const PlannerCore core{PlannerSettings{}};
  const Pose2 robot{0.5, -0.25, kPi / 4};
  const Plan p = core.plan(upward_stroke(), robot);
  EXPECT_EQ(p.input_points, 101u);
  EXPECT_EQ(p.floor_points.size(), 101u);
  EXPECT_NEAR(p.length_m, 1.0, 1e-9);
  ASSERT_GE(p.trajectory.size(), 200u);  // 1 m at <= 5 mm
  EXPECT_NEAR(p.trajectory.front().x_m, 0.5, 1e-12);
  EXPECT_NEAR(p.trajectory.front().y_m, -0.25, 1e-12);
  EXPECT_NEAR(p.trajectory.back().x_m, 0.5 + std::cos(kPi / 4), 1e-9);
  EXPECT_NEAR(p.trajectory.back().y_m, -0.25 + std::sin(kPi / 4), 1e-9);
  for (const auto& q : p.trajectory) {
    EXPECT_NEAR(q.yaw_rad, kPi / 4, 1e-9);
  }
  EXPECT_EQ(p.trajectory.back().v_m_s, 0.0);
  EXPECT_DOUBLE_EQ(p.duration_s, p.trajectory.back().t_s);
  EXPECT_LT(p.max_abs_kappa_1_m, 1e-6);
}

TEST(PlannerCore, drops_jitter_below_min_point_spacing) {
  std::vector<Vec2> px = upward_stroke();
  // A hand held still at the end: 20 samples within half a pixel.
  for (int i = 1; i <= 20; ++i) {
    px.push_back({320.0 + 0.02 * i, 100.0 - 0.01 * i});
  }
  PlannerSettings s;
  s.mapping.anchor = Anchor::kFixed;
  const Plan p = PlannerCore(s).plan(px, std::nullopt);
  EXPECT_EQ(p.input_points, 121u);
  EXPECT_EQ(p.floor_points.size(), 101u);
  s.min_point_spacing_px = 0.0;  // keep all but exact repeats
  EXPECT_EQ(PlannerCore(s).plan(px, std::nullopt).floor_points.size(), 121u);
}

TEST(PlannerCore, drop_jitter_keeps_the_first_point_and_non_finite_ones) {
  const std::vector<Vec2> px{{0, 0}, {0.5, 0}, {2, 0}, {NAN, 0}};
  const auto kept = airpath::planning::drop_jitter(px, 1.0);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0], (Vec2{0, 0}));
  EXPECT_EQ(kept[1], (Vec2{2, 0}));
  EXPECT_TRUE(std::isnan(kept[2].x));  // kept, so that the spline names it
}

TEST(PlannerCore, reports_degenerate_strokes_clearly) {
  PlannerSettings s;
  s.mapping.anchor = Anchor::kFixed;
  const PlannerCore core(s);
  EXPECT_NE(error_of<SplineInputError>(core, {{1, 1}}, std::nullopt).find("1 usable point"),
            std::string::npos);
  EXPECT_NE(error_of<SplineInputError>(core, {}, std::nullopt).find("0 usable point"),
            std::string::npos);
  // All within the 1 px jitter radius.
  EXPECT_NE(error_of<SplineInputError>(core, {{1, 1}, {1.2, 1}, {1.1, 1.3}}, std::nullopt)
              .find("at least 2 distinct points"),
            std::string::npos);
  const std::string nan_error =
    error_of<SplineInputError>(core, {{0, 0}, {10, 0}, {20, 0}, {30, INFINITY}}, std::nullopt);
  EXPECT_NE(nan_error.find("image point 3 is not finite"), std::string::npos) << nan_error;
}

TEST(PlannerCore, robot_anchor_without_a_pose_is_an_error) {
  const PlannerCore core{PlannerSettings{}};
  EXPECT_NE(error_of<MappingError>(core, upward_stroke(), std::nullopt).find("no robot pose"),
            std::string::npos);
}

TEST(PlannerCore, rejects_bad_settings) {
  PlannerSettings s;
  s.spacing_m = -1.0;
  EXPECT_THROW(PlannerCore{s}, std::invalid_argument);
  s = PlannerSettings{};
  s.limits.w_max_rad_s = 0.0;
  EXPECT_THROW(PlannerCore{s}, std::invalid_argument);
  s = PlannerSettings{};
  s.mapping.fit_size_m = -2.0;
  EXPECT_THROW(PlannerCore{s}, std::invalid_argument);
  s = PlannerSettings{};
  s.arc_length_subdivisions = 0;
  EXPECT_THROW(PlannerCore{s}, std::invalid_argument);
}

TEST(RestGate, holds_a_stroke_while_the_robot_moves_and_releases_it_at_rest_or_after_the_timeout) {
  using airpath::planning::HeldStroke;
  using airpath::planning::RestGate;
  using airpath::planning::RestGateSettings;
  const RestGateSettings defaults;
  EXPECT_TRUE(defaults.at_rest(0.0, 0.0));
  EXPECT_TRUE(defaults.at_rest(-0.005, 0.02));
  EXPECT_FALSE(defaults.at_rest(0.006, 0.0));
  EXPECT_FALSE(defaults.at_rest(0.0, -0.021));
  RestGate gate(defaults);
  bool timed_out = true;
  EXPECT_FALSE(gate.release(0, 0.0, 0.0, &timed_out));  // nothing held
  EXPECT_FALSE(gate.hold(HeldStroke{4, upward_stroke(), 1'000'000'000}));
  EXPECT_TRUE(gate.holding());
  EXPECT_FALSE(gate.release(1'500'000'000, 0.2, 0.0, &timed_out));  // still braking
  // A newer stroke replaces the held one (returned, to be logged as dropped).
  const auto replaced = gate.hold(HeldStroke{5, upward_stroke(), 1'600'000'000});
  ASSERT_TRUE(replaced);
  EXPECT_EQ(replaced->stroke_id, 4u);
  const auto at_rest = gate.release(2'000'000'000, 0.001, 0.003, &timed_out);
  ASSERT_TRUE(at_rest);
  EXPECT_EQ(at_rest->stroke_id, 5u);
  EXPECT_EQ(at_rest->points_px.size(), 101u);
  EXPECT_FALSE(timed_out);
  EXPECT_FALSE(gate.holding());
  // Still moving after rest_timeout_s (3 s): released anyway, timed out.
  (void)gate.hold(HeldStroke{6, upward_stroke(), 10'000'000'000});
  EXPECT_FALSE(gate.release(12'999'000'000, 0.3, 1.0, &timed_out));
  const auto late = gate.release(13'000'000'000, 0.3, 1.0, &timed_out);
  ASSERT_TRUE(late);
  EXPECT_EQ(late->stroke_id, 6u);
  EXPECT_TRUE(timed_out);
  EXPECT_FALSE(gate.drop());
  RestGateSettings bad;
  bad.rest_timeout_s = -1.0;
  EXPECT_THROW(RestGate{bad}, std::invalid_argument);
}

// Issue 22: an L (two 200 mm legs at 90 deg) drawn with 1 mm of tremor is one corner, at the
// drawn corner: the robot stops there, turns 90 deg right in place and goes on.
TEST(PlannerCore, an_L_with_tremor_stops_at_its_one_corner_and_turns_in_place) {
  const PlannerSettings s = millimetre_settings();
  const std::vector<Vec2> px = trembling({{300, 400}, {300, 200}, {500, 200}}, 1.0);
  const Plan p = PlannerCore(s).plan(px, std::nullopt);
  ASSERT_EQ(p.corners.size(), 1u);
  expect_drivable(p, s.limits);
  // Image up is +x of map, image right is -y: the corner is at (0.2, -0.0) m, a right turn.
  const auto& corner = p.trajectory[p.corners[0].index];
  EXPECT_NEAR(corner.x_m, 0.2, 0.003);
  EXPECT_NEAR(corner.y_m, 0.0, 0.003);
  EXPECT_NEAR(p.corners[0].turn_rad, -kPi / 2, 0.15);
  EXPECT_NEAR(corner.s_m, 0.2, 0.01);
  EXPECT_NEAR(p.length_m, 0.4, 0.02);
  EXPECT_LT(p.fidelity_rms_mm, 1.0);
  EXPECT_LT(p.fidelity_max_mm, 3.0);
  EXPECT_EQ(p.hook_points, 0u);
}

TEST(PlannerCore, a_hook_at_the_start_is_removed_and_counted) {
  const PlannerSettings s = millimetre_settings();
  // The finger moved 12 px down the image before drawing the L upwards.
  const std::vector<Vec2> px = trembling({{302, 388}, {300, 400}, {300, 200}, {500, 200}}, 0.5);
  const Plan p = PlannerCore(s).plan(px, std::nullopt);
  EXPECT_GE(p.hook_points, 5u);
  ASSERT_EQ(p.corners.size(), 1u);
  expect_drivable(p, s.limits);
  // The path starts where the hook turned, 12 mm behind the first drawn point (map -x).
  EXPECT_NEAR(p.trajectory.front().x_m, -0.012, 0.003);
  EXPECT_NEAR(p.trajectory.front().yaw_rad, 0.0, 0.2);
  EXPECT_LT(p.fidelity_max_mm, 3.0);  // the hook's points are not counted
}

// A smooth S has no corner, and conditioning barely touches it: the same samples within a
// tenth of a millimetre of the plan without conditioning, with a smoothing over +-1.5 cm and
// knots 8 mm apart (the defaults, +-10 cm and 2 cm for the camera's sparse points at speed,
// move a curve this tight, 60 mm sideways over 150 mm, by up to smoothing_max_m).
TEST(PlannerCore, a_smooth_S_has_no_corner_and_the_same_trajectory_as_without_conditioning) {
  PlannerSettings s = millimetre_settings();
  s.conditioning.smoothing_window_m = 0.015;
  s.conditioning.knot_spacing_m = 0.008;
  const Plan on = PlannerCore(s).plan(s_stroke(), std::nullopt);
  s.conditioning.enabled = false;
  const Plan off = PlannerCore(s).plan(s_stroke(), std::nullopt);
  EXPECT_TRUE(on.corners.empty());
  ASSERT_EQ(on.trajectory.size(), off.trajectory.size());
  double moved = 0.0;
  for (size_t i = 0; i < on.trajectory.size(); ++i) {
    moved = std::max(moved, std::hypot(on.trajectory[i].x_m - off.trajectory[i].x_m,
                                       on.trajectory[i].y_m - off.trajectory[i].y_m));
  }
  EXPECT_LT(moved, 1e-4);
  EXPECT_NEAR(on.duration_s, off.duration_s, 0.03 * off.duration_s);  // dkappa/ds: a 3rd derivative
  EXPECT_LT(on.fidelity_max_mm, 0.1);
  expect_drivable(on, s.limits);
}

// Tremor: without conditioning the spline follows every wobble (hundreds of 1/m); with it the
// curvature drops by a large factor while the plan stays within 2 mm RMS of the drawn points.
TEST(PlannerCore, tremor_is_smoothed_without_losing_fidelity) {
  PlannerSettings s = millimetre_settings();
  std::vector<Vec2> px;
  for (int i = 0; i <= 150; ++i) {  // a half circle of radius 150 px, a point every ~3 px
    const double a = kPi * i / 150;
    const double r = 150 + 0.8 * std::sin(i * 2.1) + 0.5 * std::sin(i * 3.3);
    px.push_back({300 + r * std::cos(a), 400 - r * std::sin(a)});
  }
  const Plan on = PlannerCore(s).plan(px, std::nullopt);
  s.conditioning.enabled = false;
  const Plan off = PlannerCore(s).plan(px, std::nullopt);
  EXPECT_TRUE(on.corners.empty());
  EXPECT_GT(off.max_abs_kappa_1_m, 5 * on.max_abs_kappa_1_m)
    << off.max_abs_kappa_1_m << " -> " << on.max_abs_kappa_1_m;
  EXPECT_LE(on.fidelity_rms_mm, 2.0);
  EXPECT_LT(on.duration_s, off.duration_s);
  expect_drivable(on, s.limits);
}

// Bad input is planned within the limits or refused with one line, never a hang.
TEST(PlannerCore, bad_strokes_are_planned_within_the_limits_or_refused_clearly) {
  const PlannerSettings s = millimetre_settings();
  const PlannerCore core(s);
  // All corners: a zigzag with 10 px teeth.
  std::vector<Vec2> zig;
  for (int i = 0; i <= 60; ++i) {
    zig.push_back({300.0 + 5 * i, i % 2 == 0 ? 300.0 : 310.0});
  }
  expect_drivable(core.plan(zig, std::nullopt), s.limits);
  // A scribble doubling back on itself ten times along 100 px.
  std::vector<Vec2> corners;
  for (int i = 0; i <= 10; ++i) {
    corners.push_back({i % 2 == 0 ? 300.0 : 400.0, 300.0 + 0.5 * i});
  }
  const Plan back = core.plan(trembling(corners, 0.5), std::nullopt);
  EXPECT_EQ(back.corners.size(), 9u);
  expect_drivable(back, s.limits);
  // One point repeated.
  EXPECT_NE(error_of<SplineInputError>(core, std::vector<Vec2>(100, Vec2{5, 5}), std::nullopt)
              .find("1 usable point"),
            std::string::npos);
  PlannerSettings keep_all = s;
  keep_all.min_point_spacing_px = 0.0;
  EXPECT_NE(error_of<SplineInputError>(PlannerCore(keep_all), std::vector<Vec2>(100, Vec2{5, 5}),
                                       std::nullopt)
              .find("at least 2"),
            std::string::npos);
  // Far longer than any floor: a spiral of 40 turns, radius 5 to 85 cm: 113 m, 40000 points.
  std::vector<Vec2> spiral;
  for (int i = 0; i <= 40000; ++i) {
    const double a = 2 * kPi * 40 * i / 40000.0;
    const double r = 50 + 0.02 * i;
    spiral.push_back({r * std::cos(a), r * std::sin(a)});
  }
  const Plan big = core.plan(spiral, std::nullopt);
  EXPECT_GT(big.length_m, 50.0);
  expect_drivable(big, s.limits);
}
