// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>

#include "airpath_kobuki/odometry_core.hpp"
#include "airpath_kobuki/sim_core.hpp"
#include "test_helpers.hpp"

using namespace airpath::kobuki;        // NOLINT
using namespace airpath::kobuki::test;  // NOLINT

namespace {

constexpr int64_t kMs = 1'000'000;
constexpr double kPi = 3.14159265358979323846;

/// A quiet robot (no gyro noise or drift) unless a test asks for them.
SimKobukiCore::Config quiet() {
  SimKobukiCore::Config c;
  c.gyro_noise_deg_s = 0.0;
  c.gyro_bias_walk_deg_s_per_sqrt_s = 0.0;
  return c;
}

Feedback decode_packet(const std::vector<uint8_t>& packet) {
  PacketFinder finder;
  Feedback f;
  int n = 0;
  finder.feed(packet, [&](std::span<const uint8_t> p) {
    decode_feedback(p, f, finder.counts());
    ++n;
  });
  EXPECT_EQ(n, 1);
  EXPECT_EQ(finder.counts().errors(), 0u);
  return f;
}

/// Streams 'bc' every 20 ms from 'from_ms' until 'to_ms' (exclusive), stepping the model.
void drive(SimKobukiCore& sim, BaseControl bc, int from_ms, int to_ms) {
  for (int t = from_ms; t < to_ms; t += 20) {
    sim.receive(encode_command(bc), t * kMs);
    sim.step((t + 20) * kMs);
  }
}

void idle(SimKobukiCore& sim, int from_ms, int to_ms) {
  for (int t = from_ms; t < to_ms; t += 20) sim.step((t + 20) * kMs);
}

}  // namespace

TEST(SimKobukiCore, streams_len_77_packets_with_every_streamed_subpayload) {
  SimKobukiCore sim(quiet(), 0);
  const auto p1 = sim.step(20 * kMs);
  const auto p2 = sim.step(40 * kMs);
  ASSERT_EQ(p1.size(), 81u);
  EXPECT_EQ(p1[2], 0x4D);
  const Feedback f1 = decode_packet(p1);
  const Feedback f2 = decode_packet(p2);
  EXPECT_TRUE(f1.basic && f1.docking_ir && f1.inertial && f1.cliff && f1.current &&
              f1.raw_gyro && f1.gpi);
  EXPECT_EQ(f1.raw_gyro->count, 2);
  EXPECT_FALSE(f1.firmware_version.has_value());
  EXPECT_EQ(f2.basic->timestamp_ms - f1.basic->timestamp_ms, 20);
  EXPECT_EQ(static_cast<uint8_t>(f2.raw_gyro->frame_id - f1.raw_gyro->frame_id), 1);
  EXPECT_EQ(f1.basic->battery_dv, 162);
}

TEST(SimKobukiCore, answers_requests_in_the_next_packet_only) {
  SimKobukiCore::Config c = quiet();
  c.firmware_version = {1, 1, 4, false};
  SimKobukiCore sim(c, 0);
  sim.receive(encode_command(RequestExtra{}), 5 * kMs);
  const Feedback f = decode_packet(sim.step(20 * kMs));
  EXPECT_EQ(f.hardware_version->to_string(), "1.0.4");
  EXPECT_EQ(f.firmware_version->to_string(), "1.1.4");
  EXPECT_EQ(f.unique_id->to_string(), "97713968-842422349-1361404194");
  EXPECT_FALSE(decode_packet(sim.step(40 * kMs)).firmware_version.has_value());
  // Gains: the factory ones, then the user's after a SetControllerGain.
  sim.receive(encode_command(GetControllerGain{}), 45 * kMs);
  EXPECT_EQ(decode_packet(sim.step(60 * kMs)).controller_info,
            (ControllerInfo{0, 100000, 100, 2000}));
  sim.receive(encode_command(SetControllerGain{1, 1, 2, 3}), 65 * kMs);
  sim.receive(encode_command(GetControllerGain{}), 66 * kMs);
  EXPECT_EQ(decode_packet(sim.step(80 * kMs)).controller_info, (ControllerInfo{1, 1, 2, 3}));
  EXPECT_EQ(sim.requests(), 3u);
}

TEST(SimKobukiCore, nothing_moves_before_the_actuator_latency) {
  SimKobukiCore sim(quiet(), 0);
  sim.receive(encode_command(BaseControl{200, 0}), 0);
  sim.advance(99 * kMs);
  EXPECT_EQ(sim.truth().v_m_s, 0.0);
  EXPECT_EQ(sim.active_command(), (BaseControl{}));
  sim.advance(110 * kMs);
  EXPECT_GT(sim.truth().v_m_s, 0.0);
  EXPECT_EQ(sim.active_command(), (BaseControl{200, 0}));
}

TEST(SimKobukiCore, speed_ramps_at_the_acceleration_limit_and_lags_first_order) {
  SimKobukiCore::Config c = quiet();
  c.latency_s = 0.0;
  c.wheel_lag_s = 0.0;
  SimKobukiCore sim(c, 0);
  sim.receive(encode_command(BaseControl{400, 0}), 0);
  sim.advance(500 * kMs);
  // 0.5 m/s^2 for 0.5 s: 0.25 m/s.
  EXPECT_NEAR(sim.truth().v_m_s, 0.25, 1e-3);
  // No ramp, lag 0.1 s: after one time constant 1 - 1/e = 63.2 % of the step.
  c.limits = {0, 0, 0, 0};
  c.wheel_lag_s = 0.1;
  SimKobukiCore lagged(c, 0);
  lagged.receive(encode_command(BaseControl{400, 0}), 0);
  lagged.advance(100 * kMs);
  EXPECT_NEAR(lagged.truth().v_m_s, 0.4 * (1 - std::exp(-1.0)), 2e-3);
}

TEST(SimKobukiCore, straight_run_covers_the_distance_the_limits_predict) {
  SimKobukiCore sim(quiet(), 0);
  // 0.2 m/s for 2 s, then zero; latency and lag keep the integral, the ramps change it:
  // 0.2 * 2 - 0.2^2 / (2 * 0.5) + 0.2^2 / (2 * 0.6) = 0.4 - 0.04 + 0.0333 = 0.39333 m.
  drive(sim, BaseControl{200, 0}, 0, 2000);
  drive(sim, BaseControl{0, 0}, 2000, 3500);
  EXPECT_NEAR(sim.commanded_distance_m(), 0.4, 1e-9);
  EXPECT_NEAR(sim.commanded_time_s(), 2.0, 1e-9);
  EXPECT_NEAR(sim.truth().distance_m, 0.4 - 0.04 + 0.04 / 1.2, 5e-4);
  EXPECT_NEAR(sim.truth().x_m, sim.truth().distance_m, 1e-9);
  EXPECT_NEAR(sim.truth().y_m, 0.0, 1e-12);
  EXPECT_NEAR(sim.truth().v_m_s, 0.0, 1e-9);
}

TEST(SimKobukiCore, arc_command_turns_at_the_firmware_rate) {
  SimKobukiCore::Config c = quiet();
  c.limits = {0, 0, 0, 0};
  c.wheel_lag_s = 0.0;
  SimKobukiCore sim(c, 0);
  // (0.2, 0.5) -> (257, 400) -> wheels 142 / 257 mm/s: v = 0.1995 m/s, w = 0.115 / 0.23 = 0.5.
  drive(sim, base_control_from_velocity(0.2, 0.5), 0, 1000);
  EXPECT_NEAR(sim.truth().v_m_s, 0.1995, 1e-9);
  EXPECT_NEAR(sim.truth().w_rad_s, 0.5, 1e-9);
}

TEST(SimKobukiCore, encoders_count_wheel_travel_in_whole_ticks_and_wrap) {
  SimKobukiCore::Config c = quiet();
  c.initial_left_ticks = 65000;
  c.initial_right_ticks = 100;
  SimKobukiCore sim(c, 0);
  drive(sim, BaseControl{200, 0}, 0, 3000);
  drive(sim, BaseControl{0, 0}, 3000, 4000);
  const Feedback f = decode_packet(sim.step(4020 * kMs));
  const double travel = sim.truth().distance_m;
  const auto ticks = static_cast<int64_t>(std::floor(travel * kTicksPerM));
  EXPECT_EQ(f.basic->left_encoder, static_cast<uint16_t>(65000 + ticks));
  EXPECT_EQ(f.basic->right_encoder, static_cast<uint16_t>(100 + ticks));
  EXPECT_LT(f.basic->left_encoder, 65000);  // wrapped past 65535
}

TEST(SimKobukiCore, odometry_of_its_own_packets_matches_the_truth) {
  SimKobukiCore::Config c = quiet();
  c.gyro_initial_angle_deg = 123.0;
  c.initial_left_ticks = 65400;
  SimKobukiCore sim(c, 0);
  OdometryCore odo;
  auto feed = [&](const std::vector<uint8_t>& packet) {
    const Feedback f = decode_packet(packet);
    odo.update(*f.basic, f.inertial);
  };
  for (int t = 0; t < 4000; t += 20) {
    sim.receive(encode_command(base_control_from_velocity(t < 3000 ? 0.25 : 0.0, 0.6)), t * kMs);
    feed(sim.step((t + 20) * kMs));
  }
  const SimTruth& s = sim.truth();
  EXPECT_NEAR(odo.estimate().distance_m, s.distance_m, 2e-3);
  EXPECT_NEAR(odo.estimate().x_m, s.x_m, 5e-3);
  EXPECT_NEAR(odo.estimate().y_m, s.y_m, 5e-3);
  EXPECT_NEAR(wrap_angle(odo.estimate().yaw_rad - s.yaw_rad), 0.0, 2e-3);
}

TEST(SimKobukiCore, spin_in_place_turns_at_one_radian_per_second) {
  SimKobukiCore::Config c = quiet();
  c.limits = {0, 0, 0, 0};
  c.wheel_lag_s = 0.0;
  c.latency_s = 0.0;
  SimKobukiCore sim(c, 0);
  drive(sim, base_control_from_velocity(0.0, 1.0), 0, 1500);
  EXPECT_NEAR(sim.truth().yaw_travel_rad, 1.5, 1e-6);
  EXPECT_NEAR(std::hypot(sim.truth().x_m, sim.truth().y_m), 0.0, 1e-9);
  const Feedback f = decode_packet(sim.step(1500 * kMs));
  // 1.5 rad = 85.94 deg; rate 57.30 deg/s.
  EXPECT_NEAR(f.inertial->angle_cdeg, 8594, 1);
  EXPECT_NEAR(f.inertial->angle_rate_cdeg_s, 5730, 1);
  // Raw gyro z in 0.00875 deg/s digits: 57.2958 / 0.00875 = 6548.
  EXPECT_NEAR(f.raw_gyro->samples[0][2], 6548, 1);
}

TEST(SimKobukiCore, gyro_bias_drifts_the_heading_of_a_robot_at_rest) {
  SimKobukiCore::Config c = quiet();
  c.gyro_bias_deg_s = 0.1;
  SimKobukiCore sim(c, 0);
  idle(sim, 0, 10000);
  const Feedback f = decode_packet(sim.step(10000 * kMs));
  EXPECT_NEAR(f.inertial->angle_cdeg, 100, 1);  // 0.1 deg/s * 10 s = 1 deg
  EXPECT_EQ(sim.truth().yaw_rad, 0.0);
  // White noise: the rate readings scatter with the configured sigma.
  c = quiet();
  c.gyro_noise_deg_s = 0.5;
  SimKobukiCore noisy(c, 0);
  double sum2 = 0.0;
  const int n = 2000;
  for (int k = 1; k <= n; ++k) {
    const double r = decode_packet(noisy.step(k * 20 * kMs)).inertial->angle_rate_cdeg_s / 100.0;
    sum2 += r * r;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.5, 0.05);
}

TEST(SimKobukiCore, keeps_the_last_command_unless_the_watchdog_is_on) {
  SimKobukiCore holding(quiet(), 0);
  holding.receive(encode_command(BaseControl{100, 0}), 0);
  idle(holding, 0, 3000);
  EXPECT_NEAR(holding.truth().v_m_s, 0.1, 1e-6);
  EXPECT_EQ(holding.watchdog_stops(), 0u);

  SimKobukiCore::Config c = quiet();
  c.watchdog_s = 0.5;
  SimKobukiCore guarded(c, 0);
  guarded.receive(encode_command(BaseControl{100, 0}), 0);
  idle(guarded, 0, 3000);
  EXPECT_NEAR(guarded.truth().v_m_s, 0.0, 1e-9);
  EXPECT_EQ(guarded.watchdog_stops(), 1u);
  // Less than 0.5 s + ramps of motion: 0.1 * (0.5 - 0.1 latency) + ... < 0.05 m.
  EXPECT_LT(guarded.truth().distance_m, 0.05);
}

TEST(SimKobukiCore, slip_moves_the_ground_less_than_the_wheels) {
  SimKobukiCore::Config c = quiet();
  c.slip_fraction = 0.1;
  SimKobukiCore sim(c, 0);
  drive(sim, BaseControl{200, 0}, 0, 2000);
  drive(sim, BaseControl{0, 0}, 2000, 3000);
  // The encoders (wheel travel) say 1/0.9 of the ground distance.
  const double wheels = (0.4 - 0.04 + 0.04 / 1.2);
  EXPECT_NEAR(sim.truth().distance_m, 0.9 * wheels, 1e-3);
}

TEST(SimKobukiCore, wheels_saturate_at_the_maximum_speed) {
  SimKobukiCore::Config c = quiet();
  c.limits = {0, 0, 0, 0};
  SimKobukiCore sim(c, 0);
  drive(sim, BaseControl{1000, 0}, 0, 1000);
  EXPECT_NEAR(sim.truth().v_m_s, 0.7, 1e-9);
}

TEST(SimKobukiCore, drops_command_packets_with_a_bad_checksum) {
  SimKobukiCore sim(quiet(), 0);
  auto bad = encode_command(BaseControl{200, 0});
  bad.back() ^= 0xFF;
  sim.receive(bad, 0);
  idle(sim, 0, 1000);
  EXPECT_EQ(sim.truth().distance_m, 0.0);
  EXPECT_EQ(sim.counts().checksum_errors, 1u);
  EXPECT_EQ(sim.base_controls(), 0u);
}

TEST(SimKobukiCore, reports_the_configured_start_pose_in_map) {
  SimKobukiCore::Config c = quiet();
  c.x_m = 1.0;
  c.y_m = -2.0;
  c.yaw_rad = kPi / 2;
  c.limits = {0, 0, 0, 0};
  c.wheel_lag_s = 0.0;
  SimKobukiCore sim(c, 0);
  drive(sim, BaseControl{100, 0}, 0, 1100);
  // 1 s at 0.1 m/s (after 0.1 s latency) along +y.
  EXPECT_NEAR(sim.truth().x_m, 1.0, 1e-9);
  EXPECT_NEAR(sim.truth().y_m, -2.0 + 0.1, 1e-6);
}
