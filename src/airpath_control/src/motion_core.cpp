// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_control/motion_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace airpath::control {

double wrap_angle(double a) noexcept {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

void MotionLimits::validate() const {
  const auto positive = [](double x, const char* name) {
    if (!std::isfinite(x) || x <= 0.0) {
      throw std::invalid_argument(std::string(name) + " must be a positive number");
    }
  };
  positive(v_max_m_s, "v_max_m_s");
  positive(w_max_rad_s, "w_max_rad_s");
  positive(wheel_max_m_s, "wheel_max_m_s");
  positive(half_wheelbase_m, "half_wheelbase_m");
  positive(accel.linear_accel_m_s2, "a_accel_m_s2");
  positive(accel.linear_decel_m_s2, "a_decel_m_s2");
  positive(accel.angular_accel_rad_s2, "alpha_accel_rad_s2");
  positive(accel.angular_decel_rad_s2, "alpha_decel_rad_s2");
}

Twist clamp_speed(const Twist& t, const MotionLimits& limits) noexcept {
  if (!std::isfinite(t.v_m_s) || !std::isfinite(t.w_rad_s)) {
    return {};
  }
  double scale = 1.0;
  const double v = std::abs(t.v_m_s);
  const double w = std::abs(t.w_rad_s);
  if (v > limits.v_max_m_s) {
    scale = std::min(scale, limits.v_max_m_s / v);
  }
  if (w > limits.w_max_rad_s) {
    scale = std::min(scale, limits.w_max_rad_s / w);
  }
  const double wheel = v + w * limits.half_wheelbase_m;
  if (wheel > limits.wheel_max_m_s) {
    scale = std::min(scale, limits.wheel_max_m_s / wheel);
  }
  return {t.v_m_s * scale, t.w_rad_s * scale};
}

Twist CommandLimiter::step(const Twist& target, double dt_s) noexcept {
  const Twist t = clamp_speed(target, limits_);
  const auto& a = limits_.accel;
  current_.v_m_s =
    kobuki::limit_axis(current_.v_m_s, t.v_m_s, a.linear_accel_m_s2, a.linear_decel_m_s2, dt_s);
  current_.w_rad_s = kobuki::limit_axis(current_.w_rad_s, t.w_rad_s, a.angular_accel_rad_s2,
                                        a.angular_decel_rad_s2, dt_s);
  return current_;
}

namespace {
constexpr double kNsPerS = 1e9;
int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * kNsPerS)); }
}  // namespace

MotionPredictor::MotionPredictor(const ActuatorModel& model, double history_s)
: model_(model), history_ns_(to_ns(history_s)) {}

void MotionPredictor::record(int64_t t_ns, const Twist& command) {
  // A clock that went backwards (a new run on a simulated clock): start over.
  if (!history_.empty() && t_ns < history_.back().t_ns) {
    history_.clear();
  }
  history_.push_back({t_ns, command});
  // Keep one entry older than the window: it is the command in force at the window's start.
  while (history_.size() > 2 && history_[1].t_ns < t_ns - history_ns_) {
    history_.pop_front();
  }
}

Twist MotionPredictor::effective(const ActuatorModel& model, int64_t t_ns,
                                 int64_t zero_from_ns) const {
  const int64_t sent_ns = t_ns - to_ns(model.latency_s);
  if (sent_ns >= zero_from_ns || history_.empty() || sent_ns < history_.front().t_ns) {
    return {};
  }
  const auto it = std::upper_bound(history_.begin(), history_.end(), sent_ns,
                                   [](int64_t t, const Entry& e) { return t < e.t_ns; });
  return std::prev(it)->command;
}

Pose2 MotionPredictor::run(const ActuatorModel& model, const Pose2& pose, int64_t from_ns,
                           int64_t to_ns_end, int64_t zero_from_ns, bool to_rest,
                           Twist* velocity, std::span<const int64_t> sample_ns,
                           Pose2* samples) const {
  const int64_t latency_ns = to_ns(model.latency_s);
  // Start early enough that the lag has forgotten its initial state (7 time constants), but
  // not before the history: there the command of the oldest entry is taken as steady.
  const int64_t warmup_ns = to_ns(7.0 * model.lag_s) + to_ns(2.0 * model.step_s);
  int64_t t = from_ns - warmup_ns;
  if (!history_.empty()) {
    t = std::max(t, history_.front().t_ns + latency_ns);
  }
  t = std::min(t, from_ns);
  Twist limited = effective(model, t, zero_from_ns);
  size_t next_sample = 0;
  Twist driver = limited;
  Twist ground = limited;
  Pose2 p = pose;
  const int64_t step_ns = std::max<int64_t>(1000, to_ns(model.step_s));
  int64_t grid_ns = t + step_ns;
  // zero_from_ns is INT64_MAX for "never" (UBSan found the overflow): saturate.
  const int64_t rest_after_ns =
    zero_from_ns > std::numeric_limits<int64_t>::max() - latency_ns ? zero_from_ns
                                                                     : zero_from_ns + latency_ns;
  const int64_t cap_ns = std::max(from_ns, to_ns_end) + to_ns(5.0);
  for (;;) {
    if (!to_rest && t >= to_ns_end) {
      break;
    }
    if (to_rest && t >= std::max(from_ns, rest_after_ns) && limited == Twist{} &&
        driver == Twist{} &&
        std::abs(ground.v_m_s) < 1e-6 && std::abs(ground.w_rad_s) < 1e-5) {
      break;
    }
    if (t >= cap_ns) {
      break;
    }
    int64_t next = grid_ns;
    if (t < from_ns) {
      next = std::min(next, from_ns);
    }
    if (!to_rest) {
      next = std::min(next, to_ns_end);
    }
    // A sample time splits a step without moving the step grid: the same steps as predict().
    bool split = next_sample < sample_ns.size() && std::max(sample_ns[next_sample], t + 1) < next;
    if (split) {
      next = std::max(sample_ns[next_sample], t + 1);
    }
    if (!sample_ns.empty()) {
      // A replay scores candidate dead times 2 ms apart: each command takes effect exactly
      // 'latency' after it was sent, not at the next step (on average half a step later).
      const auto it = std::upper_bound(history_.begin(), history_.end(), t - latency_ns,
                                       [](int64_t v, const Entry& e) { return v < e.t_ns; });
      if (it != history_.end() && it->t_ns + latency_ns < next) {
        next = std::max(it->t_ns + latency_ns, t + 1);
        split = true;
      }
    }
    const double dt = static_cast<double>(next - t) / kNsPerS;
    const Twist c = effective(model, t, zero_from_ns);
    const auto& a = model.accel;
    // The driver's limiter (at its sends) and the firmware's in series: each follows the
    // staircase of the one before at the same rate, a few ms behind.
    driver.v_m_s =
      kobuki::limit_axis(driver.v_m_s, c.v_m_s, a.linear_accel_m_s2, a.linear_decel_m_s2, dt);
    driver.w_rad_s = kobuki::limit_axis(driver.w_rad_s, c.w_rad_s, a.angular_accel_rad_s2,
                                        a.angular_decel_rad_s2, dt);
    const Twist d = model.driver_limiter ? driver : c;
    limited.v_m_s =
      kobuki::limit_axis(limited.v_m_s, d.v_m_s, a.linear_accel_m_s2, a.linear_decel_m_s2, dt);
    limited.w_rad_s = kobuki::limit_axis(limited.w_rad_s, d.w_rad_s, a.angular_accel_rad_s2,
                                         a.angular_decel_rad_s2, dt);
    const Twist before = ground;
    const double k = model.lag_s > 0.0 ? 1.0 - std::exp(-dt / model.lag_s) : 1.0;
    ground.v_m_s += (limited.v_m_s - ground.v_m_s) * k;
    ground.w_rad_s += (limited.w_rad_s - ground.w_rad_s) * k;
    if (t >= from_ns) {
      const double v = 0.5 * (before.v_m_s + ground.v_m_s);
      const double w = 0.5 * (before.w_rad_s + ground.w_rad_s);
      const double mid = p.yaw_rad + 0.5 * w * dt;
      p.x_m += v * dt * std::cos(mid);
      p.y_m += v * dt * std::sin(mid);
      p.yaw_rad += w * dt;
    }
    t = next;
    if (!split) {
      grid_ns = t + step_ns;
    }
    while (next_sample < sample_ns.size() && sample_ns[next_sample] <= t) {
      samples[next_sample++] = p;
    }
  }
  p.yaw_rad = wrap_angle(p.yaw_rad);
  if (velocity != nullptr) {
    *velocity = ground;
  }
  return p;
}

Pose2 MotionPredictor::predict(const Pose2& pose, int64_t from_ns, int64_t to_ns_end) const {
  return run(model_, pose, from_ns, to_ns_end, std::numeric_limits<int64_t>::max(), false,
             nullptr);
}

Pose2 MotionPredictor::stopping_pose(const Pose2& pose, int64_t from_ns, int64_t now_ns) const {
  return run(model_, pose, from_ns, now_ns, now_ns + 1, true, nullptr);
}

bool MotionPredictor::at_rest(int64_t t_ns) const {
  // Every command since t - latency - 8 lag (and the one in force then) was zero.
  const int64_t since_ns = t_ns - to_ns(model_.latency_s + 8.0 * model_.lag_s);
  for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
    if (!(it->command == Twist{})) {
      return false;
    }
    if (it->t_ns <= since_ns) {
      return true;
    }
  }
  return true;
}

Twist MotionPredictor::velocity_at(int64_t t_ns) const {
  Twist v;
  (void)run(model_, Pose2{}, t_ns, t_ns, std::numeric_limits<int64_t>::max(), false, &v);
  return v;
}

void MotionPredictor::replay(const ActuatorModel& model, const Pose2& pose, int64_t from_ns,
                             std::span<const int64_t> times_ns, std::span<Pose2> out) const {
  if (times_ns.size() != out.size()) {
    throw std::invalid_argument("replay: as many output poses as times are needed");
  }
  if (times_ns.empty()) {
    return;
  }
  (void)run(model, pose, from_ns, times_ns.back(), std::numeric_limits<int64_t>::max(), false,
            nullptr, times_ns, out.data());
}

Twist MotionPredictor::command_spread(int64_t from_ns, int64_t to_ns_end) const {
  bool any = false;
  Twist lo;
  Twist hi;
  for (size_t i = 0; i < history_.size(); ++i) {
    // Entry i is in force from its time until the next entry's.
    const bool after_end = history_[i].t_ns > to_ns_end;
    const bool before_start = i + 1 < history_.size() && history_[i + 1].t_ns <= from_ns;
    if (after_end) {
      break;
    }
    if (before_start) {
      continue;
    }
    const Twist& c = history_[i].command;
    lo = any ? Twist{std::min(lo.v_m_s, c.v_m_s), std::min(lo.w_rad_s, c.w_rad_s)} : c;
    hi = any ? Twist{std::max(hi.v_m_s, c.v_m_s), std::max(hi.w_rad_s, c.w_rad_s)} : c;
    any = true;
  }
  return {hi.v_m_s - lo.v_m_s, hi.w_rad_s - lo.w_rad_s};
}

std::optional<int64_t> MotionPredictor::oldest_ns() const {
  if (history_.empty()) {
    return std::nullopt;
  }
  return history_.front().t_ns;
}

}  // namespace airpath::control
