// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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

// ---- a robot that differs from the nominal model (kobuki.md §9) ----

TEST(SimKobukiCore, a_larger_left_wheel_travels_further_than_its_encoder_and_curves) {
  SimKobukiCore::Config c = quiet();
  c.left_wheel_scale = 1.01;
  c.initial_left_ticks = 1000;
  c.initial_right_ticks = 1000;
  SimKobukiCore sim(c, 0);
  drive(sim, BaseControl{200, 0}, 0, 2000);
  drive(sim, BaseControl{0, 0}, 2000, 3000);
  const Feedback f = decode_packet(sim.step(3020 * kMs));
  // The encoders count the same wheel travel e on both sides (whole ticks).
  EXPECT_EQ(f.basic->left_encoder, f.basic->right_encoder);
  const double e = (f.basic->left_encoder - 1000) * kTickToM;
  EXPECT_GT(e, 0.39);
  // Ground: left 1.01 e, right e; centre (1.01 + 1) / 2 e = 1.005 e (one tick of quantisation).
  EXPECT_NEAR(sim.truth().distance_m, 1.005 * e, 1.005 * kTickToM);
  // yaw = (right - left) / b = -0.01 e / 0.23: clockwise, about -0.0171 rad for e = 0.393 m.
  EXPECT_NEAR(sim.truth().yaw_travel_rad, -0.01 * e / kWheelBaseM, 0.01 * kTickToM / kWheelBaseM);
  EXPECT_LT(sim.truth().y_m, -1e-3);  // curves right: y ~ yaw / 2 * distance = -3.4 mm
  EXPECT_NEAR(sim.commanded_yaw_rad(), 0.0, 1e-12);
}

TEST(SimKobukiCore, a_wider_true_track_turns_less_than_commanded) {
  SimKobukiCore::Config c = quiet();
  c.limits = {0, 0, 0, 0};
  c.wheel_lag_s = 0.0;
  c.latency_s = 0.0;
  c.wheel_base_m = 0.235;
  SimKobukiCore sim(c, 0);
  drive(sim, base_control_from_velocity(0.0, 1.0), 0, 1500);
  // The firmware turns (0, 1 rad/s) into wheels -+115 mm/s with its 230 mm base, which over a
  // 235 mm track is 0.230 / 0.235 rad/s: 1.5 s * 230 / 235 = 1.4681 rad.
  EXPECT_NEAR(sim.commanded_yaw_rad(), 1.5, 1e-9);
  EXPECT_NEAR(sim.truth().yaw_travel_rad, 1.5 * 0.230 / 0.235, 1e-6);
  // The gyro sees the true turn.
  const Feedback f = decode_packet(sim.step(1500 * kMs));
  EXPECT_NEAR(f.inertial->angle_cdeg, 1.5 * 0.230 / 0.235 * 18000.0 / kPi, 1);
}

TEST(SimKobukiCore, jittered_dead_times_stay_in_bounds_and_in_order) {
  SimKobukiCore::Config c = quiet();
  c.latency_s = 0.1;
  c.latency_jitter_s = 0.05;
  c.seed = 7;
  SimKobukiCore sim(c, 0);
  // Command k (speed k mm/s) at 20 k ms; the first 1 ms instant it is active tells its delay.
  const int n = 100;
  int16_t last_active = 0;
  int seen = 0;
  double min_delay = 1.0, max_delay = 0.0;
  for (int ms = 0; ms < 20 * n + 200; ++ms) {
    if (ms % 20 == 0 && ms / 20 < n) {
      sim.receive(encode_command(BaseControl{static_cast<int16_t>(ms / 20 + 1), 0}), ms * kMs);
    }
    sim.advance((ms + 1) * kMs);
    const int16_t k = sim.active_command().speed_mm_s;
    ASSERT_GE(k, last_active) << "an older command overtook a newer one at " << ms << " ms";
    if (k != last_active) {
      // Effective time in [t + 0.05, t + 0.15]: it acts from the first sub-step starting at or
      // after it, which starts at 'ms'.
      const double delay = (ms - 20 * (k - 1)) * 1e-3;
      EXPECT_GE(delay, 0.05 - 1e-9) << "command " << k;
      EXPECT_LE(delay, 0.151 + 1e-9) << "command " << k;
      min_delay = std::min(min_delay, delay);
      max_delay = std::max(max_delay, delay);
      ++seen;
    }
    last_active = k;
  }
  EXPECT_EQ(last_active, n);
  EXPECT_GT(seen, 10);
  // The delays do scatter (without jitter every one is 0.100 s).
  std::printf("%d of %d commands seen, delays %.3f..%.3f s\n", seen, n, min_delay, max_delay);
  EXPECT_GT(max_delay - min_delay, 0.03);
}

TEST(SimKobukiCore, dead_band_holds_a_slow_wheel) {
  SimKobukiCore::Config c = quiet();
  c.dead_band_m_s = 0.05;
  c.initial_left_ticks = 1000;
  c.initial_right_ticks = 1000;
  SimKobukiCore sim(c, 0);
  // (200, 156): the firmware's inner (left) wheel is 200 * 41 / 271 = 30 mm/s, the outer 200.
  ASSERT_EQ(firmware_wheel_speeds(BaseControl{200, 156}).left_mm_s, 30);
  drive(sim, BaseControl{200, 156}, 0, 2000);
  const Feedback f = decode_packet(sim.step(2020 * kMs));
  EXPECT_EQ(f.basic->left_encoder, 1000);
  EXPECT_EQ(sim.truth().left_wheel_m_s, 0.0);
  EXPECT_NEAR(sim.truth().right_wheel_m_s, 0.2, 1e-6);
  // Without the dead band the left wheel turns 30 mm/s: 1.9 s after the dead time ~ 0.05 m.
  SimKobukiCore free_wheel(quiet(), 0);
  drive(free_wheel, BaseControl{200, 156}, 0, 2000);
  EXPECT_NEAR(free_wheel.truth().left_wheel_m_s, 0.03, 1e-6);
  // A straight command below the band moves nothing, though it was commanded.
  SimKobukiCore slow(c, 0);
  drive(slow, BaseControl{40, 0}, 0, 2000);
  EXPECT_EQ(slow.truth().distance_m, 0.0);
  EXPECT_NEAR(slow.commanded_distance_m(), 0.04 * 1.9, 1e-9);  // 40 mm/s after the 0.1 s dead time
}

TEST(SimKobukiCore, gyro_scale_over_reads_angle_rate_and_raw_samples) {
  SimKobukiCore::Config c = quiet();
  c.limits = {0, 0, 0, 0};
  c.wheel_lag_s = 0.0;
  c.latency_s = 0.0;
  c.gyro_scale = 1.02;
  SimKobukiCore sim(c, 0);
  drive(sim, base_control_from_velocity(0.0, 1.0), 0, 1500);
  const Feedback f = decode_packet(sim.step(1500 * kMs));
  EXPECT_NEAR(sim.truth().yaw_travel_rad, 1.5, 1e-6);  // the robot turns as commanded
  // 2 % more than in spin_in_place_turns_at_one_radian_per_second: 1.5 rad = 8594 -> 8766
  // cdeg, 1 rad/s = 5730 -> 5844 cdeg/s, 6548 -> 6679 digits of 0.00875 deg/s.
  const double deg = 180.0 / kPi;
  EXPECT_NEAR(f.inertial->angle_cdeg, 1.02 * 1.5 * deg * 100.0, 1);
  EXPECT_NEAR(f.inertial->angle_rate_cdeg_s, 1.02 * deg * 100.0, 1);
  EXPECT_NEAR(f.raw_gyro->samples[0][2], 1.02 * deg / kRawGyroDegSPerDigit, 1);
}

TEST(SimKobukiCore, odometry_with_the_matching_constants_recovers_the_truth) {
  SimKobukiCore::Config c = quiet();
  c.left_wheel_scale = 1.01;
  c.right_wheel_scale = 0.995;
  c.wheel_base_m = 0.235;
  c.gyro_scale = 1.02;
  c.gyro_initial_angle_deg = -150.0;
  SimKobukiCore sim(c, 0);
  // The driver's odometry, nominal and calibrated, with the gyro heading and with the encoders'.
  auto odometry = [&](bool calibrated, bool use_gyro) {
    OdometryCore::Config o{kWheelBaseM, kTickToM, use_gyro};
    if (calibrated) {
      o = {c.wheel_base_m, kTickToM, use_gyro, c.left_wheel_scale, c.right_wheel_scale,
           c.gyro_scale};
    }
    return OdometryCore(o);
  };
  OdometryCore odos[] = {odometry(false, true), odometry(false, false), odometry(true, true),
                         odometry(true, false)};
  // A left arc (0.15 m/s, 0.55 rad/s for 3 s: 1.65 rad, 0.45 m), 0.4 m straight, a stop.
  for (int t = 0; t < 6000; t += 20) {
    const Velocity cmd = t < 3000 ? Velocity{0.15, 0.55} : (t < 5000 ? Velocity{0.2, 0.0}
                                                                        : Velocity{});
    sim.receive(encode_command(base_control_from_velocity(cmd.v_m_s, cmd.w_rad_s)), t * kMs);
    const Feedback f = decode_packet(sim.step((t + 20) * kMs));
    for (OdometryCore& odo : odos) odo.update(*f.basic, f.inertial);
  }
  const SimTruth& s = sim.truth();
  auto position_error = [&](const OdometryCore& odo) {
    return std::hypot(odo.estimate().x_m - s.x_m, odo.estimate().y_m - s.y_m);
  };
  auto heading_error = [&](const OdometryCore& odo) {
    return std::abs(wrap_angle(odo.estimate().yaw_rad - s.yaw_rad));
  };
  for (int k = 0; k < 4; ++k) {
    std::printf("odometry %s %s: distance %+.5f m, position %.5f m, heading %.5f rad\n",
                k < 2 ? "nominal" : "calibrated", k % 2 == 0 ? "gyro" : "encoders",
                odos[k].estimate().distance_m - s.distance_m, position_error(odos[k]),
                heading_error(odos[k]));
  }
  for (int k = 2; k < 4; ++k) {
    // Within encoder and gyro quantisation (0.085 mm, 0.01 deg) of the truth.
    EXPECT_NEAR(odos[k].estimate().distance_m, s.distance_m, 2e-4) << k;
    EXPECT_LT(position_error(odos[k]), 5e-4) << k;
    EXPECT_LT(heading_error(odos[k]), 1e-3) << k;
  }
  // The nominal constants miss: the gyro reads 2 % more of the turns, the encoders' heading
  // sees 235 / 230 of them and the 0.25 % longer ground path is missing.
  for (int k = 0; k < 2; ++k) {
    EXPECT_GT(position_error(odos[k]), 1e-2) << k;
    EXPECT_GT(heading_error(odos[k]), 2e-2) << k;
  }
}

// The driver's command compensation with the calibrated constants makes the robot drive what is
// commanded; without it a robot with uneven wheels and a wider track turns less and curves.
TEST(SimKobukiCore, compensated_commands_drive_the_commanded_motion_on_a_calibrated_robot) {
  SimKobukiCore::Config c = quiet();
  c.left_wheel_scale = 1.01;
  c.right_wheel_scale = 0.99;
  c.wheel_base_m = 0.235;
  auto drive = [&](bool compensate) {
    SimKobukiCore sim(c, 0);
    DriverCore::Config dc;
    dc.odometry.left_wheel_scale = c.left_wheel_scale;
    dc.odometry.right_wheel_scale = c.right_wheel_scale;
    dc.odometry.wheel_base_m = c.wheel_base_m;
    dc.compensate_commands = compensate;
    DriverCore driver(dc);
    std::vector<uint8_t> tx = driver.connect(0);
    sim.receive(tx, 0);
    for (int t = 20; t <= 4000; t += 20) {
      const std::vector<uint8_t> packet = sim.step(t * kMs);
      tx.clear();
      driver.receive(packet, t * kMs, tx, [](const Feedback&) {});
      driver.command({0.15, 0.6}, t * kMs, tx);
      sim.receive(tx, t * kMs);
    }
    return sim.truth();
  };
  const SimTruth on = drive(true);
  const SimTruth off = drive(false);
  // Steady state after 4 s: within the firmware's 1 mm/s quantisation of the command.
  EXPECT_NEAR(on.v_m_s, 0.15, 0.002);
  EXPECT_NEAR(on.w_rad_s, 0.6, 0.01);
  EXPECT_GT(std::abs(off.w_rad_s - 0.6), 0.02);  // 230/235 and the uneven wheels: 4 % off
}
