// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "airpath_kobuki/driver_core.hpp"
#include "test_helpers.hpp"

using namespace airpath::kobuki;        // NOLINT
using namespace airpath::kobuki::test;  // NOLINT

namespace {

constexpr int64_t kMs = 1'000'000;

std::vector<Command> commands_in(const std::vector<uint8_t>& tx) {
  PacketFinder finder;
  std::vector<Command> out;
  finder.feed(tx, [&](std::span<const uint8_t> p) { decode_commands(p, out, finder.counts()); });
  EXPECT_EQ(finder.counts().errors(), 0u);
  return out;
}

std::vector<BaseControl> base_controls_in(const std::vector<uint8_t>& tx) {
  std::vector<BaseControl> out;
  for (const Command& c : commands_in(tx)) {
    if (const auto* bc = std::get_if<BaseControl>(&c)) out.push_back(*bc);
  }
  return out;
}

/// A driver connected to a simulated byte stream it can be fed packets on.
struct Rig {
  explicit Rig(DriverCore::Config c = {}) : core(c) {}
  DriverCore core;
  uint16_t stamp = 0;
  uint16_t ticks = 0;
  std::vector<uint8_t> tx;
  int feedbacks = 0;

  /// One streamed packet at 'now_ns' (optionally carrying a firmware version); returns tx.
  std::vector<uint8_t>& packet(int64_t now_ns, std::optional<Version> fw = std::nullopt,
                               uint8_t bumper = 0, uint8_t wheel_drop = 0) {
    Feedback f = streamed_feedback(stamp, ticks, ticks);
    f.basic->bumper = bumper;
    f.basic->wheel_drop = wheel_drop;
    if (fw) {
      f.firmware_version = fw;
      f.hardware_version = Version{1, 0, 4, false};
      f.unique_id = UniqueId{1, 2, 3};
    }
    stamp = static_cast<uint16_t>(stamp + 20);
    tx.clear();
    core.receive(encode_feedback(f), now_ns, tx, [this](const Feedback&) { ++feedbacks; });
    return tx;
  }
  /// Connected and past the version check at t = 0.
  void start() {
    // A zero command first (the robot may still hold a killed driver's last one), then the
    // version and unique id request.
    EXPECT_EQ(hex(core.connect(0)), "AA 55 06 01 04 00 00 00 00 03 AA 55 04 09 02 0B 00 04");
    packet(0, Version{1, 2, 0, false});
  }
};

}  // namespace

TEST(DriverCore, sends_only_zero_until_the_firmware_version_is_known) {
  Rig rig;
  rig.core.connect(0);
  std::vector<uint8_t> tx;
  rig.core.command({0.2, 0.0}, 0, tx);
  EXPECT_TRUE(tx.empty());  // not alive yet: nothing sent
  EXPECT_EQ(base_controls_in(rig.packet(20 * kMs)), (std::vector<BaseControl>{{0, 0}}));
  EXPECT_EQ(rig.core.fault(), "waiting for the firmware version");
  EXPECT_EQ(rig.feedbacks, 1);
  // The version arrives: from now on the command is followed.
  EXPECT_EQ(base_controls_in(rig.packet(40 * kMs, Version{1, 2, 0, false}))[0].speed_mm_s, 10);
  EXPECT_TRUE(rig.core.firmware_ok());
  EXPECT_EQ(rig.core.fault(), "");
  EXPECT_EQ(rig.core.unique_id()->to_string(), "1-2-3");
}

TEST(DriverCore, streams_one_base_control_after_every_feedback_packet) {
  Rig rig;
  rig.start();
  for (int k = 1; k <= 10; ++k) {
    EXPECT_EQ(base_controls_in(rig.packet(k * 20 * kMs)).size(), 1u) << "packet " << k;
  }
  EXPECT_EQ(rig.core.commands_sent(), 11u);
}

TEST(DriverCore, acceleration_limit_ramps_speed_at_half_a_metre_per_second_squared) {
  Rig rig;
  rig.start();  // the last command went out at t = 0
  std::vector<uint8_t> tx;
  rig.core.command({0.5, 0.0}, 20 * kMs, tx);
  // send_on_command: 20 ms after the last send, 0.5 * 0.02 = 0.01 m/s.
  EXPECT_EQ(base_controls_in(tx), (std::vector<BaseControl>{{10, 0}}));
  for (int k = 2; k <= 6; ++k) {
    rig.core.command({0.5, 0.0}, k * 20 * kMs, tx);
  }
  // Five more steps of 20 ms: 0.06 m/s.
  EXPECT_NEAR(rig.core.last_sent().v_m_s, 0.06, 1e-12);
  EXPECT_NEAR(rig.core.last_base_control().speed_mm_s, 60, 1);  // truncation may give 59
}

TEST(DriverCore, zero_commanded_when_no_fresh_command_within_the_timeout) {
  DriverCore::Config c;
  c.limits = {0, 0, 0, 0};  // no ramps, to see the timeout alone
  Rig rig(c);
  rig.start();
  std::vector<uint8_t> tx;
  rig.core.command({0.25, 0.0}, 0, tx);
  EXPECT_EQ(base_controls_in(rig.packet(100 * kMs))[0], (BaseControl{250, 0}));
  EXPECT_EQ(base_controls_in(rig.packet(190 * kMs))[0], (BaseControl{250, 0}));
  EXPECT_EQ(base_controls_in(rig.packet(220 * kMs))[0], (BaseControl{0, 0}));
  EXPECT_EQ(rig.core.command_timeouts(), 1u);
  EXPECT_EQ(base_controls_in(rig.packet(240 * kMs))[0], (BaseControl{0, 0}));
  EXPECT_EQ(rig.core.command_timeouts(), 1u);
  // A fresh command moves it again.
  rig.core.command({0.1, 0.0}, 250 * kMs, tx);
  EXPECT_EQ(base_controls_in(rig.packet(260 * kMs))[0], (BaseControl{100, 0}));
}

TEST(DriverCore, timeout_stop_respects_the_deceleration_limit) {
  Rig rig;
  rig.start();
  std::vector<uint8_t> tx;
  // At 0.3 m/s after 0.6 s of commands...
  for (int k = 0; k <= 40; ++k) {
    rig.core.command({0.3, 0.0}, k * 20 * kMs, tx);
  }
  EXPECT_NEAR(rig.core.last_sent().v_m_s, 0.3, 1e-9);
  // ...then silence: after the timeout it brakes at 0.6 m/s^2, 0.012 m/s per 20 ms packet.
  double before = 0.3;
  for (int k = 1; k <= 40; ++k) {
    rig.packet((800 + 20 * k) * kMs);
    const double now = rig.core.last_sent().v_m_s;
    if (k > 10) {
      EXPECT_NEAR(before - now, before > 0.012 ? 0.012 : before, 1e-9) << "packet " << k;
    }
    before = now;
  }
  EXPECT_EQ(rig.core.last_sent().v_m_s, 0.0);
}

TEST(DriverCore, speed_limits_scale_v_and_w_together_to_keep_the_curvature) {
  DriverCore::Config c;
  c.limits = {0, 0, 0, 0};
  Rig rig(c);
  rig.start();
  std::vector<uint8_t> tx;
  rig.core.command({1.4, 1.0}, 0, tx);
  // max 0.7 m/s: factor 2 -> (0.7, 0.5), curvature 1/1.4 m kept.
  EXPECT_NEAR(rig.core.last_sent().v_m_s, 0.7, 1e-12);
  EXPECT_NEAR(rig.core.last_sent().w_rad_s, 0.5, 1e-12);
}

TEST(DriverCore, sends_a_fresh_command_at_once_only_with_send_on_command) {
  Rig rig;
  rig.start();
  std::vector<uint8_t> tx;
  EXPECT_TRUE(rig.core.command({0.1, 0.0}, kMs, tx));
  EXPECT_EQ(base_controls_in(tx).size(), 1u);
  DriverCore::Config c;
  c.send_on_command = false;
  Rig quiet(c);
  quiet.start();
  tx.clear();
  EXPECT_TRUE(quiet.core.command({0.1, 0.0}, kMs, tx));
  EXPECT_TRUE(tx.empty());
  EXPECT_EQ(base_controls_in(quiet.packet(20 * kMs))[0].speed_mm_s, 10);
}

TEST(DriverCore, rejects_non_finite_commands) {
  Rig rig;
  rig.start();
  std::vector<uint8_t> tx;
  EXPECT_FALSE(rig.core.command({std::numeric_limits<double>::quiet_NaN(), 0.0}, 0, tx));
  EXPECT_FALSE(rig.core.command({0.0, std::numeric_limits<double>::infinity()}, 0, tx));
  EXPECT_TRUE(tx.empty());
  EXPECT_EQ(rig.core.rejected_commands(), 2u);
}

TEST(DriverCore, refuses_to_drive_a_firmware_with_another_major_version) {
  Rig rig;
  rig.core.connect(0);
  rig.packet(0, Version{2, 0, 0, false});
  EXPECT_FALSE(rig.core.firmware_ok());
  EXPECT_NE(rig.core.fault().find("firmware 2.0.0 is not supported"), std::string::npos);
  std::vector<uint8_t> tx;
  rig.core.command({0.3, 0.0}, kMs, tx);
  for (int k = 1; k < 60; ++k) {
    for (const Command& c : commands_in(rig.packet(k * 20 * kMs))) {
      ASSERT_EQ(c, Command(BaseControl{0, 0})) << "only zero, and no more requests";
    }
  }
  // require_firmware_major 0 accepts it.
  DriverCore::Config any;
  any.require_firmware_major = 0;
  Rig lax(any);
  lax.core.connect(0);
  lax.packet(0, Version{2, 0, 0, false});
  EXPECT_TRUE(lax.core.firmware_ok());
}

TEST(DriverCore, repeats_the_version_request_until_it_is_answered) {
  Rig rig;
  rig.core.connect(0);
  int requests = 0;
  for (int k = 1; k <= 60; ++k) {  // 1.2 s of packets without a version
    for (const Command& c : commands_in(rig.packet(k * 20 * kMs))) {
      requests += std::holds_alternative<RequestExtra>(c) ? 1 : 0;
    }
  }
  // Every 0.5 s: at 0.5 s and 1.0 s.
  EXPECT_EQ(requests, 2);
  rig.packet(61 * 20 * kMs, Version{1, 2, 0, false});
  requests = 0;
  for (int k = 62; k <= 120; ++k) {
    for (const Command& c : commands_in(rig.packet(k * 20 * kMs))) {
      requests += std::holds_alternative<RequestExtra>(c) ? 1 : 0;
    }
  }
  EXPECT_EQ(requests, 0);
}

TEST(DriverCore, stale_stream_is_detected_stopped_and_recovers) {
  Rig rig;
  rig.start();
  std::vector<uint8_t> tx;
  EXPECT_FALSE(rig.core.check(150 * kMs, tx));
  EXPECT_TRUE(rig.core.alive());
  EXPECT_TRUE(rig.core.check(250 * kMs, tx));
  EXPECT_EQ(rig.core.link(), DriverCore::Link::kWaiting);
  EXPECT_EQ(base_controls_in(tx), (std::vector<BaseControl>{{0, 0}}));
  EXPECT_NE(rig.core.fault().find("no feedback"), std::string::npos);
  EXPECT_EQ(rig.core.stale_events(), 1u);
  tx.clear();
  rig.core.command({0.2, 0.0}, 260 * kMs, tx);
  EXPECT_TRUE(tx.empty());  // nothing is sent into a stale link
  rig.packet(280 * kMs);
  EXPECT_TRUE(rig.core.alive());
  EXPECT_EQ(rig.core.fault(), "");
}

TEST(DriverCore, bumper_blocks_forward_motion_but_not_reversing_and_wheel_drop_stops_all) {
  DriverCore::Config c;
  c.limits = {0, 0, 0, 0};
  Rig rig(c);
  rig.start();
  std::vector<uint8_t> tx;
  rig.core.command({0.2, 0.0}, 0, tx);
  EXPECT_EQ(base_controls_in(rig.packet(20 * kMs, std::nullopt, 0x02))[0], (BaseControl{0, 0}));
  EXPECT_EQ(rig.core.fault(), "bumper pressed: forward motion refused");
  rig.core.command({-0.1, 0.0}, 30 * kMs, tx);
  EXPECT_EQ(base_controls_in(rig.packet(40 * kMs, std::nullopt, 0x02))[0], (BaseControl{-100, 0}));
  rig.core.command({-0.1, 0.0}, 50 * kMs, tx);
  EXPECT_EQ(base_controls_in(rig.packet(60 * kMs, std::nullopt, 0, 0x01))[0], (BaseControl{0, 0}));
  EXPECT_NE(rig.core.fault().find("wheel drop"), std::string::npos);
  rig.core.command({0.2, 0.0}, 70 * kMs, tx);
  EXPECT_EQ(base_controls_in(rig.packet(80 * kMs))[0], (BaseControl{200, 0}));
  EXPECT_EQ(rig.core.fault(), "");
}

TEST(DriverCore, disconnect_reports_the_reason_and_ignores_bytes) {
  Rig rig;
  rig.start();
  rig.core.disconnect("cannot open serial device '/dev/x': No such file or directory");
  EXPECT_EQ(rig.core.link(), DriverCore::Link::kDisconnected);
  EXPECT_EQ(rig.core.fault(),
            "disconnected: cannot open serial device '/dev/x': No such file or directory");
  EXPECT_TRUE(rig.packet(kMs).empty());
  EXPECT_EQ(rig.feedbacks, 1);  // only the one before the disconnect
}

TEST(AccelerationLimiter, braking_uses_the_deceleration_limit_in_both_directions) {
  // Reversing at -0.5 m/s toward 0: |v| shrinks, so 0.6 m/s^2 applies: -0.5 + 0.006 in 10 ms.
  EXPECT_NEAR(limit_axis(-0.5, 0.0, 0.5, 0.6, 0.01), -0.494, 1e-12);
  EXPECT_NEAR(limit_axis(-0.5, -1.0, 0.5, 0.6, 0.01), -0.505, 1e-12);
  EXPECT_NEAR(limit_axis(0.5, 0.0, 0.5, 0.6, 0.01), 0.494, 1e-12);
  // Crossing zero counts as braking.
  EXPECT_NEAR(limit_axis(0.001, -1.0, 0.5, 0.6, 0.01), -0.005, 1e-12);
  // A limit of 0 is none; the target is reached when it is within one step.
  EXPECT_EQ(limit_axis(0.0, 3.0, 0.0, 0.6, 0.01), 3.0);
  EXPECT_DOUBLE_EQ(limit_axis(0.1, 0.102, 0.5, 0.6, 0.01), 0.102);
}

TEST(Backoff, doubles_up_to_the_maximum_and_resets) {
  Backoff b(0.25, 4.0);
  EXPECT_EQ(b.next_delay_s(), 0.25);
  EXPECT_EQ(b.next_delay_s(), 0.5);
  EXPECT_EQ(b.next_delay_s(), 1.0);
  EXPECT_EQ(b.next_delay_s(), 2.0);
  EXPECT_EQ(b.next_delay_s(), 4.0);
  EXPECT_EQ(b.next_delay_s(), 4.0);
  b.reset();
  EXPECT_EQ(b.next_delay_s(), 0.25);
}

TEST(DriverCore, odometry_uses_the_calibration_constants) {
  DriverCore::Config c;
  c.odometry.left_wheel_scale = 1.03;
  c.odometry.right_wheel_scale = 1.03;
  Rig nominal, calibrated(c);
  for (Rig* rig : {&nominal, &calibrated}) {
    rig->start();
    rig->ticks = 1000;
    rig->packet(20 * kMs);
  }
  // 1000 ticks = 0.0853 m on the encoders; 3 % more over ground.
  EXPECT_NEAR(nominal.core.odometry().x_m, 1000 * kTickToM, 1e-12);
  EXPECT_NEAR(calibrated.core.odometry().x_m, 1.03 * 1000 * kTickToM, 1e-12);
}
