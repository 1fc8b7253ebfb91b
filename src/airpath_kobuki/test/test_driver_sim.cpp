// Copyright 2026 airpath developers. Apache-2.0.
// The unchanged driver and the simulated Kobuki in one host, talking the real protocol over a
// pty; the test watches the bus. Real time throughout (the serial link is real time).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "airpath_kobuki/serial_port.hpp"
#include "bus_probe.hpp"

using namespace airpath::kobuki::test;  // NOLINT
namespace fs = std::filesystem;
using airpath::core::InstanceSpec;
using airpath::core::ProcessSpec;

namespace {

std::string link_path(const char* name) {
  return (fs::temp_directory_path() / ("airpath_kobuki_test_" + std::to_string(::getpid())) / name)
    .string();
}

ProcessSpec spec_of(const std::string& sim_params, const std::string& driver_params) {
  ProcessSpec spec;
  spec.name = "robot";
  spec.threads = 2;
  spec.domain_id = test_domain();
  if (!sim_params.empty()) {
    spec.instances.push_back(
      InstanceSpec{"sim_kobuki", "airpath_kobuki::SimKobuki", YAML::Load(sim_params), {}, {}, 1});
  }
  spec.instances.push_back(InstanceSpec{"kobuki_driver", "airpath_kobuki::KobukiDriver",
                                        YAML::Load(driver_params), {}, {}, 2});
  return spec;
}

/// Publishes (v, w) at 50 Hz for 'duration_s' and returns when it is over (test-side pacing).
void command_for(BusProbe& bus, double v, double w, double duration_s) {
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0;; ++k) {
    const auto at = start + std::chrono::milliseconds(20 * k);
    if (at - start >= std::chrono::duration<double>(duration_s)) break;
    std::this_thread::sleep_until(at);
    bus.command(v, w);
  }
  std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::duration<double>(duration_s)));
}

bool connected(const BusProbe& bus) {
  return !bus.states().empty() && bus.states().back().connected &&
         bus.states().back().fault.empty();
}

/// Waits until the simulated robot has been at rest for a while and a fresh sim diagnostics
/// sample (published after that) has arrived.
void wait_for_rest(BusProbe& bus) {
  uint64_t still_since = 0;
  ASSERT_TRUE(bus.wait_until([&] {
    const auto& t = bus.truth();
    if (std::abs(t.v_m_s) > 1e-9 || std::abs(t.w_rad_s) > 1e-9) {
      still_since = bus.truth_count();
    }
    return bus.truth_count() > still_since + 25;  // 0.5 s of rest
  }, 10.0));
  const uint64_t diags = bus.locked([&] { return bus.diag_count("sim_kobuki"); });
  ASSERT_TRUE(bus.wait_until([&] { return bus.diag_count("sim_kobuki") > diags; }, 3.0));
}

}  // namespace

// A commanded (0.2 m/s, 0.5 rad/s) for 2 s: the firmware reads (257, 400) = (0.1995, 0.5);
// latency and wheel lag keep the integrals, the simulator's ramps change them by
// -v^2/(2 a) + v^2/(2 d). Driver ramps are off here so the prediction is exact.
TEST(DriverSim, commanded_arc_moves_the_robot_as_the_model_predicts) {
  const std::string link = link_path("kobuki_arc");
  BusProbe bus(test_domain());
  HostThread host(spec_of(
    "{pty_link: " + link + ", initial_left_ticks: 65300, initial_right_ticks: 65200, "
    "gyro_initial_angle_deg: 37}",
    "{device: " + link + ", linear_accel_m_s2: 0, linear_decel_m_s2: 0, "
    "angular_accel_rad_s2: 0, angular_decel_rad_s2: 0, state_period_s: 0.5}"));
  ASSERT_TRUE(bus.wait_until([&] { return connected(bus); }, 10.0));
  EXPECT_EQ(bus.locked([&] { return bus.states().back().firmware; }), "1.2.0");

  command_for(bus, 0.2, 0.5, 2.0);
  for (int i = 0; i < 3; ++i) bus.command(0.0, 0.0);
  wait_for_rest(bus);

  bus.locked([&] {
    const double t_cmd = bus.value("sim_kobuki", "commanded_time_s");
    const double v = bus.value("sim_kobuki", "commanded_distance_m") / t_cmd;
    const double w = bus.value("sim_kobuki", "commanded_yaw_rad") / t_cmd;
    // What the robot was told: the firmware's reading of (257, 400), for 2 s (+- 5 packets).
    EXPECT_NEAR(v, 0.1995, 1e-3);
    EXPECT_NEAR(w, 0.5, 1e-3);
    EXPECT_NEAR(t_cmd, 2.0, 0.1);
    const double distance = v * t_cmd - v * v / (2 * 0.5) + v * v / (2 * 0.6);
    const double yaw = w * t_cmd - w * w / (2 * 3.5) + w * w / (2 * 4.2);
    std::printf("commanded %.3f s at (%.4f m/s, %.4f rad/s): distance %.4f m (model %.4f), "
                "yaw %.4f rad (model %.4f)\n", t_cmd, v, w, bus.value("sim_kobuki", "distance_m"),
                distance, bus.value("sim_kobuki", "yaw_travel_rad"), yaw);
    EXPECT_NEAR(bus.value("sim_kobuki", "distance_m"), distance, 0.01 * distance);
    EXPECT_NEAR(bus.value("sim_kobuki", "yaw_travel_rad"), yaw, 0.01 * yaw);
    // The driver's odometry (encoders wrapped, gyro offset 37 deg removed) agrees with the
    // truth: the simulator starts at the map origin, so odom and map coincide.
    const auto& truth = bus.truth();
    const auto& odom = bus.odom();
    EXPECT_EQ(odom.frame, "odom");
    EXPECT_EQ(truth.frame, "map");
    EXPECT_LT(std::hypot(odom.x_m - truth.x_m, odom.y_m - truth.y_m), 0.01 * distance);
    EXPECT_NEAR(std::remainder(odom.yaw_rad - truth.yaw_rad, 2 * M_PI), 0.0, 0.01);
    EXPECT_EQ(bus.value("kobuki_driver", "checksum_errors"), 0.0);
    EXPECT_EQ(bus.value("sim_kobuki", "checksum_errors"), 0.0);
    EXPECT_GT(bus.value("kobuki_driver", "packet_rate_hz"), 40.0);
  });
  EXPECT_EQ(host.stop(), 0);
}

// Commands stop arriving: after the 0.2 s timeout the driver ramps the robot down at
// 0.6 m/s^2 (0.1 m/s: 0.17 s) and it stays at rest, although the simulated firmware, like
// the real one, would keep the last command forever.
TEST(DriverSim, driver_stops_the_robot_when_commands_stop) {
  const std::string link = link_path("kobuki_stop");
  BusProbe bus(test_domain());
  HostThread host(spec_of("{pty_link: " + link + "}",
                          "{device: " + link + ", state_period_s: 0.5}"));
  ASSERT_TRUE(bus.wait_until([&] { return connected(bus); }, 10.0));
  command_for(bus, 0.1, 0.0, 1.0);  // then silence, no zero command
  wait_for_rest(bus);
  const double t_cmd = bus.locked([&] { return bus.value("sim_kobuki", "commanded_time_s"); });
  // 1.0 s of commands + 0.2 s timeout + 0.17 s ramp down (and one packet of slack each way).
  EXPECT_GT(t_cmd, 1.0 + 0.2 + 0.1);
  EXPECT_LT(t_cmd, 1.0 + 0.2 + 0.17 + 0.1);
  const double rested = bus.locked([&] { return bus.value("sim_kobuki", "distance_m"); });
  wait_for_rest(bus);
  bus.locked([&] {
    EXPECT_EQ(bus.value("sim_kobuki", "distance_m"), rested);
    EXPECT_EQ(bus.value("sim_kobuki", "speed_mm_s"), 0.0);
    EXPECT_GE(bus.value("kobuki_driver", "command_timeouts"), 1.0);
    // Odometry distance within 1 % of the true one.
    EXPECT_NEAR(bus.value("kobuki_driver", "odom_distance_m"), rested, 0.01 * rested);
  });
  EXPECT_EQ(host.stop(), 0);
}

// The simulator closes its pty 1.5 s in (cable pulled) and opens a new one 1 s later behind
// the same link: the driver notices, reports itself disconnected, reconnects by itself and
// drives again, all without a restart.
TEST(DriverSim, driver_reconnects_after_the_pty_closes_and_reopens) {
  const std::string link = link_path("kobuki_replug");
  BusProbe bus(test_domain());
  HostThread host(spec_of("{pty_link: " + link + ", unplug_at_s: 1.5, unplug_for_s: 1.0}",
                          "{device: " + link + ", retry_initial_s: 0.1, retry_max_s: 0.4, "
                          "state_period_s: 0.5}"));
  ASSERT_TRUE(bus.wait_until([&] { return connected(bus); }, 10.0));
  // (The fault says "lost <link>: ..." and then "cannot open ..." while the pty is gone; a
  // keep-last-1 reader may see only the second.)
  ASSERT_TRUE(bus.wait_until([&] { return !bus.states().back().connected; }, 5.0));
  ASSERT_TRUE(bus.wait_until([&] { return connected(bus); }, 5.0));
  const double before = bus.locked([&] { return bus.value("sim_kobuki", "distance_m"); });
  command_for(bus, 0.15, 0.0, 1.0);
  bus.command(0.0, 0.0);
  wait_for_rest(bus);
  bus.locked([&] {
    EXPECT_GT(bus.value("sim_kobuki", "distance_m") - before, 0.05);
    EXPECT_GE(bus.value("kobuki_driver", "reconnects"), 1.0);
    EXPECT_GE(bus.value("kobuki_driver", "disconnects"), 1.0);
    EXPECT_EQ(bus.value("sim_kobuki", "ptys_opened"), 2.0);
    // The odometry went on from where it was: it still matches the truth.
    EXPECT_LT(std::hypot(bus.odom().x_m - bus.truth().x_m, bus.odom().y_m - bus.truth().y_m),
              0.01);
  });
  EXPECT_EQ(host.stop(), 0);
}

// With unplug_from motion the cable is pulled 0.5 s after the robot first moves, however long
// it stood before (for fault tests whose start-up time varies): not while it stands.
TEST(DriverSim, unplug_from_motion_waits_for_the_robot_to_move) {
  const std::string link = link_path("kobuki_replug_motion");
  BusProbe bus(test_domain());
  HostThread host(spec_of("{pty_link: " + link + ", unplug_at_s: 0.5, unplug_from: motion, "
                          "unplug_for_s: 0.5}",
                          "{device: " + link + ", retry_initial_s: 0.1, retry_max_s: 0.4, "
                          "state_period_s: 0.5}"));
  ASSERT_TRUE(bus.wait_until([&] { return connected(bus); }, 10.0));
  // 2 s standing (100 feedback packets at 50 Hz): still the first pty.
  ASSERT_TRUE(bus.wait_until([&] { return bus.value("sim_kobuki", "packets_sent") >= 100.0; },
                             10.0));
  bus.locked([&] {
    EXPECT_EQ(bus.value("sim_kobuki", "ptys_opened"), 1.0);
    EXPECT_TRUE(bus.states().back().connected);
  });
  command_for(bus, 0.1, 0.0, 1.0);
  bus.command(0.0, 0.0);
  ASSERT_TRUE(bus.wait_until([&] { return bus.value("sim_kobuki", "ptys_opened") == 2.0; }, 5.0));
  EXPECT_TRUE(bus.wait_until([&] { return connected(bus); }, 5.0));
  EXPECT_EQ(host.stop(), 0);
}

// No device: the driver runs, reports disconnected with the reason, retries with back-off
// (a handful of attempts, not a busy loop), and connects once the device appears.
TEST(DriverSim, missing_device_is_reported_and_retried_with_back_off) {
  const std::string link = link_path("kobuki_missing");
  BusProbe bus(test_domain());
  HostThread host(spec_of("", "{device: " + link + ", retry_max_s: 1.0, state_period_s: 0.5}"));
  ASSERT_TRUE(bus.wait_until([&] {
    return !bus.states().empty() && !bus.states().back().connected &&
           bus.states().back().fault.find("cannot open serial device '" + link +
                                          "': No such file or directory") != std::string::npos;
  }, 5.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(2600));
  // Attempts at 0, 0.25, 0.75, 1.75 s (then every 1 s): 4 in the first 2.6 s.
  const double attempts = bus.locked([&] { return bus.value("kobuki_driver", "connect_attempts"); });
  EXPECT_GE(attempts, 3.0);
  EXPECT_LE(attempts, 6.0);
  // The device appears (a pty nobody streams on): the driver opens it by itself.
  airpath::kobuki::Pty pty(link);
  EXPECT_TRUE(bus.wait_until([&] {
    return bus.states().back().fault.find("no feedback yet") != std::string::npos;
  }, 3.0));
  EXPECT_EQ(host.stop(), 0);
}
