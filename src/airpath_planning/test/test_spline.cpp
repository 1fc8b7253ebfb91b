// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "airpath_planning/spline_core.hpp"

using airpath::planning::CubicBSpline;
using airpath::planning::Parametrisation;
using airpath::planning::SplineInputError;
using airpath::planning::SplineSample;
using airpath::planning::Vec2;

namespace {

constexpr double kPi = std::numbers::pi;

// A random walk with steps of very uneven length (0.05..2), like a stroke drawn at varying speed.
std::vector<Vec2> uneven_points(size_t count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step(0.05, 2.0);
  std::uniform_real_distribution<double> turn(-1.2, 1.2);
  std::vector<Vec2> d{{0.0, 0.0}};
  double heading = 0.0;
  while (d.size() < count) {
    heading += turn(rng);
    const double l = step(rng);
    d.push_back(d.back() + Vec2{l * std::cos(heading), l * std::sin(heading)});
  }
  return d;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) {
    m = std::max(m, std::abs(x));
  }
  return m;
}

double distance(Vec2 a, Vec2 b) { return airpath::planning::norm(a - b); }

// The classic natural cubic spline through (u_k, y_k), per coordinate, from the
// second-derivative system h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1}
// = 6 ((y_{k+1} - y_k) / h_k - (y_k - y_{k-1}) / h_{k-1}), M_0 = M_n = 0; written here
// independently of the B-spline code.
class ClassicNaturalSpline {
 public:
  ClassicNaturalSpline(std::vector<double> u, std::vector<double> y)
  : u_(std::move(u)), y_(std::move(y)), m_(u_.size(), 0.0) {
    const size_t n = u_.size() - 1;
    if (n < 2) {
      return;
    }
    std::vector<double> diag(n + 1), upper(n + 1), rhs(n + 1);
    for (size_t k = 1; k < n; ++k) {
      const double h0 = u_[k] - u_[k - 1];
      const double h1 = u_[k + 1] - u_[k];
      diag[k] = 2.0 * (h0 + h1);
      upper[k] = h1;
      rhs[k] = 6.0 * ((y_[k + 1] - y_[k]) / h1 - (y_[k] - y_[k - 1]) / h0);
      if (k > 1) {  // eliminate the sub-diagonal entry h0
        const double f = h0 / diag[k - 1];
        diag[k] -= f * upper[k - 1];
        rhs[k] -= f * rhs[k - 1];
      }
    }
    for (size_t k = n - 1; k >= 1; --k) {
      m_[k] = (rhs[k] - (k + 1 < n ? upper[k] * m_[k + 1] : 0.0)) / diag[k];
    }
  }

  // Value, first and second derivative at 'x'.
  std::array<double, 3> operator()(double x) const {
    size_t k = static_cast<size_t>(std::upper_bound(u_.begin(), u_.end(), x) - u_.begin());
    k = std::clamp<size_t>(k, 1, u_.size() - 1) - 1;
    const double h = u_[k + 1] - u_[k];
    const double a = (u_[k + 1] - x) / h;
    const double b = (x - u_[k]) / h;
    const double v = a * y_[k] + b * y_[k + 1] +
                     ((a * a * a - a) * m_[k] + (b * b * b - b) * m_[k + 1]) * h * h / 6.0;
    const double d1 = (y_[k + 1] - y_[k]) / h - (3 * a * a - 1) * h / 6.0 * m_[k] +
                      (3 * b * b - 1) * h / 6.0 * m_[k + 1];
    const double d2 = a * m_[k] + b * m_[k + 1];
    return {v, d1, d2};
  }

 private:
  std::vector<double> u_, y_, m_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Interpolation, continuity and natural ends, for n = 2, 3, 4, 10 and 10^4 segments and every
// parametrisation.

class SplineProperties
: public ::testing::TestWithParam<std::tuple<size_t, Parametrisation>> {};

TEST_P(SplineProperties, passes_through_data_is_c2_at_knots_and_has_natural_ends) {
  const auto [n, param] = GetParam();
  const std::vector<Vec2> d = uneven_points(n + 1, static_cast<unsigned>(n));
  const CubicBSpline s = CubicBSpline::interpolate(d, param);
  ASSERT_EQ(s.segment_count(), n);
  ASSERT_EQ(s.control_points().size(), n + 3);
  ASSERT_EQ(s.knots().size(), n + 7);
  double scale = 0.0;
  for (Vec2 p : d) {
    scale = std::max({scale, std::abs(p.x), std::abs(p.y)});
  }
  const auto u = s.parameters();
  for (size_t k = 0; k <= n; ++k) {
    ASSERT_LE(distance(s.position(u[k]), d[k]), 1e-9 * scale) << "data point " << k;
  }
  // Left and right limits at every interior knot: span k+2 ends at u_k, span k+3 starts there.
  std::vector<double> jump0, jump1, jump2, mag1, mag2;
  for (size_t k = 1; k < n; ++k) {
    const SplineSample l = s.evaluate_in_span(k + 2, u[k]);
    const SplineSample r = s.evaluate_in_span(k + 3, u[k]);
    jump0.push_back(distance(l.position, r.position));
    jump1.push_back(distance(l.first, r.first));
    jump2.push_back(distance(l.second, r.second));
    mag1.push_back(airpath::planning::norm(r.first));
    mag2.push_back(airpath::planning::norm(r.second));
  }
  const SplineSample start = s.evaluate(u.front());
  const SplineSample end = s.evaluate(u.back());
  ASSERT_GT(max_abs(mag2), 0.0);
  EXPECT_LE(max_abs(jump0), 1e-9 * scale);
  EXPECT_LE(max_abs(jump1), 1e-9 * max_abs(mag1));
  EXPECT_LE(max_abs(jump2), 1e-9 * max_abs(mag2));
  EXPECT_LE(airpath::planning::norm(start.second), 1e-9 * max_abs(mag2));
  EXPECT_LE(airpath::planning::norm(end.second), 1e-9 * max_abs(mag2));
}

INSTANTIATE_TEST_SUITE_P(
  Sizes, SplineProperties,
  ::testing::Combine(::testing::Values(size_t{2}, size_t{3}, size_t{4}, size_t{10}, size_t{10000}),
                     ::testing::Values(Parametrisation::kUniform, Parametrisation::kChord,
                                       Parametrisation::kCentripetal)),
  [](const auto& info) {
    return "n" + std::to_string(std::get<0>(info.param)) + "_" +
           std::string(airpath::planning::to_string(std::get<1>(info.param)));
  });

// ---------------------------------------------------------------------------------------------
// Equivalence with the classic natural cubic spline.

class ClassicEquivalence
: public ::testing::TestWithParam<std::tuple<size_t, Parametrisation>> {};

TEST_P(ClassicEquivalence, curve_equals_the_second_derivative_construction) {
  const auto [n, param] = GetParam();
  const std::vector<Vec2> d = uneven_points(n + 1, 7u + static_cast<unsigned>(n));
  const CubicBSpline s = CubicBSpline::interpolate(d, param);
  const std::vector<double> u(s.parameters().begin(), s.parameters().end());
  std::vector<double> xs, ys;
  for (Vec2 p : d) {
    xs.push_back(p.x);
    ys.push_back(p.y);
  }
  const ClassicNaturalSpline cx(u, xs);
  const ClassicNaturalSpline cy(u, ys);
  for (int i = 0; i <= 40 * static_cast<int>(n); ++i) {
    const double t = u.front() + (u.back() - u.front()) * i / (40.0 * static_cast<double>(n));
    const SplineSample b = s.evaluate(t);
    const auto x = cx(t);
    const auto y = cy(t);
    ASSERT_NEAR(b.position.x, x[0], 1e-9) << "u = " << t;
    ASSERT_NEAR(b.position.y, y[0], 1e-9) << "u = " << t;
    ASSERT_NEAR(b.first.x, x[1], 1e-9 * std::max(1.0, std::abs(x[1]))) << "u = " << t;
    ASSERT_NEAR(b.first.y, y[1], 1e-9 * std::max(1.0, std::abs(y[1]))) << "u = " << t;
    ASSERT_NEAR(b.second.x, x[2], 1e-9 * std::max(1.0, std::abs(x[2]))) << "u = " << t;
    ASSERT_NEAR(b.second.y, y[2], 1e-9 * std::max(1.0, std::abs(y[2]))) << "u = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(
  Sizes, ClassicEquivalence,
  ::testing::Combine(::testing::Values(size_t{1}, size_t{2}, size_t{3}, size_t{4}, size_t{10},
                                       size_t{200}),
                     ::testing::Values(Parametrisation::kUniform, Parametrisation::kChord,
                                       Parametrisation::kCentripetal)),
  [](const auto& info) {
    return "n" + std::to_string(std::get<0>(info.param)) + "_" +
           std::string(airpath::planning::to_string(std::get<1>(info.param)));
  });

// With uniform knots the control points solve the system of control_spline_vision.md §2.3,
// including the corrected far end (3/2) P_{n+1} - (1/2) P_n = D_n.
TEST(CubicBSpline, uniform_control_points_satisfy_the_corrected_system) {
  const std::vector<Vec2> d = uneven_points(9, 3);
  const CubicBSpline s = CubicBSpline::interpolate(d, Parametrisation::kUniform);
  const auto& p = s.control_points();
  const size_t n = 8;
  const auto near = [](Vec2 a, Vec2 b) { return distance(a, b) < 1e-12; };
  EXPECT_EQ(p[0], d[0]);
  EXPECT_EQ(p[n + 2], d[n]);
  EXPECT_TRUE(near(1.5 * p[1] - 0.5 * p[2], d[0]));
  EXPECT_TRUE(near(0.25 * p[1] + (7.0 / 12.0) * p[2] + (1.0 / 6.0) * p[3], d[1]));
  for (size_t k = 2; k <= n - 2; ++k) {
    EXPECT_TRUE(near((1.0 / 6.0) * p[k] + (2.0 / 3.0) * p[k + 1] + (1.0 / 6.0) * p[k + 2], d[k]))
      << "row " << k;
  }
  EXPECT_TRUE(near((1.0 / 6.0) * p[n - 1] + (7.0 / 12.0) * p[n] + 0.25 * p[n + 1], d[n - 1]));
  EXPECT_TRUE(near(-0.5 * p[n] + 1.5 * p[n + 1], d[n]));
  // The knots are [0,0,0,0,1,...,n-1,n,n,n,n].
  const std::vector<double> knots{0, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 8, 8, 8};
  EXPECT_EQ(s.knots(), knots);
}

// Knot spacings that differ by a factor of 10^6 (a long pause, then a fast sweep) still give an
// exact interpolant: the elimination needs no pivoting.
TEST(CubicBSpline, interpolates_with_knot_spans_differing_by_a_million) {
  std::vector<Vec2> d;
  for (int i = 0; i < 20; ++i) {
    d.push_back({1e-6 * i, 1e-6 * i * i});
  }
  for (int i = 1; i < 20; ++i) {
    d.push_back({1e-6 * 19 + i, std::sin(i)});
  }
  for (auto param : {Parametrisation::kChord, Parametrisation::kCentripetal}) {
    const CubicBSpline s = CubicBSpline::interpolate(d, param);
    for (size_t k = 0; k < d.size(); ++k) {
      EXPECT_LE(distance(s.position(s.parameters()[k]), d[k]), 1e-9 * 20.0) << k;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Geometry.

TEST(CubicBSpline, curvature_of_a_sampled_circle_is_one_over_the_radius) {
  const double r = 0.5;
  std::vector<Vec2> d;
  for (int i = 0; i <= 48; ++i) {
    const double a = 2.0 * kPi * i / 48.0;
    d.push_back({r * std::cos(a), r * std::sin(a)});
  }
  const CubicBSpline s = CubicBSpline::interpolate(d, Parametrisation::kChord);
  // The natural ends force kappa = 0 at the first and last point, so check the middle half:
  // there the error of a spline through points 0.065 m apart is O(h^2 / R^3), well under 1 %.
  const auto u = s.parameters();
  for (int i = 0; i <= 200; ++i) {
    const double t = u.front() + (u.back() - u.front()) * (0.25 + 0.5 * i / 200.0);
    EXPECT_NEAR(s.curvature(t), 1.0 / r, 0.005 / r) << "u = " << t;  // CCW: positive
  }
  // Clockwise, the sign flips.
  std::reverse(d.begin(), d.end());
  const CubicBSpline cw = CubicBSpline::interpolate(d, Parametrisation::kChord);
  EXPECT_NEAR(cw.curvature(0.5 * cw.end_parameter()), -1.0 / r, 0.005 / r);
}

TEST(CubicBSpline, evaluation_outside_the_parameter_range_is_clamped) {
  const std::vector<Vec2> d{{0, 0}, {1, 1}, {2, 0}};
  const CubicBSpline s = CubicBSpline::interpolate(d, Parametrisation::kUniform);
  EXPECT_EQ(s.position(-5.0), d.front());
  EXPECT_EQ(s.position(7.0), d.back());
  EXPECT_EQ(s.span(-1.0), 3u);
  EXPECT_EQ(s.span(2.0), 4u);  // u_n belongs to the last span (n + 2 = 4)
}

TEST(CubicBSpline, positions_equals_position_for_sorted_and_unsorted_parameters) {
  const CubicBSpline s = CubicBSpline::interpolate(uneven_points(30, 11));
  std::vector<double> u;
  for (int i = -5; i <= 1005; ++i) {
    u.push_back(s.end_parameter() * i / 1000.0);  // sorted, including both clamped ends
  }
  u.push_back(s.end_parameter() * 0.3);  // then out of order
  u.push_back(s.parameters()[7]);        // exactly on a knot
  u.push_back(0.0);
  std::vector<Vec2> out(u.size());
  s.positions(u, out);
  for (size_t i = 0; i < u.size(); ++i) {
    EXPECT_EQ(out[i], s.position(u[i])) << "u = " << u[i];
  }
  std::vector<Vec2> wrong(2);
  EXPECT_THROW(s.positions(u, wrong), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Degenerate input.

TEST(CubicBSpline, throws_a_clear_error_for_zero_or_one_point) {
  const std::vector<Vec2> none;
  const std::vector<Vec2> one{{1.0, 2.0}};
  for (const auto* d : {&none, &one}) {
    try {
      (void)CubicBSpline::interpolate(*d);
      FAIL() << "no error for " << d->size() << " point(s)";
    } catch (const SplineInputError& e) {
      EXPECT_NE(std::string(e.what()).find("at least 2 points, got " + std::to_string(d->size())),
                std::string::npos) << e.what();
    }
  }
}

TEST(CubicBSpline, two_points_give_the_straight_segment) {
  const Vec2 a{1.0, -1.0};
  const Vec2 b{4.0, 3.0};
  for (auto param : {Parametrisation::kUniform, Parametrisation::kChord,
                     Parametrisation::kCentripetal}) {
    const std::vector<Vec2> d{a, b};
    const CubicBSpline s = CubicBSpline::interpolate(d, param);
    ASSERT_EQ(s.segment_count(), 1u);
    const double u1 = s.end_parameter();
    for (int i = 0; i <= 10; ++i) {
      const double f = i / 10.0;
      const SplineSample c = s.evaluate(f * u1);
      // Natural ends on one piece: C'' = 0 throughout, so C is linear in u: a + f (b - a).
      EXPECT_LT(distance(c.position, a + f * (b - a)), 1e-12) << f;
      EXPECT_LT(airpath::planning::norm(c.second), 1e-12) << f;
      EXPECT_NEAR(s.curvature(f * u1), 0.0, 1e-12);
    }
  }
}

TEST(CubicBSpline, merges_repeated_consecutive_points) {
  const std::vector<Vec2> d{{0, 0}, {0, 0}, {1, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 0}};
  const CubicBSpline s = CubicBSpline::interpolate(d, Parametrisation::kChord);
  const std::vector<size_t> kept{0, 2, 5, 6};  // the closing {0,0} is not consecutive: kept
  const std::vector<size_t> merged{1, 3, 4};
  EXPECT_EQ(s.merged_indices(), merged);
  ASSERT_EQ(s.segment_count(), 3u);
  for (size_t k = 0; k < kept.size(); ++k) {
    EXPECT_LT(distance(s.position(s.parameters()[k]), d[kept[k]]), 1e-12);
  }
  const std::vector<double> u(s.parameters().begin(), s.parameters().end());
  const std::vector<double> chord_params{0.0, 1.0, 2.0, 2.0 + std::sqrt(2.0)};
  EXPECT_EQ(u, chord_params);
}

TEST(CubicBSpline, throws_when_all_points_coincide) {
  const std::vector<Vec2> d(5, Vec2{3.0, 3.0});
  try {
    (void)CubicBSpline::interpolate(d);
    FAIL() << "no error";
  } catch (const SplineInputError& e) {
    EXPECT_NE(std::string(e.what()).find("all 5 points coincide"), std::string::npos) << e.what();
  }
}

TEST(CubicBSpline, throws_naming_the_point_for_nan_or_inf) {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    const std::vector<Vec2> d{{0, 0}, {1, 0}, {2, bad}, {3, 0}};
    try {
      (void)CubicBSpline::interpolate(d);
      FAIL() << "no error for " << bad;
    } catch (const SplineInputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("point 2"), std::string::npos) << what;
      EXPECT_NE(what.find("not finite"), std::string::npos) << what;
    }
  }
}

TEST(Parametrisation, names_round_trip_and_unknown_names_are_rejected) {
  for (auto p : {Parametrisation::kUniform, Parametrisation::kChord,
                 Parametrisation::kCentripetal}) {
    EXPECT_EQ(airpath::planning::parse_parametrisation(airpath::planning::to_string(p)), p);
  }
  try {
    (void)airpath::planning::parse_parametrisation("chordal");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("uniform, chord or centripetal"), std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
// Why chord length is the default.

namespace {

// Samples the dense polyline 'curve' at 'count' equal time steps while the hand moves at speed
// speed(f), f = fraction of the length: a camera at a fixed frame rate filming an uneven stroke.
template <class Speed>
std::vector<Vec2> film(const std::vector<Vec2>& curve, Speed speed, int count) {
  std::vector<double> s{0.0};
  for (size_t i = 1; i < curve.size(); ++i) {
    s.push_back(s.back() + distance(curve[i], curve[i - 1]));
  }
  std::vector<double> t{0.0};
  for (size_t i = 1; i < curve.size(); ++i) {
    const double v = 0.5 * (speed(s[i] / s.back()) + speed(s[i - 1] / s.back()));
    t.push_back(t.back() + (s[i] - s[i - 1]) / v);
  }
  std::vector<Vec2> out;
  size_t j = 0;
  for (int k = 0; k < count; ++k) {
    const double tk = t.back() * k / (count - 1);
    while (j + 2 < t.size() && t[j + 1] < tk) {
      ++j;
    }
    const double f = std::clamp((tk - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    out.push_back(curve[j] + f * (curve[j + 1] - curve[j]));
  }
  return out;
}

struct Shape {
  double min_radius;     // smallest radius of curvature along the spline
  double max_deviation;  // largest distance of the spline from the drawn curve
};

Shape shape_of(const CubicBSpline& s, const std::vector<Vec2>& drawn) {
  Shape out{1e300, 0.0};
  for (int i = 0; i <= 4000; ++i) {
    const double u = s.end_parameter() * i / 4000.0;
    out.min_radius = std::min(out.min_radius, 1.0 / std::abs(s.curvature(u)));
    const Vec2 c = s.position(u);
    double nearest = 1e300;
    for (Vec2 q : drawn) {
      nearest = std::min(nearest, distance(c, q));
    }
    out.max_deviation = std::max(out.max_deviation, nearest);
  }
  return out;
}

std::vector<Shape> shapes(const std::vector<Vec2>& filmed, const std::vector<Vec2>& drawn) {
  std::vector<Shape> out;
  for (auto p : {Parametrisation::kUniform, Parametrisation::kChord,
                 Parametrisation::kCentripetal}) {
    out.push_back(shape_of(CubicBSpline::interpolate(filmed, p), drawn));
  }
  return out;
}

}  // namespace

// The robot's speed is limited by the path's smallest radius (v <= margin w_max / |kappa|), and
// a near-cusp is a spot it cannot drive smoothly. On strokes filmed at a fixed frame rate while
// the hand changes speed, chord-length knots keep the largest minimum radius; uniform knots
// (the seed's) create a near-cusp where sparse and dense samples meet. Measured here:
//   circle r 0.5 m, first half 10x faster, 30 frames: min radius uniform 1.2 mm,
//     centripetal 179 mm, chord 316 mm (deviation from the drawn circle 36 / 37 / 38 mm);
//   zig-zag slowing into each corner, 30 frames: 6.4 / 9.4 / 10.9 mm (deviation 1-2.4 mm);
//   figure eight with three pauses, 40 frames: 94 / 101 / 101 mm.
// Chord's deviation from the drawing stays within a few mm of the best; its curves are the
// smoothest to drive, so it is the default (../shared/reference/control_spline_vision.md §2.5
// found the same on its own 11-point test: 0.2 / 4.7 / 10.3 mm).
TEST(Parametrisation, chord_is_default_because_it_keeps_uneven_strokes_free_of_near_cusps) {
  EXPECT_EQ(airpath::planning::kDefaultParametrisation, Parametrisation::kChord);
  enum { kUniform, kChord, kCentripetal };

  std::vector<Vec2> circle;
  for (int i = 0; i <= 4000; ++i) {
    const double a = 2.0 * kPi * i / 4000.0;
    circle.push_back({0.5 * std::cos(a), 0.5 * std::sin(a)});
  }
  const auto c = shapes(film(circle, [](double f) { return f < 0.5 ? 1.0 : 0.1; }, 30), circle);
  EXPECT_LT(c[kUniform].min_radius, 0.005);  // a near-cusp on a 0.5 m circle
  EXPECT_GT(c[kChord].min_radius, 0.25);
  EXPECT_GT(c[kChord].min_radius, 1.5 * c[kCentripetal].min_radius);
  EXPECT_LT(c[kChord].max_deviation, 0.05);

  std::vector<Vec2> zigzag;
  const Vec2 corners[] = {{0, 0}, {0.5, 0.3}, {1.0, 0}, {1.5, 0.3}, {2.0, 0}};
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 1000; ++i) {
      zigzag.push_back(corners[k] + (i / 1000.0) * (corners[k + 1] - corners[k]));
    }
  }
  zigzag.push_back(corners[4]);
  const auto z = shapes(film(zigzag, [](double f) {
    const double g = std::fmod(4.0 * f, 1.0);
    return 0.02 + std::min(g, 1.0 - g);  // slow into and out of every corner
  }, 30), zigzag);
  EXPECT_GT(z[kChord].min_radius, 1.5 * z[kUniform].min_radius);
  EXPECT_GT(z[kChord].min_radius, z[kCentripetal].min_radius);
  EXPECT_LT(z[kChord].max_deviation, 0.005);

  std::vector<Vec2> eight;
  for (int i = 0; i <= 4000; ++i) {
    const double a = 2.0 * kPi * i / 4000.0;
    eight.push_back({0.5 * std::sin(a), 0.25 * std::sin(2.0 * a)});
  }
  const auto e = shapes(film(eight, [](double f) {
    return 0.05 + std::abs(std::sin(3.0 * kPi * f));  // three pauses
  }, 40), eight);
  EXPECT_GT(e[kChord].min_radius, e[kUniform].min_radius);
  EXPECT_GE(e[kChord].min_radius, e[kCentripetal].min_radius);
  EXPECT_LT(e[kChord].max_deviation, 1.1 * std::min(e[kUniform].max_deviation,
                                                    e[kCentripetal].max_deviation));
}
