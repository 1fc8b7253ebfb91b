// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_planning/arc_length_core.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <utility>

namespace airpath::planning {
namespace {

// 5-point Gauss-Legendre on [-1, 1] (Abramowitz & Stegun, table 25.4).
constexpr std::array<double, 5> kNodes{-0.9061798459386640, -0.5384693101056831, 0.0,
                                       0.5384693101056831, 0.9061798459386640};
constexpr std::array<double, 5> kWeights{0.2369268850561891, 0.4786286704993665,
                                         0.5688888888888889, 0.4786286704993665,
                                         0.2369268850561891};
constexpr int kMaxIterations = 60;

}  // namespace

ArcLengthTable::ArcLengthTable(CubicBSpline spline, size_t subdivisions_per_span)
: spline_(std::move(spline)), per_span_(subdivisions_per_span) {
  if (per_span_ < 1) {
    throw std::invalid_argument("arc-length table: subdivisions_per_span must be at least 1");
  }
  const auto params = spline_.parameters();
  const size_t n = spline_.segment_count();
  u_.reserve(n * per_span_ + 1);
  s_.reserve(n * per_span_ + 1);
  u_.push_back(params[0]);
  s_.push_back(0.0);
  for (size_t seg = 0; seg < n; ++seg) {
    const double a = params[seg];
    const double h = params[seg + 1] - a;
    for (size_t m = 1; m <= per_span_; ++m) {
      // The last step ends exactly on the next data parameter.
      const double f = static_cast<double>(m) / static_cast<double>(per_span_);
      const double b = m == per_span_ ? params[seg + 1] : a + h * f;
      s_.push_back(s_.back() + integrate(seg + 3, u_.back(), b));
      u_.push_back(b);
    }
  }
}

double ArcLengthTable::integrate(size_t k, double a, double b) const noexcept {
  const double half = 0.5 * (b - a);
  const double mid = 0.5 * (a + b);
  double sum = 0.0;
  for (size_t i = 0; i < kNodes.size(); ++i) {
    sum += kWeights[i] * norm(spline_.evaluate_in_span(k, mid + half * kNodes[i]).first);
  }
  return half * sum;
}

double ArcLengthTable::arc_length(double u) const noexcept {
  u = std::clamp(u, u_.front(), u_.back());
  const size_t i = std::min<size_t>(
    static_cast<size_t>(std::upper_bound(u_.begin(), u_.end(), u) - u_.begin()) - 1,
    u_.size() - 2);
  return s_[i] + integrate(span_of(i), u_[i], u);
}

double ArcLengthTable::parameter_at(double s) const noexcept {
  s = std::clamp(s, 0.0, length());
  const size_t i = std::min<size_t>(
    static_cast<size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin()) - 1,
    s_.size() - 2);
  const double ds = s_[i + 1] - s_[i];
  if (ds <= 0.0) {
    return u_[i];
  }
  const size_t k = span_of(i);
  double lo = u_[i];
  double hi = u_[i + 1];
  double u = lo + (hi - lo) * (s - s_[i]) / ds;
  const double tolerance = 1e-13 * std::max(1.0, length());
  for (int it = 0; it < kMaxIterations; ++it) {
    const double f = s_[i] + integrate(k, u_[i], u) - s;
    if (std::abs(f) <= tolerance) {
      break;
    }
    (f > 0.0 ? hi : lo) = u;
    const double speed = norm(spline_.evaluate_in_span(k, u).first);
    double next = speed > 0.0 ? u - f / speed : lo - 1.0;
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);  // Newton left the bracket (or C' = 0): bisect instead
    }
    if (next == u) {
      break;
    }
    u = next;
  }
  return u;
}

}  // namespace airpath::planning
