// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>

#include "airpath_calibration/calibration_core.hpp"

namespace airpath::calibration {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Excitation, stays_within_the_limits_and_the_room) {
  const Excitation ex({});
  const auto& c = ex.config();
  double x = 0.0, y = 0.0, yaw = 0.0, reach = 0.0;
  Twist prev;
  const double dt = 0.001;
  double turned = 0.0;
  for (double t = 0.0; t < ex.duration_s() + 0.5; t += dt) {
    const Twist u = ex.command(t);
    // Ramps at accel_fraction of the limits: neither the driver's nor the firmware's limiter
    // changes the commands.
    const double f = c.accel_fraction + 1e-6;
    const bool v_up = std::abs(u.v_m_s) > std::abs(prev.v_m_s);
    const bool w_up = std::abs(u.w_rad_s) > std::abs(prev.w_rad_s);
    EXPECT_LE(std::abs(u.v_m_s - prev.v_m_s) / dt,
              f * (v_up ? c.limits.linear_accel_m_s2 : c.limits.linear_decel_m_s2)) << t;
    EXPECT_LE(std::abs(u.w_rad_s - prev.w_rad_s) / dt,
              f * (w_up ? c.limits.angular_accel_rad_s2 : c.limits.angular_decel_rad_s2)) << t;
    EXPECT_LE(std::abs(u.v_m_s) + 0.115 * std::abs(u.w_rad_s), 0.7) << t;
    // Pure spins or pure straight runs.
    EXPECT_TRUE(u.v_m_s == 0.0 || u.w_rad_s == 0.0) << t;
    x += u.v_m_s * std::cos(yaw) * dt;
    y += u.v_m_s * std::sin(yaw) * dt;
    yaw += u.w_rad_s * dt;
    turned += std::abs(u.w_rad_s) * dt;
    reach = std::max(reach, std::hypot(x, y));
    prev = u;
  }
  EXPECT_LE(reach, ex.reach_m() + 1e-3);
  EXPECT_NEAR(std::hypot(x, y), 0.0, 1e-3);  // back at the start
  EXPECT_GT(turned, 4.0 * 2.0 * kPi);         // spins both ways, and the rate steps
  EXPECT_LE(ex.driving_s(), 60.0);
  EXPECT_EQ(ex.command(ex.duration_s()).w_rad_s, 0.0);
}

TEST(Excitation, alternates_rests_and_motions) {
  const Excitation ex({});
  const auto& p = ex.phases();
  ASSERT_GE(p.size(), 3u);
  EXPECT_EQ(p.front().kind, PhaseKind::kRest);
  EXPECT_EQ(p.back().kind, PhaseKind::kRest);
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i].kind == PhaseKind::kRest, i % 2 == 0) << i;
    if (i > 0) {
      EXPECT_DOUBLE_EQ(p[i].start_s, p[i - 1].end_s);
    }
  }
  EXPECT_DOUBLE_EQ(p.back().end_s, ex.duration_s());
}

TEST(Excitation, bad_settings_name_the_field) {
  Excitation::Config c;
  c.spin_rate_rad_s = 10.0;
  try {
    Excitation ex(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("spin_rate_rad_s"), std::string::npos);
  }
}

constexpr int64_t kMs = 1'000'000;

/// A run fed fresh odometry and mocap every 20 ms up to 't_ms' (ticks turning by 'ticks_per_step'
/// once driving), the rigid body at 'x_m'.
struct Feed {
  Feed() : run(Excitation(Excitation::Config{}), CalibrationRun::Settings{}, 0) {}
  CalibrationRun run;
  int64_t now_ms = 0;
  uint16_t ticks = 0;
  Twist last;
  void until(int64_t t_ms, int ticks_per_step = 5, double x_m = 0.0, bool mocap = true) {
    for (; now_ms < t_ms && run.stage() != CalibrationRun::Stage::kFailed &&
           run.stage() != CalibrationRun::Stage::kDone;
         now_ms += 20) {
      const int64_t now = now_ms * kMs;
      if (run.stage() == CalibrationRun::Stage::kDriving) {
        ticks = static_cast<uint16_t>(ticks + ticks_per_step);
      }
      run.on_odometry({now, ticks, ticks, 0.0, 0.0}, now);
      if (mocap) {
        run.on_mocap({now, x_m, 0.0, 0.0}, now);
      }
      last = run.tick(now);
    }
  }
};

TEST(CalibrationRun, drives_the_excitation_once_both_streams_are_fresh_and_records_it) {
  Feed f;
  f.run.on_safety("");
  f.until(60);
  EXPECT_EQ(f.run.stage(), CalibrationRun::Stage::kDriving);
  f.until(3000);
  EXPECT_EQ(f.run.stage(), CalibrationRun::Stage::kDriving);
  EXPECT_GT(std::abs(f.last.w_rad_s), 0.0);  // spinning 3 s in
  f.until(static_cast<int64_t>((f.run.excitation().duration_s() + 1.0) * 1e3));
  EXPECT_EQ(f.run.stage(), CalibrationRun::Stage::kDone);
  EXPECT_EQ(f.last.v_m_s, 0.0);
  EXPECT_EQ(f.last.w_rad_s, 0.0);
  const Recording& r = f.run.recording();
  EXPECT_NEAR(static_cast<double>(r.commands.size()),
              (f.run.excitation().duration_s() + 0.2) / 0.02, 2.0);
  EXPECT_GT(r.odometry.size(), 2000u);
}

TEST(CalibrationRun, nothing_arrives_fails_after_wait_s_naming_what_is_missing) {
  Feed f;
  f.until(11'000, 5, 0.0, false);  // odometry only
  EXPECT_EQ(f.run.stage(), CalibrationRun::Stage::kFailed);
  EXPECT_NE(f.run.error().find("no tracked pose of rigid body 1"), std::string::npos)
    << f.run.error();
}

TEST(CalibrationRun, a_lost_rigid_body_a_bumper_or_held_wheels_stop_it) {
  Feed lost;
  lost.until(1000);
  lost.until(1400, 5, 0.0, false);
  EXPECT_EQ(lost.run.stage(), CalibrationRun::Stage::kFailed);
  EXPECT_NE(lost.run.error().find("not tracked"), std::string::npos) << lost.run.error();
  EXPECT_EQ(lost.last.w_rad_s, 0.0);

  Feed bumped;
  bumped.until(2500);
  bumped.run.on_safety("bumper pressed");
  bumped.until(2600);
  EXPECT_EQ(bumped.run.error(), "bumper pressed");

  Feed held;
  held.until(4000, 0);
  EXPECT_EQ(held.run.stage(), CalibrationRun::Stage::kFailed);
  EXPECT_NE(held.run.error().find("the wheels did not turn"), std::string::npos);
}

TEST(CalibrationRun, leaving_the_room_stops_it_and_a_small_room_is_refused) {
  Feed f;
  f.until(1000);
  f.until(1100, 5, 0.4);  // 0.4 m away: the body would cross the side of a 1 m square
  EXPECT_EQ(f.run.stage(), CalibrationRun::Stage::kFailed);
  EXPECT_NE(f.run.error().find("left the free square"), std::string::npos) << f.run.error();
  EXPECT_THROW(CalibrationRun(Excitation({}), {0.8, 10.0, 0.3, 1}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace airpath::calibration
