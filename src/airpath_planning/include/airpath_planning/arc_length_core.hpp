// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_PLANNING__ARC_LENGTH_CORE_HPP_
#define AIRPATH_PLANNING__ARC_LENGTH_CORE_HPP_

#include <cstddef>
#include <vector>

#include "airpath_planning/spline_core.hpp"

namespace airpath::planning {

/// A spline with its arc-length function s(u) = integral of |C'| from u_0 to u, and the inverse.
///
/// s(u) is tabulated at 'subdivisions_per_span' equal parameter steps in every knot span, each
/// step integrated by 5-point Gauss-Legendre (exact for polynomial |C'|, e.g. a straight line
/// with chord parameters). The inverse brackets s* in the table, then runs Newton steps
/// u <- u - (s(u) - s*) / |C'(u)| with bisection as the fallback
/// (../shared/reference/control_spline_vision.md §2.6). The table keeps its own copy of the
/// spline so it can never refer to a destroyed one.
class ArcLengthTable {
 public:
  /// Throws std::invalid_argument if 'subdivisions_per_span' < 1.
  explicit ArcLengthTable(CubicBSpline spline, size_t subdivisions_per_span = 16);

  const CubicBSpline& spline() const noexcept { return spline_; }
  /// Total length, in the units of the data.
  double length() const noexcept { return s_.back(); }
  /// s(u); 'u' is clamped to the spline's parameter range.
  double arc_length(double u) const noexcept;
  /// u(s), the parameter at arc length 's' (clamped to [0, length()]).
  double parameter_at(double s) const noexcept;
  /// Number of table entries (subdivisions_per_span * segments + 1).
  size_t size() const noexcept { return s_.size(); }

 private:
  // Integral of |C'| over [a, b], a sub-interval of knot span 'k'.
  double integrate(size_t k, double a, double b) const noexcept;
  // Knot span of table interval 'i'.
  size_t span_of(size_t i) const noexcept { return i / per_span_ + 3; }

  CubicBSpline spline_;
  size_t per_span_;
  std::vector<double> u_;
  std::vector<double> s_;
};

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__ARC_LENGTH_CORE_HPP_
