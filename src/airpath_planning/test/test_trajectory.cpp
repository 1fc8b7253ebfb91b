// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "airpath_planning/trajectory_core.hpp"

using airpath::planning::ArcLengthTable;
using airpath::planning::CubicBSpline;
using airpath::planning::PathSample;
using airpath::planning::TrajectoryLimits;
using airpath::planning::TrajectorySample;
using airpath::planning::Vec2;

namespace {

constexpr double kPi = std::numbers::pi;

ArcLengthTable table_through(const std::vector<Vec2>& d) {
  return ArcLengthTable(CubicBSpline::interpolate(d));
}

std::vector<Vec2> circle(double r, int count) {
  std::vector<Vec2> d;
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * kPi * i / (count - 1);
    d.push_back({r * std::sin(a), r - r * std::cos(a)});
  }
  return d;
}

// A tight zig-zag: corners with radii of a few cm force the curvature limits.
std::vector<Vec2> zigzag() {
  std::vector<Vec2> d;
  for (int i = 0; i < 12; ++i) {
    d.push_back({0.1 * i, i % 2 == 0 ? 0.0 : 0.08});
  }
  return d;
}

std::vector<Vec2> s_curve() {
  std::vector<Vec2> d;
  for (int i = 0; i <= 30; ++i) {
    const double x = 0.1 * i;
    d.push_back({x, 0.25 * std::sin(2.0 * kPi * x / 1.5)});
  }
  return d;
}

void expect_within_limits(const std::vector<TrajectorySample>& q, const TrajectoryLimits& l,
                          const std::string& name) {
  constexpr double kRel = 1e-9;
  ASSERT_GE(q.size(), 3u) << name;
  EXPECT_EQ(q.front().v_m_s, 0.0) << name;
  EXPECT_EQ(q.back().v_m_s, 0.0) << name;
  EXPECT_EQ(q.front().t_s, 0.0) << name;
  EXPECT_EQ(q.front().s_m, 0.0) << name;
  for (size_t i = 0; i < q.size(); ++i) {
    const double v = q[i].v_m_s;
    const double k = std::abs(q[i].kappa_1_m);
    ASSERT_GE(v, 0.0) << name << " sample " << i;
    ASSERT_LE(v, l.v_max_m_s * (1 + kRel)) << name << " sample " << i;
    ASSERT_LE(v * k, l.curvature_margin * l.w_max_rad_s * (1 + kRel)) << name << " sample " << i;
    ASSERT_LE(v * v * k, l.a_lat_max_m_s2 * (1 + kRel)) << name << " sample " << i;
    if (i + 1 < q.size()) {
      const double ds = q[i + 1].s_m - q[i].s_m;
      const double a = (q[i + 1].v_m_s * q[i + 1].v_m_s - v * v) / (2 * ds);
      ASSERT_GT(q[i + 1].t_s, q[i].t_s) << name << " sample " << i;
      ASSERT_GT(ds, 0.0) << name << " sample " << i;
      ASSERT_LE(a, l.a_accel_m_s2 * (1 + kRel)) << name << " sample " << i;
      ASSERT_GE(a, -l.a_decel_m_s2 * (1 + kRel)) << name << " sample " << i;
      ASSERT_NEAR(q[i].a_m_s2, a, 1e-12) << name << " sample " << i;
      // Constant acceleration on the segment: dt = 2 ds / (v_i + v_{i+1}).
      ASSERT_NEAR(q[i + 1].t_s - q[i].t_s, 2 * ds / (v + q[i + 1].v_m_s), 1e-12);
    }
  }
  EXPECT_EQ(q.back().a_m_s2, 0.0) << name;
}

}  // namespace

TEST(Trajectory, never_exceeds_any_limit_starts_and_ends_at_rest_with_increasing_time) {
  TrajectoryLimits slow;
  slow.v_max_m_s = 0.2;
  TrajectoryLimits tight;
  tight.w_max_rad_s = 1.0;
  tight.a_lat_max_m_s2 = 0.1;
  tight.curvature_margin = 0.6;
  for (const auto& [name, points] :
       {std::pair{"circle", circle(0.4, 40)}, std::pair{"zigzag", zigzag()},
        std::pair{"s_curve", s_curve()}}) {
    for (const TrajectoryLimits& limits : {TrajectoryLimits{}, slow, tight}) {
      const ArcLengthTable t = table_through(points);
      const auto path = airpath::planning::resample_by_arc_length(t, 0.005);
      expect_within_limits(airpath::planning::time_parametrise(path, limits), limits, name);
    }
  }
}

TEST(Trajectory, resampling_is_even_and_hits_both_ends) {
  const ArcLengthTable t = table_through(s_curve());
  const auto path = airpath::planning::resample_by_arc_length(t, 0.01);
  const double ds = t.length() / static_cast<double>(path.size() - 1);
  EXPECT_LE(ds, 0.01);
  EXPECT_GT(ds, 0.01 * (1 - 1.0 / static_cast<double>(path.size() - 2)));
  for (size_t i = 0; i < path.size(); ++i) {
    EXPECT_NEAR(path[i].s_m, ds * static_cast<double>(i), 1e-12);
    // Each sample is where the arc-length inverse says: its chord to the next is <= ds.
    if (i + 1 < path.size()) {
      const double chord = std::hypot(path[i + 1].x_m - path[i].x_m, path[i + 1].y_m - path[i].y_m);
      EXPECT_LE(chord, ds * (1 + 1e-9));
      EXPECT_GT(chord, 0.99 * ds);
    }
  }
  EXPECT_EQ(path.front().u, t.spline().start_parameter());
  EXPECT_EQ(path.back().u, t.spline().end_parameter());
  EXPECT_DOUBLE_EQ(path.back().s_m, t.length());
}

// On a straight 2 m line the profile is a trapezoid: 0.4 s to reach 0.2 m/s at 0.5 m/s^2,
// 1/3 s to stop at 0.6 m/s^2, and (2 - 0.04 - 0.0333) / 0.2 s cruising: 10.3667 s in all.
TEST(Trajectory, straight_line_gets_the_trapezoid_profile) {
  const ArcLengthTable t = table_through({{0, 0}, {1, 0}, {2, 0}});
  TrajectoryLimits l;
  l.v_max_m_s = 0.2;
  const auto q = airpath::planning::time_parametrise(
    airpath::planning::resample_by_arc_length(t, 0.001), l);
  const double expected = 0.2 / 0.5 + 0.2 / 0.6 + (2.0 - 0.04 - 0.2 * 0.2 / 1.2) / 0.2;
  EXPECT_NEAR(q.back().t_s, expected, 0.005);
  EXPECT_NEAR(q[q.size() / 2].v_m_s, 0.2, 1e-12);
  EXPECT_NEAR(q[q.size() / 2].kappa_1_m, 0.0, 1e-12);
  EXPECT_NEAR(q[q.size() / 2].yaw_rad, 0.0, 1e-12);
}

TEST(Trajectory, speed_limit_takes_the_smallest_of_the_three) {
  const TrajectoryLimits l;  // 0.7 m/s, pi rad/s, 0.5 m/s^2, margin 0.8
  EXPECT_EQ(airpath::planning::speed_limit(0.0, l), 0.7);
  EXPECT_EQ(airpath::planning::speed_limit(1.0, l), 0.7);                    // sqrt(0.5) = 0.707
  EXPECT_DOUBLE_EQ(airpath::planning::speed_limit(-2.0, l), 0.5);            // sqrt(0.5 / 2)
  EXPECT_DOUBLE_EQ(airpath::planning::speed_limit(20.0, l), 0.8 * kPi / 20); // 0.126 < 0.158
}

TEST(Trajectory, two_sample_path_is_one_rest_to_rest_move) {
  std::vector<PathSample> path(2);
  path[1].s_m = 0.11 / 6.0;
  const TrajectoryLimits l;
  const auto q = airpath::planning::time_parametrise(path, l);
  // Peak v^2 = 2 ds a d / (a + d) = 0.01 -> v = 0.1 m/s; t = 0.1/0.5 + 0.1/0.6.
  EXPECT_NEAR(q[1].t_s, 0.2 + 0.1 / 0.6, 1e-12);
}

TEST(Trajectory, rejects_bad_limits_and_spacing) {
  TrajectoryLimits l;
  l.a_accel_m_s2 = 0.0;
  EXPECT_THROW(l.validate(), std::invalid_argument);
  l = TrajectoryLimits{};
  l.curvature_margin = 1.5;
  EXPECT_THROW(l.validate(), std::invalid_argument);
  l = TrajectoryLimits{};
  l.v_max_m_s = std::nan("");
  EXPECT_THROW(l.validate(), std::invalid_argument);
  EXPECT_NO_THROW(TrajectoryLimits{}.validate());
  const ArcLengthTable t = table_through({{0, 0}, {1, 0}});
  EXPECT_THROW((void)airpath::planning::resample_by_arc_length(t, 0.0), std::invalid_argument);
  const std::vector<PathSample> one(1);
  EXPECT_THROW((void)airpath::planning::time_parametrise(one, l), std::invalid_argument);
}

// The limits hold between the samples too: the spline re-evaluated 40 times per step, v from
// the profile's constant acceleration (v^2 linear in s), dkappa/ds by finite differences.
TEST(Trajectory, limits_hold_on_a_dense_reevaluation_of_the_spline) {
  const TrajectoryLimits l;
  constexpr int kDense = 40;
  for (const auto& [name, points] :
       {std::pair{"circle", circle(0.1, 30)}, std::pair{"zigzag", zigzag()},
        std::pair{"s_curve", s_curve()}}) {
    const ArcLengthTable t = table_through(points);
    const auto q = airpath::planning::time_parametrise(
      airpath::planning::resample_by_arc_length(t, 0.005), l);
    double worst = 0.0;  // the largest share of any limit used
    for (size_t i = 0; i + 1 < q.size(); ++i) {
      const double ds = q[i + 1].s_m - q[i].s_m;
      const double a = q[i].a_m_s2;
      double kappa_prev = 0.0;
      for (int j = 0; j <= kDense; ++j) {
        const double s = q[i].s_m + ds * j / kDense;
        const double kappa = t.spline().curvature(t.parameter_at(s));
        const double v = std::sqrt(std::max(0.0, q[i].v_m_s * q[i].v_m_s + 2 * a * (s - q[i].s_m)));
        const double w = v * std::abs(kappa);
        ASSERT_LE(v + 0.5 * l.wheel_base_m * w, l.wheel_max_m_s * (1 + 1e-3)) << name << " " << s;
        ASSERT_LE(w, l.curvature_margin * l.w_max_rad_s * (1 + 1e-3)) << name << " " << s;
        ASSERT_LE(v * w, l.a_lat_max_m_s2 * (1 + 1e-3)) << name << " " << s;
        worst = std::max({worst, (v + 0.5 * l.wheel_base_m * w) / l.wheel_max_m_s,
                          w / (l.curvature_margin * l.w_max_rad_s), v * w / l.a_lat_max_m_s2});
        if (j > 0) {
          // dw/dt = a kappa + v^2 dkappa/ds
          const double dw_dt = a * kappa + v * v * (kappa - kappa_prev) / (ds / kDense);
          ASSERT_LE(std::abs(dw_dt), l.alpha_max_rad_s2) << name << " " << s;
          worst = std::max(worst, std::abs(dw_dt) / (l.curvature_margin * l.alpha_max_rad_s2));
        }
        kappa_prev = kappa;
      }
    }
    // Not slow for nothing: some limit binds somewhere on each path (the angular
    // acceleration's two terms get half of it each, so a path bound by one uses >= half).
    EXPECT_GT(worst, 0.5) << name;
  }
}

TEST(Trajectory, profile_speed_limit_adds_the_wheels_and_the_angular_acceleration) {
  const TrajectoryLimits l;  // wheels 0.7 m/s, b = 0.23 m, alpha 3.5 rad/s^2, margin 0.8
  // kappa = 1: the wheels, 0.7 / (1 + 0.115) = 0.6278, below speed_limit()'s 0.7.
  EXPECT_DOUBLE_EQ(airpath::planning::profile_speed_limit(1.0, 0.0, l), 0.7 / 1.115);
  // dkappa/ds = 10 1/m^2: v^2 10 <= 0.8 3.5 / 2 -> v = sqrt(0.14) = 0.374.
  EXPECT_DOUBLE_EQ(airpath::planning::profile_speed_limit(0.0, 10.0, l), std::sqrt(0.14));
  EXPECT_EQ(airpath::planning::profile_speed_limit(0.0, 0.0, l), 0.7);
}

TEST(Trajectory, turn_in_place_is_triangular_or_trapezoidal) {
  const TrajectoryLimits l;  // w 0.8 pi = 2.513 rad/s, alpha 0.8 3.5 = 2.8 rad/s^2
  // 90 deg < w^2 / alpha = 2.256 rad: triangular, 2 sqrt((pi / 2) / 2.8) = 1.498 s.
  EXPECT_DOUBLE_EQ(airpath::planning::turn_in_place_s(-kPi / 2, l), 2 * std::sqrt(kPi / 2 / 2.8));
  // 180 deg: trapezoidal, pi / 2.513 + 2.513 / 2.8 = 2.148 s.
  EXPECT_NEAR(airpath::planning::turn_in_place_s(kPi, l), kPi / (0.8 * kPi) + 0.8 * kPi / 2.8,
              1e-12);
  EXPECT_EQ(airpath::planning::turn_in_place_s(0.0, l), 0.0);
}
