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

}  // namespace

void TrajectoryLimits::validate() const {
  require_positive(v_max_m_s, "v_max_m_s");
  require_positive(w_max_rad_s, "w_max_rad_s");
  require_positive(a_lat_max_m_s2, "a_lat_max_m_s2");
  require_positive(a_accel_m_s2, "a_accel_m_s2");
  require_positive(a_decel_m_s2, "a_decel_m_s2");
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

std::vector<TrajectorySample> time_parametrise(std::span<const PathSample> path,
                                               const TrajectoryLimits& limits) {
  if (path.size() < 2) {
    throw std::invalid_argument("a trajectory needs at least 2 path samples, got " +
                                std::to_string(path.size()));
  }
  const size_t last = path.size() - 1;
  std::vector<double> v(path.size());
  for (size_t i = 1; i < last; ++i) {
    v[i] = speed_limit(path[i].kappa_1_m, limits);
  }
  v[0] = 0.0;
  v[last] = 0.0;
  for (size_t i = 1; i <= last; ++i) {
    const double ds = path[i].s_m - path[i - 1].s_m;
    v[i] = std::min(v[i], std::sqrt(v[i - 1] * v[i - 1] + 2.0 * limits.a_accel_m_s2 * ds));
  }
  for (size_t i = last; i-- > 0;) {
    const double ds = path[i + 1].s_m - path[i].s_m;
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * limits.a_decel_m_s2 * ds));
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
        const double a = limits.a_accel_m_s2;
        const double d = limits.a_decel_m_s2;
        const double v_peak = std::sqrt(2.0 * ds * a * d / (a + d));
        t += v_peak / a + v_peak / d;
      }
    }
  }
  return out;
}

}  // namespace airpath::planning
