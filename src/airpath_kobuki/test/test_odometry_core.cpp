// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>

#include "airpath_kobuki/odometry_core.hpp"

using namespace airpath::kobuki;  // NOLINT

namespace {

constexpr double kPi = 3.14159265358979323846;

BasicSensorData sample(uint16_t stamp_ms, uint16_t left, uint16_t right) {
  BasicSensorData b;
  b.timestamp_ms = stamp_ms;
  b.left_encoder = left;
  b.right_encoder = right;
  return b;
}

Inertial gyro(double heading_deg, double rate_deg_s = 0.0) {
  Inertial i;
  i.angle_cdeg = static_cast<int16_t>(std::lround(heading_deg * 100.0));
  i.angle_rate_cdeg_s = static_cast<int16_t>(std::lround(rate_deg_s * 100.0));
  return i;
}

}  // namespace

TEST(OdometryCore, first_sample_only_primes) {
  OdometryCore odo;
  const auto& e = odo.update(sample(1000, 12345, 54321), gyro(30.0));
  EXPECT_EQ(e.x_m, 0.0);
  EXPECT_EQ(e.yaw_rad, 0.0);  // the first gyro reading is the offset
  EXPECT_EQ(e.updates, 0u);
}

TEST(OdometryCore, encoder_wrap_forwards_counts_as_a_small_step) {
  OdometryCore odo(OdometryCore::Config{kWheelBaseM, kTickToM, false});
  odo.update(sample(0, 65530, 65530), std::nullopt);
  // 65530 -> 4 is +10 ticks, not -65526.
  const auto& e = odo.update(sample(20, 4, 4), std::nullopt);
  EXPECT_NEAR(e.x_m, 10 * kTickToM, 1e-12);
  EXPECT_NEAR(e.v_m_s, 10 * kTickToM / 0.020, 1e-9);
  EXPECT_NEAR(e.yaw_rad, 0.0, 1e-12);
}

TEST(OdometryCore, encoder_wrap_backwards_counts_as_a_small_step_back) {
  OdometryCore odo(OdometryCore::Config{kWheelBaseM, kTickToM, false});
  odo.update(sample(0, 3, 3), std::nullopt);
  // 3 -> 65533 is -6 ticks.
  const auto& e = odo.update(sample(20, 65533, 65533), std::nullopt);
  EXPECT_NEAR(e.x_m, -6 * kTickToM, 1e-12);
  EXPECT_NEAR(e.left_wheel_m_s, -6 * kTickToM / 0.020, 1e-9);
  // The firmware stamp wraps too: 65530 -> 10 is 16 ms.
  OdometryCore odo2;
  odo2.update(sample(65530, 0, 0), std::nullopt);
  EXPECT_NEAR(odo2.update(sample(10, 16, 16), std::nullopt).v_m_s, 16 * kTickToM / 0.016, 1e-9);
}

TEST(OdometryCore, straight_line_gives_the_distance_across_many_wraps) {
  OdometryCore odo;
  // 0.2 m/s for 60 s at 50 Hz: 12 m = 140693 ticks, more than two u16 wraps.
  const double ticks_per_step = 0.2 * 0.02 / kTickToM;  // 46.9 ticks per 20 ms
  double travel = 0.0;
  uint16_t stamp = 0;
  odo.update(sample(stamp, 0, 0), gyro(0.0));
  for (int k = 1; k <= 3000; ++k) {
    travel += ticks_per_step;
    stamp = static_cast<uint16_t>(stamp + 20);
    const auto t = static_cast<uint16_t>(static_cast<int64_t>(std::floor(travel)));
    odo.update(sample(stamp, t, t), gyro(0.0));
  }
  const auto& e = odo.estimate();
  // Quantised to whole ticks: within one tick (8.5e-5 m) of 12 m.
  EXPECT_NEAR(e.x_m, 12.0, kTickToM);
  EXPECT_NEAR(e.y_m, 0.0, 1e-9);
  EXPECT_NEAR(e.distance_m, 12.0, kTickToM);
  EXPECT_NEAR(e.v_m_s, 0.2, 0.005);  // one tick per 20 ms is 8.5e-5 / 0.02 = 0.0043 m/s
}

TEST(OdometryCore, spin_in_place_turns_without_moving_by_encoders_and_by_gyro) {
  // Wheels +-0.115 m/s: w = 0.23 / 0.23 = 1 rad/s; 2 pi rad takes 6.283 s = 314.2 steps.
  for (const bool use_gyro : {false, true}) {
    OdometryCore odo(OdometryCore::Config{kWheelBaseM, kTickToM, use_gyro});
    const double ticks_per_step = 0.115 * 0.02 / kTickToM;
    double travel = 0.0;
    double heading_deg = 17.0;  // an arbitrary gyro start: it becomes the offset
    uint16_t stamp = 500;
    odo.update(sample(stamp, 0, 0), gyro(heading_deg, 57.2958));
    const int steps = 157;  // 3.14 s: half a turn
    for (int k = 1; k <= steps; ++k) {
      travel += ticks_per_step;
      heading_deg += 57.2957795 * 0.02;
      stamp = static_cast<uint16_t>(stamp + 20);
      const auto fwd = static_cast<int64_t>(std::floor(travel));
      odo.update(sample(stamp, static_cast<uint16_t>(-fwd), static_cast<uint16_t>(fwd)),
                 gyro(heading_deg > 180.0 ? heading_deg - 360.0 : heading_deg, 57.2958));
    }
    const auto& e = odo.estimate();
    // 157 * 0.02 s * 1 rad/s = 3.14 rad.
    EXPECT_NEAR(std::abs(e.yaw_rad), 3.14, 0.002) << "gyro " << use_gyro;
    EXPECT_NEAR(std::hypot(e.x_m, e.y_m), 0.0, 1e-9) << "gyro " << use_gyro;
    EXPECT_NEAR(e.w_rad_s, 1.0, use_gyro ? 1e-4 : 0.05);  // one tick per step is 0.037 rad/s
    EXPECT_NEAR(e.v_m_s, 0.0, 1e-9);
  }
}

TEST(OdometryCore, quarter_circle_ends_where_geometry_says) {
  // Arc of radius 0.5 m at 0.2 m/s: w = 0.4 rad/s; a quarter turn takes pi/2 / 0.4 = 3.927 s.
  OdometryCore odo(OdometryCore::Config{kWheelBaseM, kTickToM, false});
  const double r = 0.5, v = 0.2, w = v / r, dt = 0.02;
  const double vl = v - w * kWheelBaseM / 2, vr = v + w * kWheelBaseM / 2;
  double tl = 0.0, tr = 0.0;
  uint16_t stamp = 0;
  odo.update(sample(0, 0, 0), std::nullopt);
  const int steps = static_cast<int>(std::lround(kPi / 2 / w / dt));
  for (int k = 1; k <= steps; ++k) {
    tl += vl * dt / kTickToM;
    tr += vr * dt / kTickToM;
    stamp = static_cast<uint16_t>(stamp + 20);
    odo.update(sample(stamp, static_cast<uint16_t>(static_cast<int64_t>(tl)),
                      static_cast<uint16_t>(static_cast<int64_t>(tr))),
               std::nullopt);
  }
  const double yaw = steps * dt * w;
  const auto& e = odo.estimate();
  // End of the arc: (r sin(yaw), r (1 - cos(yaw))) = (0.5, 0.5) for a quarter turn.
  EXPECT_NEAR(e.yaw_rad, yaw, 2e-3);
  EXPECT_NEAR(e.x_m, r * std::sin(yaw), 2e-3);
  EXPECT_NEAR(e.y_m, r * (1 - std::cos(yaw)), 2e-3);
}

TEST(OdometryCore, restart_continues_the_pose_without_a_jump) {
  OdometryCore odo;
  odo.update(sample(0, 1000, 1000), gyro(10.0));
  odo.update(sample(20, 2000, 2000), gyro(40.0));  // 1000 ticks ahead, heading 30 deg
  const OdometryEstimate before = odo.estimate();
  EXPECT_NEAR(before.yaw_rad, 30.0 * kPi / 180.0, 1e-3);
  // A power-cycled robot: counters and gyro angle start over.
  odo.restart();
  odo.update(sample(7, 0, 0), gyro(-5.0));
  EXPECT_DOUBLE_EQ(odo.estimate().x_m, before.x_m);
  EXPECT_NEAR(odo.estimate().yaw_rad, before.yaw_rad, 1e-9);
  odo.update(sample(27, 100, 100), gyro(-5.0));
  EXPECT_GT(odo.estimate().x_m, before.x_m);
  EXPECT_NEAR(odo.estimate().yaw_rad, before.yaw_rad, 1e-9);
}

TEST(OdometryCore, unchanged_stamp_keeps_the_previous_rates) {
  OdometryCore odo(OdometryCore::Config{kWheelBaseM, kTickToM, false});
  odo.update(sample(0, 0, 0), std::nullopt);
  const double v = odo.update(sample(20, 100, 100), std::nullopt).v_m_s;
  EXPECT_GT(v, 0.0);
  EXPECT_DOUBLE_EQ(odo.update(sample(20, 150, 150), std::nullopt).v_m_s, v);
}

TEST(OdometryCore, wrap_angle_maps_to_minus_pi_pi) {
  EXPECT_NEAR(wrap_angle(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(7.0), 7.0 - 2 * kPi, 1e-12);
}

TEST(OdometryCore, wheel_scales_scale_each_wheels_travel) {
  OdometryCore::Config c{kWheelBaseM, kTickToM, false};
  c.left_wheel_scale = 1.02;
  c.right_wheel_scale = 0.99;
  OdometryCore odo(c);
  odo.update(sample(0, 0, 0), std::nullopt);
  const auto& e = odo.update(sample(20, 1000, 1000), std::nullopt);
  const double enc = 1000 * kTickToM;  // 0.0853 m on both encoders
  EXPECT_NEAR(e.left_wheel_m_s, 1.02 * enc / 0.02, 1e-12);
  EXPECT_NEAR(e.right_wheel_m_s, 0.99 * enc / 0.02, 1e-12);
  // Centre (1.02 + 0.99) / 2 = 1.005 e; the encoder heading (0.99 - 1.02) e / b = -0.0111 rad.
  EXPECT_NEAR(e.distance_m, 1.005 * enc, 1e-12);
  EXPECT_NEAR(e.yaw_rad, -0.03 * enc / kWheelBaseM, 1e-12);
  EXPECT_NEAR(e.w_rad_s, -0.03 * enc / kWheelBaseM / 0.02, 1e-9);
}

TEST(OdometryCore, gyro_scale_divides_angle_increments_and_rates_across_the_wrap) {
  // A gyro that over-reads by 2 %: one and a half true turns at 1 rad/s read 1.02 times as
  // far, wrapped to +-180 deg by the robot. The calibrated heading follows the truth, the
  // nominal one follows the reading.
  OdometryCore::Config c;
  c.gyro_scale = 1.02;
  OdometryCore calibrated(c);
  OdometryCore nominal;
  const double start_deg = -170.0;  // an arbitrary first reading: it becomes the offset
  auto reading = [&](double true_deg) {
    const double r = std::remainder(start_deg + 1.02 * true_deg, 360.0);
    return gyro(r, 1.02 * 57.2957795);
  };
  double raw_first = 0.0;
  for (int k = 0; k <= 471; ++k) {  // 471 * 0.02 s = 9.42 rad = 1.5 turns
    const double true_deg = k * 0.02 * 57.2957795;
    const Inertial g = reading(true_deg);
    const auto stamp = static_cast<uint16_t>(20 * k);
    calibrated.update(sample(stamp, 0, 0), g);
    const auto& n = nominal.update(sample(stamp, 0, 0), g);
    const double raw = g.angle_cdeg * (kPi / 18000.0);
    if (k == 0) raw_first = raw;
    // The default keeps the plain difference to the first reading, bit for bit.
    ASSERT_EQ(n.gyro_heading_rad, wrap_angle(raw - raw_first)) << k;
    ASSERT_NEAR(wrap_angle(calibrated.estimate().gyro_heading_rad - true_deg * kPi / 180.0), 0.0,
                2e-4) << k;
  }
  const double truth = 471 * 0.02;
  EXPECT_NEAR(wrap_angle(calibrated.estimate().yaw_rad - truth), 0.0, 2e-4);
  // The nominal heading is 2 % of 9.42 rad = 0.188 rad ahead.
  EXPECT_NEAR(wrap_angle(nominal.estimate().yaw_rad - truth), 0.02 * truth, 2e-4);
  EXPECT_NEAR(calibrated.estimate().gyro_rate_rad_s, 1.0, 2e-4);  // 0.01 deg/s quantisation
  EXPECT_NEAR(nominal.estimate().w_rad_s, 1.02, 2e-4);
  // A reconnect keeps the calibrated heading going from where it was.
  const double before = calibrated.estimate().yaw_rad;
  calibrated.restart();
  calibrated.update(sample(7, 0, 0), gyro(42.0));
  EXPECT_NEAR(calibrated.estimate().yaw_rad, before, 1e-9);
  calibrated.update(sample(27, 0, 0), gyro(42.0 + 10.2));
  EXPECT_NEAR(calibrated.estimate().yaw_rad, wrap_angle(before + 10.0 * kPi / 180.0), 1e-9);
}
