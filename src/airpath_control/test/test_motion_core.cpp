// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "airpath_control/motion_core.hpp"

using airpath::control::ActuatorModel;
using airpath::control::clamp_speed;
using airpath::control::CommandLimiter;
using airpath::control::MotionLimits;
using airpath::control::MotionPredictor;
using airpath::control::Pose2;
using airpath::control::Twist;
using airpath::control::wrap_angle;

namespace {
constexpr int64_t kS = 1'000'000'000;
}

TEST(WrapAngle, maps_into_minus_pi_exclusive_to_pi) {
  EXPECT_NEAR(wrap_angle(3.0 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5), -0.5, 1e-15);
  EXPECT_NEAR(wrap_angle(2.0 * std::numbers::pi + 0.25), 0.25, 1e-12);
}

TEST(ClampSpeed, scales_v_and_w_together_to_keep_the_curvature) {
  const MotionLimits limits;
  // v = 1.4, w = 1: the wheel limit binds, 0.7 / (1.4 + 0.115) = 0.462.
  const Twist t = clamp_speed({1.4, 1.0}, limits);
  EXPECT_NEAR(t.w_rad_s / t.v_m_s, 1.0 / 1.4, 1e-12);
  EXPECT_NEAR(std::abs(t.v_m_s) + std::abs(t.w_rad_s) * 0.115, 0.7, 1e-12);
  // A pure spin at 5 rad/s: w_max = pi binds (pi * 0.115 = 0.36 m/s on the wheels is fine).
  const Twist spin = clamp_speed({0.0, -5.0}, limits);
  EXPECT_NEAR(spin.w_rad_s, -std::numbers::pi, 1e-12);
  EXPECT_EQ(spin.v_m_s, 0.0);
  EXPECT_EQ(clamp_speed({0.2, 0.1}, limits), (Twist{0.2, 0.1}));
  EXPECT_EQ(clamp_speed({NAN, 0.1}, limits), Twist{});
}

TEST(CommandLimiter, ramps_at_the_firmware_acceleration_limits) {
  CommandLimiter limiter;
  // +0.5 m/s^2 and +3.5 rad/s^2 over 20 ms: 0.01 m/s and 0.07 rad/s per tick.
  Twist t = limiter.step({0.3, 1.0}, 0.02);
  EXPECT_NEAR(t.v_m_s, 0.01, 1e-12);
  EXPECT_NEAR(t.w_rad_s, 0.07, 1e-12);
  for (int i = 0; i < 100; ++i) {
    t = limiter.step({0.3, 1.0}, 0.02);
  }
  EXPECT_EQ(t, (Twist{0.3, 1.0}));
  // Braking at -0.6 m/s^2 and -4.2 rad/s^2: 0.012 and 0.084 per tick.
  t = limiter.step({}, 0.02);
  EXPECT_NEAR(t.v_m_s, 0.288, 1e-12);
  EXPECT_NEAR(t.w_rad_s, 0.916, 1e-12);
}

TEST(MotionPredictor, steady_command_moves_the_pose_by_v_times_the_horizon) {
  MotionPredictor p;
  p.record(0, {0.2, 0.0});
  const Pose2 q = p.predict({1.0, 2.0, 0.0}, 2 * kS, 2 * kS + kS / 10);
  EXPECT_NEAR(q.x_m, 1.0 + 0.2 * 0.1, 1e-9);  // 0.2 m/s for 0.1 s
  EXPECT_NEAR(q.y_m, 2.0, 1e-12);
}

TEST(MotionPredictor, a_command_just_sent_acts_only_after_the_dead_time) {
  MotionPredictor p;
  p.record(0, {});
  p.record(kS, {0.3, 0.0});
  const Pose2 within = p.predict({}, kS, kS + kS / 10);
  EXPECT_NEAR(within.x_m, 0.0, 1e-12);  // still the zero command for 0.1 s
  const Pose2 after = p.predict({}, kS, kS + kS / 5);
  // 0.1 s of motion at most 0.5 m/s^2 from rest: below 0.5 * 0.5 * 0.1^2 = 2.5 mm.
  EXPECT_GT(after.x_m, 0.0);
  EXPECT_LT(after.x_m, 0.0025);
}

TEST(MotionPredictor, stopping_pose_adds_dead_time_braking_and_lag) {
  MotionPredictor p;
  p.record(0, {0.3, 0.0});
  const Pose2 rest = p.stopping_pose({}, 2 * kS, 2 * kS);
  // 0.3 * 0.1 (dead time) + 0.3^2 / (2 * 0.6) (braking) + 0.3 * 0.04 (lag delays the ramp)
  // = 0.030 + 0.075 + 0.012 = 0.117 m.
  EXPECT_NEAR(rest.x_m, 0.117, 0.001);
  EXPECT_FALSE(p.at_rest(2 * kS));
  p.record(2 * kS, {});
  EXPECT_FALSE(p.at_rest(2 * kS + kS / 10));
  EXPECT_TRUE(p.at_rest(3 * kS));
}

TEST(MotionPredictor, turning_command_follows_the_arc) {
  ActuatorModel m;
  m.lag_s = 0.0;
  MotionPredictor p(m);
  p.record(0, {0.5, 1.0});  // radius 0.5 m
  const Pose2 q = p.predict({}, kS, kS + kS / 2);
  // Half a second on the arc: yaw 0.5 rad, chord 2 r sin(0.25) at angle 0.25.
  EXPECT_NEAR(q.yaw_rad, 0.5, 1e-9);
  EXPECT_NEAR(q.x_m, 0.5 * std::sin(0.5), 1e-6);
  EXPECT_NEAR(q.y_m, 0.5 * (1.0 - std::cos(0.5)), 1e-6);
}
