// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_planning/spline_core.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>

namespace airpath::planning {
namespace {

std::string point_text(size_t index, Vec2 p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "point %zu (%g, %g)", index, p.x, p.y);
  return buf;
}

// de Boor's algorithm for one span of a B-spline of degree 'Degree': 'd' holds the control
// points k-Degree..k of the span [knot(k), knot(k+1)); knot(i) gives knot i of that spline.
template <size_t Degree, class Knot>
Vec2 de_boor(std::array<Vec2, Degree + 1> d, size_t k, double u, Knot knot) {
  for (size_t r = 1; r <= Degree; ++r) {
    for (size_t j = Degree; j >= r; --j) {
      const size_t i = k - Degree + j;
      const double a = (u - knot(i)) / (knot(i + Degree + 1 - r) - knot(i));
      d[j] = (1.0 - a) * d[j - 1] + a * d[j];
    }
  }
  return d[Degree];
}

}  // namespace

std::string_view to_string(Parametrisation p) {
  switch (p) {
    case Parametrisation::kUniform:
      return "uniform";
    case Parametrisation::kChord:
      return "chord";
    case Parametrisation::kCentripetal:
      return "centripetal";
  }
  return "?";
}

Parametrisation parse_parametrisation(std::string_view text) {
  for (const auto p : {Parametrisation::kUniform, Parametrisation::kChord,
                       Parametrisation::kCentripetal}) {
    if (text == to_string(p)) {
      return p;
    }
  }
  throw std::invalid_argument("unknown parametrisation '" + std::string(text) +
                              "' (expected uniform, chord or centripetal)");
}

double curvature(const SplineSample& s) {
  const double speed = norm(s.first);
  if (speed == 0.0) {
    return 0.0;
  }
  return cross(s.first, s.second) / (speed * speed * speed);
}

CubicBSpline CubicBSpline::interpolate(std::span<const Vec2> points,
                                       Parametrisation parametrisation) {
  if (points.size() < 2) {
    throw SplineInputError("a spline needs at least 2 points, got " +
                           std::to_string(points.size()));
  }
  CubicBSpline s;
  s.parametrisation_ = parametrisation;
  s.data_.reserve(points.size());
  s.knots_.reserve(points.size() + 6);
  s.knots_.assign(3, 0.0);
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec2 p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw SplineInputError(point_text(i, p) +
                             " is not finite; every coordinate must be a number");
    }
    double u = 0.0;
    if (!s.data_.empty()) {
      const double chord = norm(p - s.data_.back());
      const double step = parametrisation == Parametrisation::kUniform ? 1.0
                          : parametrisation == Parametrisation::kChord ? chord
                                                                       : std::sqrt(chord);
      u = s.knots_.back() + step;
      // A repeated point (or one so close that its parameter would not advance) would make
      // two interpolation rows at one parameter: the system would be singular.
      if (chord == 0.0 || u == s.knots_.back()) {
        s.merged_.push_back(i);
        continue;
      }
    }
    s.data_.push_back(p);
    s.knots_.push_back(u);
  }
  if (s.data_.size() < 2) {
    throw SplineInputError("all " + std::to_string(points.size()) +
                           " points coincide; a spline needs at least 2 distinct points");
  }
  s.knots_.insert(s.knots_.end(), 3, s.knots_.back());

  const size_t n = s.data_.size() - 1;
  const double* t = s.knots_.data();
  const Vec2* D = s.data_.data();
  // Thomas algorithm over the unknowns X_i = P_{i+1}, i = 0..n: forward elimination leaves the
  // modified right-hand sides in control_ and the modified upper diagonal in 'upper'. No
  // pivoting is needed: eliminating the natural-end rows leaves a non-negative tridiagonal collocation
  // matrix, which is totally positive (de Boor & Pinkus 1977), so every pivot stays positive.
  // Both arrays are written in order without zero-filling them first (memory traffic is what
  // bounds this loop at 10^6 points).
  s.control_.reserve(n + 3);
  s.control_.push_back(D[0]);
  const auto upper = std::make_unique_for_overwrite<double[]>(n + 1);
  const double h1 = t[4] - t[3];
  const double h2 = t[5] - t[4];
  double pivot = 2.0 * h1 + h2;
  upper[0] = -h1 / pivot;
  s.control_.push_back(((h1 + h2) / pivot) * D[0]);
  for (size_t k = 1; k < n; ++k) {
    // Cubic basis values at the simple knot t_j = u_k (j = k+3) from the four spans around it.
    const size_t j = k + 3;
    const double ll = t[j - 1] - t[j - 2];
    const double l = t[j] - t[j - 1];
    const double r = t[j + 1] - t[j];
    const double rr = t[j + 2] - t[j + 1];
    const double lr = l + r;
    const double left = 1.0 / ((ll + lr) * lr);
    const double right = 1.0 / ((lr + rr) * lr);
    const double lower = r * r * left;                                   // N_k(u_k)
    const double up = l * l * right;                                     // N_{k+2}(u_k)
    const double mid = r * (ll + l) * left + l * (r + rr) * right;      // N_{k+1}(u_k)
    const double inverse_pivot = 1.0 / (mid - lower * upper[k - 1]);
    upper[k] = up * inverse_pivot;
    s.control_.push_back(inverse_pivot * (D[k] - lower * s.control_.back()));  // P_{k+1}
  }
  const double g1 = t[n + 3] - t[n + 2];
  const double g2 = t[n + 2] - t[n + 1];
  pivot = 2.0 * g1 + g2 + g1 * upper[n - 1];
  s.control_.push_back((1.0 / pivot) * ((g1 + g2) * D[n] + g1 * s.control_.back()));
  s.control_.push_back(D[n]);
  Vec2* P = s.control_.data();
  for (size_t i = n; i-- > 0;) {
    P[i + 1] = P[i + 1] - upper[i] * P[i + 2];
  }
  return s;
}

double CubicBSpline::clamp(double u) const noexcept {
  return std::clamp(u, knots_.front(), knots_.back());
}

size_t CubicBSpline::span(double u) const noexcept {
  const size_t n = segment_count();
  // First knot among t_4..t_{n+2} above u; the span starts one before it.
  const auto first = knots_.begin() + 4;
  const auto last = knots_.begin() + static_cast<std::ptrdiff_t>(n + 3);
  return static_cast<size_t>(std::upper_bound(first, last, u) - knots_.begin()) - 1;
}

Vec2 CubicBSpline::position(double u) const noexcept {
  u = clamp(u);
  const size_t k = span(u);
  const Vec2* P = control_.data();
  const double* t = knots_.data();
  return de_boor<3>({P[k - 3], P[k - 2], P[k - 1], P[k]}, k, u,
                    [t](size_t i) { return t[i]; });
}

void CubicBSpline::positions(std::span<const double> u, std::span<Vec2> out) const {
  if (u.size() != out.size()) {
    throw std::invalid_argument("positions: " + std::to_string(u.size()) + " parameters but " +
                                std::to_string(out.size()) + " outputs");
  }
  const Vec2* P = control_.data();
  const double* t = knots_.data();
  const size_t last = segment_count() + 2;
  size_t k = 3;
  for (size_t i = 0; i < u.size(); ++i) {
    const double x = clamp(u[i]);
    // The previous span or the next one, else search (unsorted input).
    if (!(t[k] <= x && (x < t[k + 1] || k == last))) {
      k = k < last && t[k + 1] <= x && (x < t[k + 2] || k + 1 == last) ? k + 1 : span(x);
    }
    out[i] = de_boor<3>({P[k - 3], P[k - 2], P[k - 1], P[k]}, k, x,
                        [t](size_t j) { return t[j]; });
  }
}

SplineSample CubicBSpline::evaluate(double u) const noexcept {
  u = clamp(u);
  return evaluate_in_span(span(u), u);
}

SplineSample CubicBSpline::evaluate_in_span(size_t k, double u) const noexcept {
  const Vec2* P = control_.data();
  const double* t = knots_.data();
  SplineSample out;
  out.position = de_boor<3>({P[k - 3], P[k - 2], P[k - 1], P[k]}, k, u,
                            [t](size_t i) { return t[i]; });
  // C' is the quadratic B-spline on knots t_{i+1} with control points
  // Q_i = 3 (P_{i+1} - P_i) / (t_{i+4} - t_{i+1}); C'' the linear one on knots t_{i+2} with
  // R_i = 2 (Q_{i+1} - Q_i) / (t_{i+4} - t_{i+2}). Every denominator covers [t_k, t_{k+1}].
  std::array<Vec2, 3> q;
  for (size_t m = 0; m < 3; ++m) {
    const size_t i = k - 3 + m;
    q[m] = (3.0 / (t[i + 4] - t[i + 1])) * (P[i + 1] - P[i]);
  }
  out.first = de_boor<2>(q, k - 1, u, [t](size_t i) { return t[i + 1]; });
  std::array<Vec2, 2> r;
  for (size_t m = 0; m < 2; ++m) {
    const size_t i = k - 3 + m;
    r[m] = (2.0 / (t[i + 4] - t[i + 2])) * (q[m + 1] - q[m]);
  }
  out.second = de_boor<1>(r, k - 2, u, [t](size_t i) { return t[i + 2]; });
  return out;
}

}  // namespace airpath::planning
