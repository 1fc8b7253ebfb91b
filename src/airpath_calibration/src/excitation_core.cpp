// Copyright 2026 airpath developers. Apache-2.0.
#include <cmath>
#include <stdexcept>
#include <string>

#include "airpath_calibration/calibration_core.hpp"
#include "airpath_kobuki/protocol_core.hpp"

namespace airpath::calibration {
namespace {

constexpr double kPi = 3.14159265358979323846;

void check(bool ok, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument(what);
  }
}

bool in(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

}  // namespace

void Excitation::Config::validate() const {
  check(in(spin_rate_rad_s, 0.3, 3.0), "spin_rate_rad_s must be 0.3..3 rad/s");
  check(in(spin_turns, 0.5, 5.0), "spin_turns must be 0.5..5");
  check(in(straight_m, 0.05, 2.0), "straight_m must be 0.05..2 m");
  check(in(straight_speed_m_s, 0.05, 0.7), "straight_speed_m_s must be 0.05..0.7 m/s");
  check(straight_pairs >= 1 && straight_pairs <= 5, "straight_pairs must be 1..5");
  check(in(step_low_rad_s, 0.1, 3.0) && in(step_high_rad_s, step_low_rad_s + 0.1, 3.0),
        "step_low_rad_s and step_high_rad_s must be 0.1..3 rad/s, high above low");
  check(in(step_hold_s, 0.2, 5.0), "step_hold_s must be 0.2..5 s");
  check(in(first_rest_s, 1.0, 10.0), "first_rest_s must be 1..10 s");
  check(in(rest_s, 0.5, 10.0), "rest_s must be 0.5..10 s");
  check(in(accel_fraction, 0.1, 1.0), "accel_fraction must be 0.1..1");
  check(in(limits.linear_accel_m_s2, 0.05, 5.0) && in(limits.linear_decel_m_s2, 0.05, 5.0) &&
          in(limits.angular_accel_rad_s2, 0.5, 20.0) &&
          in(limits.angular_decel_rad_s2, 0.5, 20.0),
        "the acceleration limits must be positive (0.05..5 m/s^2, 0.5..20 rad/s^2)");
}

Excitation::Excitation(const Config& config) : config_(config) {
  config_.validate();
  const double f = config_.accel_fraction;
  const double la = f * config_.limits.linear_accel_m_s2;
  const double ld = f * config_.limits.linear_decel_m_s2;
  const double aa = f * config_.limits.angular_accel_rad_s2;
  const double ad = f * config_.limits.angular_decel_rad_s2;
  const double turn = 2.0 * kPi * config_.spin_turns;
  add_rest(config_.first_rest_s);
  add_move(PhaseKind::kSpin, 1.0, turn, config_.spin_rate_rad_s, aa, ad);
  add_move(PhaseKind::kSpin, -1.0, turn, config_.spin_rate_rad_s, aa, ad);
  for (int i = 0; i < config_.straight_pairs; ++i) {
    add_move(PhaseKind::kStraight, 1.0, config_.straight_m, config_.straight_speed_m_s, la, ld);
    add_move(PhaseKind::kStraight, -1.0, config_.straight_m, config_.straight_speed_m_s, la, ld);
  }
  add_steps(1.0);
  add_steps(-1.0);
}

void Excitation::add_rest(double duration_s) {
  phases_.push_back({PhaseKind::kRest, duration_s_, duration_s_ + duration_s, 1.0});
  duration_s_ += duration_s;
}

void Excitation::add_move(PhaseKind kind, double sign, double amount, double cruise,
                          double accel, double decel) {
  // Trapezoid (or triangle when short) covering 'amount' from rest to rest.
  double peak = cruise;
  if (0.5 * peak * peak * (1.0 / accel + 1.0 / decel) > amount) {
    peak = std::sqrt(2.0 * amount / (1.0 / accel + 1.0 / decel));
  }
  const double t_up = peak / accel;
  const double t_down = peak / decel;
  const double t_cruise = (amount - 0.5 * peak * peak * (1.0 / accel + 1.0 / decel)) / peak;
  Profile p{duration_s_, {0.0, t_up, t_up + t_cruise, t_up + t_cruise + t_down},
            {0.0, sign * peak, sign * peak, 0.0}, kind == PhaseKind::kSpin};
  const double length = p.knots_s.back();
  phases_.push_back({kind, duration_s_, duration_s_ + length, sign});
  profiles_.push_back(std::move(p));
  duration_s_ += length;
  driving_s_ += length;
  add_rest(config_.rest_s);
}

void Excitation::add_steps(double sign) {
  const double lo = config_.step_low_rad_s;
  const double hi = config_.step_high_rad_s;
  const double a = config_.accel_fraction * config_.limits.angular_accel_rad_s2;
  const double d = config_.accel_fraction * config_.limits.angular_decel_rad_s2;
  const double hold = config_.step_hold_s;
  Profile p{duration_s_, {}, {}, true};
  double t = 0.0;
  auto knot = [&](double dt, double value) {
    t += dt;
    p.knots_s.push_back(t);
    p.values.push_back(sign * value);
  };
  knot(0.0, 0.0);
  knot(lo / a, lo);
  knot(hold, lo);
  knot((hi - lo) / a, hi);
  knot(hold, hi);
  knot((hi - lo) / d, lo);
  knot(hold, lo);
  knot(lo / d, 0.0);
  phases_.push_back({PhaseKind::kSpin, duration_s_, duration_s_ + t, sign});
  profiles_.push_back(std::move(p));
  duration_s_ += t;
  driving_s_ += t;
  add_rest(config_.rest_s);
}

double Excitation::room_needed_m() const noexcept {
  return 2.0 * (reach_m() + kobuki::kRobotRadiusM);
}

Twist Excitation::command(double t_s) const {
  for (const Profile& p : profiles_) {
    const double x = t_s - p.start_s;
    if (x < 0.0 || x >= p.knots_s.back()) {
      continue;
    }
    for (size_t i = 1; i < p.knots_s.size(); ++i) {
      if (x < p.knots_s[i]) {
        const double span = p.knots_s[i] - p.knots_s[i - 1];
        const double f = span > 0.0 ? (x - p.knots_s[i - 1]) / span : 1.0;
        const double value = p.values[i - 1] + f * (p.values[i] - p.values[i - 1]);
        return p.angular ? Twist{0.0, value} : Twist{value, 0.0};
      }
    }
  }
  return {};
}

}  // namespace airpath::calibration
