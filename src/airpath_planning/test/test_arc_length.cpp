// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "airpath_planning/arc_length_core.hpp"

using airpath::planning::ArcLengthTable;
using airpath::planning::CubicBSpline;
using airpath::planning::Parametrisation;
using airpath::planning::Vec2;

namespace {

std::vector<Vec2> circle_points(double r, int count, double turns) {
  std::vector<Vec2> d;
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * std::numbers::pi * turns * i / (count - 1);
    d.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return d;
}

}  // namespace

// Collinear points with uneven gaps: with chord parameters the natural spline of linear data is
// linear, |C'| = 1, so Gauss-Legendre integrates it exactly: the length is |D_n - D_0|.
TEST(ArcLengthTable, length_of_a_sampled_straight_line_is_exact) {
  const Vec2 dir{0.6, 0.8};
  std::vector<Vec2> d;
  for (double s : {0.0, 0.01, 0.5, 0.52, 1.7, 2.0, 3.25}) {
    d.push_back(Vec2{1.0, 2.0} + s * dir);
  }
  const ArcLengthTable chord(CubicBSpline::interpolate(d, Parametrisation::kChord));
  EXPECT_NEAR(chord.length(), 3.25, 1e-14);
  for (double s : {0.0, 0.3, 1.0, 2.999, 3.25}) {
    EXPECT_NEAR(chord.arc_length(chord.parameter_at(s)), s, 1e-13);
    EXPECT_NEAR(chord.parameter_at(s), s, 1e-13);  // u = s for unit-speed chord parameters
  }
  // Evenly spaced with uniform parameters: also linear, |C'| = 0.5 per parameter unit.
  std::vector<Vec2> even;
  for (int i = 0; i <= 6; ++i) {
    even.push_back(0.5 * i * dir);
  }
  const ArcLengthTable uniform(CubicBSpline::interpolate(even, Parametrisation::kUniform), 1);
  EXPECT_NEAR(uniform.length(), 3.0, 1e-14);
}

TEST(ArcLengthTable, length_of_a_sampled_circle_approaches_its_circumference) {
  const ArcLengthTable t(CubicBSpline::interpolate(circle_points(0.5, 65, 1.0)));
  // 2 pi r = 3.14159 m; the spline through 64 chords of 0.049 m is within 0.05 % of it.
  EXPECT_NEAR(t.length(), std::numbers::pi, 0.0005 * std::numbers::pi);
}

TEST(ArcLengthTable, parameter_at_inverts_arc_length) {
  const ArcLengthTable t(CubicBSpline::interpolate(circle_points(0.3, 23, 1.3),
                                                   Parametrisation::kCentripetal));
  double previous = -1.0;
  for (int i = 0; i <= 500; ++i) {
    const double s = t.length() * i / 500.0;
    const double u = t.parameter_at(s);
    EXPECT_NEAR(t.arc_length(u), s, 1e-12) << "s = " << s;
    EXPECT_GT(u, previous);  // strictly increasing
    previous = u;
  }
  EXPECT_EQ(t.parameter_at(0.0), t.spline().start_parameter());
  EXPECT_EQ(t.parameter_at(t.length()), t.spline().end_parameter());
  EXPECT_EQ(t.parameter_at(-1.0), t.spline().start_parameter());   // clamped
  EXPECT_EQ(t.parameter_at(1e9), t.spline().end_parameter());
  EXPECT_EQ(t.size(), 16u * 22u + 1u);
}

TEST(ArcLengthTable, table_resolution_does_not_change_the_length_beyond_1e_9) {
  const auto spline = CubicBSpline::interpolate(circle_points(1.0, 9, 0.75));
  const ArcLengthTable coarse(spline, 4);
  const ArcLengthTable fine(spline, 64);
  EXPECT_NEAR(coarse.length(), fine.length(), 1e-9);
}

TEST(ArcLengthTable, rejects_zero_subdivisions) {
  EXPECT_THROW(ArcLengthTable(CubicBSpline::interpolate(circle_points(1.0, 5, 0.5)), 0),
               std::invalid_argument);
}
