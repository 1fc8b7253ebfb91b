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
