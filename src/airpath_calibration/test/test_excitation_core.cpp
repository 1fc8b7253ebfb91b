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
    EXPECT_LE(std::abs(u.v_m_s - prev.v_m_s) / dt, c.linear_decel_m_s2 + 1e-6) << t;
    EXPECT_LE(std::abs(u.w_rad_s - prev.w_rad_s) / dt, c.angular_decel_rad_s2 + 1e-6) << t;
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

}  // namespace
}  // namespace airpath::calibration
