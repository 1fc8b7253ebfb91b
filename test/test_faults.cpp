// Copyright 2026 airpath developers. Apache-2.0.
// Faults on the running simulated system (deploy/sim_split.yaml, one OS process per deploy
// process, on loopback): what the robot does, measured from the processes' own log lines.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <time.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "system_fixture.hpp"

using airpath::cli::CommandResult;
using airpath::cli::Subprocess;
using airpath::system_tests::count_of;
using airpath::system_tests::SystemTest;

namespace {

/// Milliseconds since local midnight of a log line's "[HH:MM:SS.mmm]" prefix.
std::optional<int64_t> log_time_ms(const std::string& line) {
  int h = 0, m = 0, s = 0, ms = 0;
  if (std::sscanf(line.c_str(), "[%d:%d:%d.%d]", &h, &m, &s, &ms) != 4) {
    return std::nullopt;
  }
  return ((h * 60 + m) * 60 + s) * 1000LL + ms;
}

/// Milliseconds since local midnight now (the clock spdlog's log lines use).
int64_t now_ms() {
  const auto now = std::chrono::system_clock::now();
  const time_t t = std::chrono::system_clock::to_time_t(now);
  tm local{};
  localtime_r(&t, &local);
  const auto ms =
    std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  return ((local.tm_hour * 60 + local.tm_min) * 60 + local.tm_sec) * 1000LL + ms;
}

/// The first line of 'log' containing 'needle', or empty.
std::string line_with(const std::string& log, const std::string& needle) {
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.find(needle) != std::string::npos) {
      return line;
    }
  }
  return {};
}

}  // namespace

TEST_F(SystemTest, laptop_killed_mid_path_the_robot_gets_zero_within_the_command_timeout) {
  const std::string deploy = std::string(AIRPATH_DEPLOY_DIR) + "/sim_split.yaml";
  const auto process = [&](const std::string& name) {
    return airpath({"--domain", domain(), "run", deploy, "--process", name, "--duration", "120"});
  };
  Subprocess mocap(process("mocap"));
  Subprocess robot(process("robot"));
  Subprocess laptop(process("laptop"));
  // The scenario's clock: the gesture is drawn 1-5 s after start, the robot drives from ~5.5 s
  // for ~14 s. Kill the laptop once the robot is under way (not waiting for data: this is when
  // the fault is injected).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (laptop.err().find("trajectory 1: FOLLOWING") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_NE(laptop.err().find("trajectory 1: FOLLOWING"), std::string::npos) << laptop.err();
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const int64_t killed_ms = now_ms();
  laptop.signal(SIGKILL);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  robot.signal(SIGINT);
  mocap.signal(SIGINT);
  const CommandResult r = robot.wait(30.0);
  (void)mocap.wait(30.0);
  (void)laptop.wait(5.0);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string zero = line_with(r.err, "no fresh control/cmd_vel for 0.2 s: commanded zero");
  ASSERT_FALSE(zero.empty()) << r.err;
  const int64_t after_ms = *log_time_ms(zero) - killed_ms;
  std::printf("laptop SIGKILL -> the driver commanded zero %lld ms later (timeout 200 ms, "
              "feedback every 20 ms)\n", static_cast<long long>(after_ms));
  // The last command came at most one 50 Hz tick before the kill, the timeout is 200 ms, and
  // the driver sends with each 20 ms feedback packet: 180-220 ms, plus log and scheduling.
  EXPECT_GE(after_ms, 150);
  EXPECT_LE(after_ms, 250);
  // And it stays stopped: one timeout, nothing commanded after it.
  EXPECT_EQ(count_of(r.err, "commanded zero ("), 1u) << r.err;
}

TEST_F(SystemTest, mocap_out_for_half_a_second_mid_path_the_robot_stays_within_10_mm) {
  // Simulated Motive sends nothing for 0.5 s, 9 s after start (the robot is mid-path); pose
  // fusion bridges with odometry. No random tracking losses, so the dropout is the only gap.
  const auto run_dir = dir_ / "dropout";
  const CommandResult r =
    run({"--domain", domain(), "run", std::string(AIRPATH_DEPLOY_DIR) + "/sim.yaml", "--set",
         "sim_motive.dropout_s=0.5", "--set", "sim_motive.dropout_start_s=9", "--set",
         "sim_motive.tracking_loss_rate_hz=0", "--record", run_dir.string(), "--duration", "150"},
        180.0);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no mocap of rigid body 1 for 0.1 s"), std::string::npos) << r.err;
  std::ifstream in(run_dir / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  std::printf("0.5 s mocap dropout mid-path: rms %.3f mm, max %.3f mm\n",
              report.at("rms_mm").get<double>(), report.at("max_mm").get<double>());
  EXPECT_TRUE(report.at("finished").get<bool>()) << report.dump(2);
  EXPECT_LT(report.at("max_mm").get<double>(), 10.0) << report.dump(2);
}

TEST_F(SystemTest, mocap_out_for_two_seconds_the_robot_stops_in_a_controlled_way_and_resumes) {
  // 2 s without mocap mid-path: odometry bridges the first second, then the follower brakes to
  // a stop within its limits (not a blind drive, not an abrupt zero) and, once mocap is back,
  // finishes the path.
  const auto run_dir = dir_ / "outage";
  const CommandResult r =
    run({"--domain", domain(), "run", std::string(AIRPATH_DEPLOY_DIR) + "/sim.yaml", "--set",
         "sim_motive.dropout_s=2", "--set", "sim_motive.dropout_start_s=9", "--set",
         "sim_motive.tracking_loss_rate_hz=0", "--record", run_dir.string(), "--duration", "150"},
        180.0);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string stop = line_with(r.err, "trajectory 1: IDLE, dead reckoning");
  ASSERT_FALSE(stop.empty()) << r.err;
  const std::string lost = line_with(r.err, "no mocap of rigid body 1 for 0.1 s");
  ASSERT_FALSE(lost.empty()) << r.err;
  // FOLLOWING again after the stop: the path went on when mocap came back.
  const auto resumed = r.err.find("trajectory 1: FOLLOWING", r.err.find(stop));
  EXPECT_NE(resumed, std::string::npos) << r.err;
  std::ifstream in(run_dir / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  std::printf("2 s mocap outage: controlled stop %lld ms after the first missed deadline, then "
              "resumed; rms %.3f mm, max %.3f mm\n",
              static_cast<long long>(*log_time_ms(stop) - *log_time_ms(lost)),
              report.at("rms_mm").get<double>(), report.at("max_mm").get<double>());
  EXPECT_TRUE(report.at("finished").get<bool>()) << report.dump(2);
  EXPECT_LT(report.at("max_mm").get<double>(), 10.0) << report.dump(2);
}

TEST_F(SystemTest, serial_unplugged_mid_path_the_driver_reconnects_within_2_s) {
  // The simulated Kobuki closes its pty 9 s after start and opens a new one 1 s later (the USB
  // cable pulled and plugged back): the driver must find it again by itself.
  const auto run_dir = dir_ / "unplug";
  const CommandResult r =
    run({"--domain", domain(), "run", std::string(AIRPATH_DEPLOY_DIR) + "/sim.yaml", "--set",
         "sim_kobuki.unplug_at_s=9", "--set", "sim_kobuki.unplug_for_s=1", "--record",
         run_dir.string(), "--duration", "150"},
        180.0);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string unplugged = line_with(r.err, "unplugging the simulated Kobuki");
  ASSERT_FALSE(unplugged.empty()) << r.err;
  // The second "simulated Kobuki on" is the new pty, the second "receiving feedback" the driver
  // back on it.
  const auto second = [&](const std::string& needle) {
    const auto first = r.err.find(needle);
    const auto again = first == std::string::npos ? first : r.err.find(needle, first + 1);
    if (again == std::string::npos) {
      return std::string();
    }
    return line_with(r.err.substr(r.err.rfind('\n', again) + 1), needle);
  };
  const std::string replugged = second("simulated Kobuki on ");
  const std::string back = second("receiving feedback from the Kobuki");
  ASSERT_FALSE(replugged.empty()) << r.err;
  ASSERT_FALSE(back.empty()) << r.err;
  const int64_t reconnect_ms = *log_time_ms(back) - *log_time_ms(replugged);
  std::printf("serial unplugged for 1 s: the driver was back %lld ms after the new pty appeared "
              "(%lld ms after the unplug)\n", static_cast<long long>(reconnect_ms),
              static_cast<long long>(*log_time_ms(back) - *log_time_ms(unplugged)));
  EXPECT_LE(reconnect_ms, 2000);
  EXPECT_TRUE(std::filesystem::exists(run_dir / "report.json"));
}
