// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "airpath_planning/stroke_conditioning_core.hpp"

using airpath::planning::condition_stroke;
using airpath::planning::ConditionedStroke;
using airpath::planning::SplineInputError;
using airpath::planning::StrokeConditioning;
using airpath::planning::Vec2;

namespace {

constexpr double kPi = std::numbers::pi;

// Points every 'step_m' along the polyline 'corners' (m), each moved sideways by a tremor of
// 'tremor_m' (two incommensurate sines, wavelengths 7 and 11 mm).
std::vector<Vec2> drawn(const std::vector<Vec2>& corners, double step_m, double tremor_m) {
  std::vector<Vec2> out;
  double s = 0.0;
  for (size_t k = 0; k + 1 < corners.size(); ++k) {
    const Vec2 d = corners[k + 1] - corners[k];
    const double len = std::hypot(d.x, d.y);
    const Vec2 n{-d.y / len, d.x / len};
    const int steps = static_cast<int>(std::round(len / step_m));
    for (int i = k == 0 ? 0 : 1; i <= steps; ++i) {
      const double f = static_cast<double>(i) / steps;
      const double w = tremor_m * (0.6 * std::sin(2 * kPi * s / 0.007) +
                                   0.4 * std::sin(2 * kPi * s / 0.011 + 1.0));
      out.push_back(corners[k] + f * d + w * n);
      s += i == 0 ? 0.0 : len / steps;
    }
  }
  return out;
}

double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

// An L of two 20 cm legs with 1 mm of tremor: the turn over 2.5 cm is ~90 deg only at the
// corner, so exactly one corner, there, and both segments end on it.
TEST(StrokeConditioning, finds_the_one_corner_of_a_trembling_L) {
  const std::vector<Vec2> l = drawn({{0, 0}, {0.2, 0}, {0.2, 0.2}}, 0.002, 0.001);
  StrokeConditioning every_point;
  every_point.knot_spacing_m = 0.0;
  const ConditionedStroke c = condition_stroke(l, every_point);
  ASSERT_EQ(c.segments.size(), 2u);
  ASSERT_EQ(c.corner_turns_rad.size(), 1u);
  EXPECT_NEAR(c.corner_turns_rad[0], kPi / 2, 0.2);  // a left turn
  EXPECT_EQ(c.segments[0].back(), c.segments[1].front());
  EXPECT_LT(distance(c.segments[0].back(), {0.2, 0.0}), 0.003);
  // The corner and the ends are where they were drawn; only the interior moved.
  EXPECT_EQ(c.segments[0].front(), l.front());
  EXPECT_EQ(c.segments[1].back(), l.back());
  EXPECT_EQ(c.segments[0].size() + c.segments[1].size() - 1, l.size());
  EXPECT_EQ(c.hook_points_start + c.hook_points_end, 0u);
  EXPECT_EQ(c.drawn.size(), l.size());
}

// Tremor smoothing: the points move towards the straight legs (each by at most
// smoothing_max_m), the residual sideways wobble drops well below the drawn 1 mm.
TEST(StrokeConditioning, smooths_tremor_within_its_bound) {
  const std::vector<Vec2> line = drawn({{0, 0}, {0.3, 0}}, 0.002, 0.001);
  StrokeConditioning s;
  s.knot_spacing_m = 0.0;
  const ConditionedStroke c = condition_stroke(line, s);
  ASSERT_EQ(c.segments.size(), 1u);
  const std::vector<Vec2>& out = c.segments[0];
  double drawn_rms = 0.0, smoothed_rms = 0.0;
  for (size_t i = 0; i < out.size(); ++i) {
    EXPECT_LE(distance(out[i], line[i]), s.smoothing_max_m * (1 + 1e-12));
    drawn_rms += line[i].y * line[i].y;
    smoothed_rms += out[i].y * out[i].y;
  }
  drawn_rms = std::sqrt(drawn_rms / out.size());
  smoothed_rms = std::sqrt(smoothed_rms / out.size());
  EXPECT_GT(drawn_rms, 5e-4);  // 0.6 and 0.4 mm sines: sqrt(0.36 + 0.16) / sqrt(2) = 0.51 mm
  EXPECT_LT(smoothed_rms, 0.3 * drawn_rms) << drawn_rms << " -> " << smoothed_rms;
  s.smoothing_window_m = 0.0;
  EXPECT_EQ(condition_stroke(line, s).segments[0], line);
}

// A hook: the finger went 1.2 cm down before drawing up; the reversal (~170 deg) within
// hook_length_m of the start is removed, and the points in it are counted.
TEST(StrokeConditioning, removes_a_hook_at_the_start_and_one_at_the_end) {
  std::vector<Vec2> stroke = drawn({{0.002, -0.012}, {0, 0}, {0, -0.2}, {0.01, -0.19}}, 0.002, 0.0);
  const ConditionedStroke c = condition_stroke(stroke, StrokeConditioning{});
  ASSERT_EQ(c.segments.size(), 1u);
  EXPECT_LT(distance(c.segments[0].front(), {0, 0}), 0.0025);
  EXPECT_LT(distance(c.segments[0].back(), {0, -0.2}), 0.0025);
  EXPECT_GE(c.hook_points_start, 5u);  // 12 mm at 2 mm steps: 6 points, the apex kept
  EXPECT_GE(c.hook_points_end, 5u);
  EXPECT_EQ(c.drawn.size() + c.hook_points_start + c.hook_points_end, stroke.size());
  // With hook_length_m 0 nothing is removed: the reversals become corners instead.
  StrokeConditioning no_hooks;
  no_hooks.hook_length_m = 0.0;
  no_hooks.min_segment_m = 0.0;
  const ConditionedStroke kept = condition_stroke(stroke, no_hooks);
  EXPECT_EQ(kept.hook_points_start + kept.hook_points_end, 0u);
  EXPECT_EQ(kept.segments.size(), 3u);
}

// A stroke that doubles back on itself (180 deg reversals far from the ends) is corners, not
// hooks: every reversal a stop and a turn in place.
TEST(StrokeConditioning, a_stroke_doubling_back_gets_a_corner_per_reversal) {
  std::vector<Vec2> zig{{0, 0}};
  for (int i = 1; i <= 5; ++i) {
    zig.push_back({i % 2 == 1 ? 0.2 : 0.0, 0.001 * i});
  }
  const ConditionedStroke c = condition_stroke(drawn(zig, 0.002, 0.0005), StrokeConditioning{});
  EXPECT_EQ(c.segments.size(), 5u);
  for (const double turn : c.corner_turns_rad) {
    EXPECT_GT(std::abs(turn), 2.5);
  }
  for (const auto& segment : c.segments) {
    EXPECT_GE(segment.size(), 2u);
  }
}

TEST(StrokeConditioning, repeated_points_are_one_point_and_one_point_is_an_error) {
  std::vector<Vec2> line = drawn({{0, 0}, {0.1, 0}}, 0.002, 0.0);
  std::vector<Vec2> repeated;
  for (const Vec2 p : line) {
    repeated.insert(repeated.end(), 3, p);
  }
  StrokeConditioning every_point;
  every_point.knot_spacing_m = 0.0;
  const ConditionedStroke c = condition_stroke(repeated, every_point);
  ASSERT_EQ(c.segments.size(), 1u);
  EXPECT_EQ(c.segments[0].size(), line.size());
  // Thinned out: the ends and points 8 mm (4 steps) apart, 100 mm: 13 + 1 points.
  StrokeConditioning eight_mm;  // the thinning under test, without the smoothing's rounding
  eight_mm.knot_spacing_m = 0.008;
  eight_mm.smoothing_window_m = 0.0;
  const ConditionedStroke thin = condition_stroke(repeated, eight_mm);
  EXPECT_EQ(thin.segments[0].front(), line.front());
  EXPECT_EQ(thin.segments[0].back(), line.back());
  EXPECT_EQ(thin.segments[0].size(), 13u);
  EXPECT_EQ(c.drawn.size(), repeated.size());
  const std::vector<Vec2> same(50, Vec2{0.3, 0.4});
  try {
    (void)condition_stroke(same, StrokeConditioning{});
    FAIL() << "no error";
  } catch (const SplineInputError& e) {
    EXPECT_STREQ(e.what(),
                 "the stroke has 1 distinct point(s) on the floor; a path needs at least 2");
  }
}

TEST(StrokeConditioning, disabled_passes_the_points_through) {
  const std::vector<Vec2> l = drawn({{0, 0}, {0.2, 0}, {0.2, 0.2}}, 0.002, 0.001);
  StrokeConditioning off;
  off.enabled = false;
  const ConditionedStroke c = condition_stroke(l, off);
  ASSERT_EQ(c.segments.size(), 1u);
  EXPECT_EQ(c.segments[0], l);
  EXPECT_TRUE(c.corner_turns_rad.empty());
}

TEST(StrokeConditioning, turning_angles_are_signed_chord_to_chord) {
  // A right angle at (0.1, 0) turning right (clockwise): -90 deg there, 0 on the legs.
  const std::vector<Vec2> l = drawn({{0, 0}, {0.1, 0}, {0.1, -0.1}}, 0.005, 0.0);
  const std::vector<double> a = airpath::planning::turning_angles(l, 0.0125);
  EXPECT_NEAR(a[20], -kPi / 2, 1e-9);
  EXPECT_NEAR(a[10], 0.0, 1e-9);
  EXPECT_EQ(a.front(), 0.0);
  EXPECT_EQ(a.back(), 0.0);
}

TEST(StrokeConditioning, rejects_bad_settings) {
  StrokeConditioning s;
  s.corner_angle_rad = 0.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = StrokeConditioning{};
  s.smoothing_max_m = -1.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = StrokeConditioning{};
  s.corner_window_m = std::nan("");
  EXPECT_THROW(s.validate(), std::invalid_argument);
  EXPECT_NO_THROW(StrokeConditioning{}.validate());
}
