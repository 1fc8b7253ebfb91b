// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_control/follow_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace airpath::control {

void TargetEstimator::add(Vec2 position, int64_t stamp_ns) {
  if (!std::isfinite(position.x) || !std::isfinite(position.y)) {
    return;
  }
  if (!samples_.empty() && stamp_ns <= samples_.back().t_ns) {
    return;
  }
  samples_.push_back({stamp_ns, position});
  while (samples_.size() > 2 && samples_.front().t_ns < stamp_ns - window_ns_) {
    samples_.pop_front();
  }
}

std::optional<int64_t> TargetEstimator::newest_ns() const {
  if (samples_.empty()) {
    return std::nullopt;
  }
  return samples_.back().t_ns;
}

std::optional<TargetEstimator::Estimate> TargetEstimator::at(int64_t t_ns) const {
  if (samples_.empty()) {
    return std::nullopt;
  }
  if (samples_.size() < 3) {
    return Estimate{samples_.back().p, {0.0, 0.0}};
  }
  // Least squares p = p0 + v (t - t_mean), per axis.
  const int64_t t0 = samples_.back().t_ns;
  double st = 0.0, sx = 0.0, sy = 0.0;
  for (const auto& s : samples_) {
    st += static_cast<double>(s.t_ns - t0) * 1e-9;
    sx += s.p.x;
    sy += s.p.y;
  }
  const double n = static_cast<double>(samples_.size());
  const double tm = st / n, xm = sx / n, ym = sy / n;
  double stt = 0.0, stx = 0.0, sty = 0.0;
  for (const auto& s : samples_) {
    const double dt = static_cast<double>(s.t_ns - t0) * 1e-9 - tm;
    stt += dt * dt;
    stx += dt * (s.p.x - xm);
    sty += dt * (s.p.y - ym);
  }
  const Vec2 v = stt > 1e-12 ? Vec2{stx / stt, sty / stt} : Vec2{0.0, 0.0};
  const double dt = static_cast<double>(t_ns - t0) * 1e-9 - tm;
  return Estimate{{xm + v.x * dt, ym + v.y * dt}, v};
}

void FollowParams::validate() const {
  const auto positive = [](double x, const char* name) {
    if (!std::isfinite(x) || x <= 0.0) {
      throw std::invalid_argument(std::string(name) + " must be a positive number");
    }
  };
  positive(standoff_m, "standoff_m");
  positive(k_distance_1_s, "follow_k_distance_1_s");
  positive(k_bearing_1_s, "follow_k_bearing_1_s");
  if (!std::isfinite(min_cos_bearing) || min_cos_bearing <= 0.0 || min_cos_bearing > 1.0) {
    throw std::invalid_argument("follow_min_cos_bearing must be in (0, 1]");
  }
}

Settings FollowParams::settings() const {
  return {{"standoff_m", number_text(standoff_m)},
          {"follow_k_distance_1_s", number_text(k_distance_1_s)},
          {"follow_k_bearing_1_s", number_text(k_bearing_1_s)},
          {"follow_min_cos_bearing", number_text(min_cos_bearing)}};
}

Twist follow_command(const Pose2& robot, Vec2 target, Vec2 target_velocity,
                     const FollowParams& p) {
  const double dx = target.x - robot.x_m;
  const double dy = target.y - robot.y_m;
  const double d = std::hypot(dx, dy);
  if (d < 1e-3) {
    return {};
  }
  const Vec2 er{dx / d, dy / d};
  const Vec2 en{-er.y, er.x};
  const double beta = wrap_angle(std::atan2(dy, dx) - robot.yaw_rad);
  const double u_r = target_velocity.x * er.x + target_velocity.y * er.y;
  const double u_n = target_velocity.x * en.x + target_velocity.y * en.y;
  const double cb = std::max(std::cos(beta), p.min_cos_bearing);
  // Facing away (|beta| > 90 deg): turn first, do not drive.
  const double v = std::cos(beta) > 0.0 ? (u_r + p.k_distance_1_s * (d - p.standoff_m)) / cb : 0.0;
  const double w = (u_n + v * std::sin(beta)) / d + p.k_bearing_1_s * beta;
  return {v, w};
}

}  // namespace airpath::control
