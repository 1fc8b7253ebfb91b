// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_PLANNING__SPLINE_CORE_HPP_
#define AIRPATH_PLANNING__SPLINE_CORE_HPP_

#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace airpath::planning {

/// A point or vector in the plane (units and frame are the caller's: px, m).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend bool operator==(Vec2 a, Vec2 b) = default;
};

/// Euclidean length (plain sqrt: std::hypot's overflow care costs ~20 ns and coordinates here
/// are far from 1e150).
inline double norm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }
/// z component of the cross product a x b.
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

/// How the data points are spread over the spline parameter (the knot spacing).
enum class Parametrisation {
  kUniform,      ///< u_k = k: the seed's choice; dense, slow parts of a gesture overshoot
  kChord,        ///< u_k - u_{k-1} = |D_k - D_{k-1}|
  kCentripetal,  ///< u_k - u_{k-1} = |D_k - D_{k-1}|^(1/2) (Lee 1989)
};

/// The default: chord length. On gestures drawn at uneven speed it keeps the largest minimum
/// radius of curvature of the three (no near-cusps), which is what limits the robot's speed;
/// test_spline.cpp (Parametrisation, chord_is_default_because_...) shows it.
inline constexpr Parametrisation kDefaultParametrisation = Parametrisation::kChord;

/// "uniform", "chord" or "centripetal".
std::string_view to_string(Parametrisation p);
/// Parses to_string()'s names; throws std::invalid_argument listing them.
Parametrisation parse_parametrisation(std::string_view text);

/// Input a spline cannot be built from: fewer than two distinct points, or a non-finite value.
class SplineInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Position and first and second derivative with respect to the spline parameter u.
struct SplineSample {
  Vec2 position;
  Vec2 first;
  Vec2 second;
};

/// Signed curvature (x'y'' - y'x'') / |C'|^3, positive for a left turn; 0 where C' = 0.
double curvature(const SplineSample& s);

/// Cubic B-spline through data points D_0..D_n with natural ends (zero second derivative).
///
/// Knots are clamped: [u_0 x4, u_1, ..., u_{n-1}, u_n x4], where u_k is the parameter of D_k,
/// so there are n+3 control points P_0..P_{n+2} with P_0 = D_0 and P_{n+2} = D_n. The others
/// come from one O(n) tridiagonal solve (Thomas algorithm, two right-hand sides) of
///   natural start      (2h1+h2) P_1 - h1 P_2 = (h1+h2) D_0
///   interpolation      N_k(u_k) P_k + N_{k+1}(u_k) P_{k+1} + N_{k+2}(u_k) P_{k+2} = D_k
///   natural end        (2g1+g2) P_{n+1} - g1 P_n = (g1+g2) D_n
/// with h1, h2 the first two spans and g1, g2 the last two. With uniform knots these are the
/// rows 3/2, -1/2 | 1/4, 7/12, 1/6 | 1/6, 2/3, 1/6 | ... | -1/2, 3/2 of
/// ../shared/reference/control_spline_vision.md §2.3 (the far end with the corrected sign),
/// and the curve equals the natural cubic spline through (k, D_k).
///
/// Evaluation is de Boor's algorithm on the span's four control points and, for the
/// derivatives, on the derivative splines' control points. Parameters outside [u_0, u_n] are
/// clamped to it.
class CubicBSpline {
 public:
  /// Interpolates 'points' (at least two distinct, all finite). Consecutive repeated points are
  /// merged into one (their chord would be zero); merged_indices() lists the dropped ones.
  /// Two distinct points give the straight segment between them.
  /// Throws SplineInputError naming the offending point.
  static CubicBSpline interpolate(std::span<const Vec2> points,
                                  Parametrisation parametrisation = kDefaultParametrisation);

  Parametrisation parametrisation() const noexcept { return parametrisation_; }
  /// n: the number of polynomial pieces (kept data points minus one).
  size_t segment_count() const noexcept { return data_.size() - 1; }
  /// The kept data points D_0..D_n.
  const std::vector<Vec2>& data_points() const noexcept { return data_; }
  /// Indices (in the input of interpolate()) of the points merged into their predecessor.
  const std::vector<size_t>& merged_indices() const noexcept { return merged_; }
  /// The data parameters u_0..u_n (u_0 = 0).
  std::span<const double> parameters() const noexcept {
    return {knots_.data() + 3, data_.size()};
  }
  /// The n+7 knots.
  const std::vector<double>& knots() const noexcept { return knots_; }
  /// The n+3 control points.
  const std::vector<Vec2>& control_points() const noexcept { return control_; }
  double start_parameter() const noexcept { return knots_.front(); }
  double end_parameter() const noexcept { return knots_.back(); }

  /// Index k of the knot span [t_k, t_{k+1}) holding 'u' (3 <= k <= n+2; u_n is in the last).
  size_t span(double u) const noexcept;
  /// C(u) by de Boor's algorithm.
  Vec2 position(double u) const noexcept;
  /// C(u), C'(u), C''(u).
  SplineSample evaluate(double u) const noexcept;
  /// Like evaluate() with the span already known (for sweeps over sorted parameters): the
  /// polynomial of span 'k' at 'u', not clamped (at u = t_k it gives the span's left end, so
  /// span k-1 at the same u gives the left limit).
  SplineSample evaluate_in_span(size_t k, double u) const noexcept;
  /// C at every parameter of 'u' into 'out' (same size; throws std::invalid_argument otherwise).
  /// Sorted parameters cost one span step each instead of a binary search.
  void positions(std::span<const double> u, std::span<Vec2> out) const;
  /// Signed curvature at 'u', 1/unit of the data.
  double curvature(double u) const noexcept { return planning::curvature(evaluate(u)); }

 private:
  CubicBSpline() = default;
  double clamp(double u) const noexcept;

  Parametrisation parametrisation_ = kDefaultParametrisation;
  std::vector<Vec2> data_;
  std::vector<size_t> merged_;
  std::vector<double> knots_;
  std::vector<Vec2> control_;
};

}  // namespace airpath::planning

#endif  // AIRPATH_PLANNING__SPLINE_CORE_HPP_
