// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_planning/trajectory_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace airpath::planning {
namespace {

void require_positive(double value, const char* name) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string(name) + " must be a positive number, got " +
                                std::to_string(value));
  }
}

// dkappa/ds at 'u' (1/m^2): C''' is constant on a knot span, the difference of C'' across it.
double curvature_rate(const CubicBSpline& spline, double u) {
  const SplineSample c = spline.evaluate(u);
  const double speed2 = c.first.x * c.first.x + c.first.y * c.first.y;
  if (!(speed2 > 0.0)) {
    return 0.0;  // a stationary parameter: curvature() is 0 there as well
  }
  const size_t k = spline.span(u);
  const double a = spline.knots()[k];
  const double b = spline.knots()[k + 1];
  const Vec2 third = (1.0 / (b - a)) * (spline.evaluate_in_span(k, b).second -
                                        spline.evaluate_in_span(k, a).second);
  const double speed = std::sqrt(speed2);
  const double dkappa_du = (cross(c.first, third) * speed2 -
                            3.0 * cross(c.first, c.second) *
                              (c.first.x * c.second.x + c.first.y * c.second.y)) /
                           (speed2 * speed2 * speed);
  return dkappa_du / speed;
}

// Share of the angular acceleration the profile gives each of its two terms.
double alpha_share(const TrajectoryLimits& l) {
  return 0.5 * l.curvature_margin * l.alpha_max_rad_s2;
}

}  // namespace

void TrajectoryLimits::validate() const {
  require_positive(v_max_m_s, "v_max_m_s");
  require_positive(w_max_rad_s, "w_max_rad_s");
  require_positive(a_lat_max_m_s2, "a_lat_max_m_s2");
  require_positive(a_accel_m_s2, "a_accel_m_s2");
  require_positive(a_decel_m_s2, "a_decel_m_s2");
  require_positive(wheel_max_m_s, "wheel_max_m_s");
  require_positive(wheel_base_m, "wheel_base_m");
  require_positive(alpha_max_rad_s2, "alpha_max_rad_s2");
  if (!(curvature_margin > 0.0 && curvature_margin <= 1.0)) {
    throw std::invalid_argument("curvature_margin must be in (0, 1], got " +
                                std::to_string(curvature_margin));
  }
}

std::vector<PathSample> resample_by_arc_length(const ArcLengthTable& table, double spacing_m) {
  if (!(std::isfinite(spacing_m) && spacing_m > 0.0)) {
    throw std::invalid_argument("arc-length spacing must be positive, got " +
                                std::to_string(spacing_m));
  }
  const double length = table.length();
  // The tiny shrink keeps a length of 1.0000000000001 x spacing from costing an extra step.
  const size_t steps =
    std::max<size_t>(2, static_cast<size_t>(std::ceil(length / spacing_m * (1.0 - 1e-12))));
  const double ds = length / static_cast<double>(steps);
  const CubicBSpline& spline = table.spline();
  std::vector<PathSample> out(steps + 1);
  for (size_t i = 0; i <= steps; ++i) {
    PathSample& p = out[i];
    p.s_m = i == steps ? length : ds * static_cast<double>(i);
    p.u = i == 0       ? spline.start_parameter()
          : i == steps ? spline.end_parameter()
                       : table.parameter_at(p.s_m);
    const SplineSample c = spline.evaluate(p.u);
    p.x_m = c.position.x;
    p.y_m = c.position.y;
    p.yaw_rad = std::atan2(c.first.y, c.first.x);
    p.kappa_1_m = curvature(c);
  }
  // Bounds over each step: for kappa (continuous) the largest of kBoundSubsteps + 1
  // evaluations plus the largest change between two of them (what a denser grid could still
  // find); for dkappa/ds the largest (it jumps at the knots, where C''' does: a jump is no
  // larger value in between).
  for (size_t i = 0; i < steps; ++i) {
    double k_max = 0.0, k_jump = 0.0, dk_max = 0.0, k_prev = 0.0;
    for (int j = 0; j <= kBoundSubsteps; ++j) {
      const double u = out[i].u + (out[i + 1].u - out[i].u) * j / kBoundSubsteps;
      const double k = spline.curvature(u);
      const double dk = curvature_rate(spline, u);
      if (j > 0) {
        k_jump = std::max(k_jump, std::abs(k - k_prev));
      }
      k_max = std::max(k_max, std::abs(k));
      dk_max = std::max(dk_max, std::abs(dk));
      k_prev = k;
    }
    out[i].kappa_bound_1_m = k_max + k_jump;
    out[i].dkappa_bound_1_m2 = dk_max;
  }
  return out;
}

double speed_limit(double kappa_1_m, const TrajectoryLimits& limits) {
  const double k = std::abs(kappa_1_m);
  if (k == 0.0) {
    return limits.v_max_m_s;
  }
  return std::min({limits.v_max_m_s, limits.curvature_margin * limits.w_max_rad_s / k,
                   std::sqrt(limits.a_lat_max_m_s2 / k)});
}

double profile_speed_limit(double kappa_1_m, double dkappa_1_m2,
                           const TrajectoryLimits& limits) {
  const double k = std::abs(kappa_1_m);
  const double dk = std::abs(dkappa_1_m2);
  double v = std::min(speed_limit(k, limits),
                      limits.wheel_max_m_s / (1.0 + 0.5 * limits.wheel_base_m * k));
  if (dk > 0.0) {
    v = std::min(v, std::sqrt(alpha_share(limits) / dk));
  }
  return v;
}

double turn_in_place_s(double turn_rad, const TrajectoryLimits& limits) {
  const double angle = std::abs(turn_rad);
  const double w = std::min(limits.curvature_margin * limits.w_max_rad_s,
                            limits.wheel_max_m_s / (0.5 * limits.wheel_base_m));
  const double alpha = limits.curvature_margin * limits.alpha_max_rad_s2;
  if (angle <= w * w / alpha) {
    return 2.0 * std::sqrt(angle / alpha);  // never reaches w: accelerate, then brake
  }
  return angle / w + w / alpha;
}

std::vector<TrajectorySample> time_parametrise(std::span<const PathSample> path,
                                               const TrajectoryLimits& limits) {
  if (path.size() < 2) {
    throw std::invalid_argument("a trajectory needs at least 2 path samples, got " +
                                std::to_string(path.size()));
  }
  const size_t last = path.size() - 1;
  // Curvature bound of step i (sample i to i + 1) and the acceleration cap it sets.
  auto kappa_of_step = [&](size_t i) {
    return std::max({std::abs(path[i].kappa_1_m), std::abs(path[i + 1].kappa_1_m),
                     path[i].kappa_bound_1_m});
  };
  auto accel_cap = [&](size_t i, double a) {
    const double k = kappa_of_step(i);
    return k > 0.0 ? std::min(a, alpha_share(limits) / k) : a;
  };
  std::vector<double> v(path.size());
  for (size_t i = 1; i < last; ++i) {
    v[i] = profile_speed_limit(std::max(kappa_of_step(i - 1), kappa_of_step(i)),
                               std::max(path[i - 1].dkappa_bound_1_m2,
                                        path[i].dkappa_bound_1_m2),
                               limits);
  }
  v[0] = 0.0;
  v[last] = 0.0;
  for (size_t i = 1; i <= last; ++i) {
    const double ds = path[i].s_m - path[i - 1].s_m;
    v[i] = std::min(v[i], std::sqrt(v[i - 1] * v[i - 1] +
                                    2.0 * accel_cap(i - 1, limits.a_accel_m_s2) * ds));
  }
  for (size_t i = last; i-- > 0;) {
    const double ds = path[i + 1].s_m - path[i].s_m;
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] +
                                    2.0 * accel_cap(i, limits.a_decel_m_s2) * ds));
  }

  std::vector<TrajectorySample> out(path.size());
  double t = 0.0;
  for (size_t i = 0; i <= last; ++i) {
    const PathSample& p = path[i];
    TrajectorySample& q = out[i];
    q.s_m = p.s_m;
    q.x_m = p.x_m;
    q.y_m = p.y_m;
    q.yaw_rad = p.yaw_rad;
    q.kappa_1_m = p.kappa_1_m;
    q.v_m_s = v[i];
    q.t_s = t;
    if (i < last) {
      const double ds = path[i + 1].s_m - p.s_m;
      q.a_m_s2 = (v[i + 1] * v[i + 1] - v[i] * v[i]) / (2.0 * ds);
      const double v_sum = v[i] + v[i + 1];
      if (v_sum > 0.0) {
        t += 2.0 * ds / v_sum;
      } else {
        // Rest to rest within one segment (a two-sample path): accelerate, then brake.
        const double a = accel_cap(i, limits.a_accel_m_s2);
        const double d = accel_cap(i, limits.a_decel_m_s2);
        const double v_peak = std::sqrt(2.0 * ds * a * d / (a + d));
        t += v_peak / a + v_peak / d;
      }
    }
  }
  return out;
}

}  // namespace airpath::planning
