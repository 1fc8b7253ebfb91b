// Copyright 2026 airpath developers. Apache-2.0.
// `airpath calibrate` end to end on the simulated world of deploy/sim.yaml, made nominal by
// deploy/world_nominal.yaml and then changed by --set to a robot of known values the software is
// not told about; then a run with the params file it wrote.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "system_fixture.hpp"

namespace airpath::system_tests {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// The world: every value off the nominal model the driver, fusion and follower assume.
const std::vector<std::string> kWorld = {
  "--set", "sim_kobuki.latency_s=0.2",         "--set", "sim_kobuki.latency_jitter_s=0.01",
  "--set", "sim_kobuki.wheel_lag_s=0.06",      "--set", "sim_kobuki.left_wheel_scale=1.006",
  "--set", "sim_kobuki.right_wheel_scale=0.993", "--set", "sim_kobuki.wheel_base_m=0.2335",
  "--set", "sim_kobuki.gyro_scale=1.012",      "--set", "sim_motive.body_to_base_x_m=-0.021",
  "--set", "sim_motive.body_to_base_y_m=0.013", "--set", "sim_motive.body_to_base_yaw_rad=0.0297",
  "--set", "sim_motive.unreported_latency_s=0.006",
};

class Calibrate : public SystemTest {
 protected:
  cli::CommandResult calibrate(std::vector<std::string> extra, double timeout_s = 240.0) {
    std::vector<std::string> args = {"--domain", domain(), "calibrate", AIRPATH_DEPLOY_DIR "/sim.yaml",
                                     "--params-file", AIRPATH_DEPLOY_DIR "/world_nominal.yaml",
                                     "--out", (dir_ / "robot.yaml").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args, timeout_s);
  }
};

TEST_F(Calibrate, estimates_a_robot_it_is_not_told_and_the_run_uses_them) {
  const cli::CommandResult cal = calibrate(kWorld);
  ASSERT_EQ(cal.exit_code, 0) << (cal.out + cal.err);
  nlohmann::json j;
  std::ifstream(dir_ / "calibration.json") >> j;
  auto value = [&](const char* key) { return j.at(key).at("value").get<double>(); };
  // The dead time is the simulated robot's plus what the real pipeline adds before the bytes
  // reach it (DDS, driver, pty; measured 10-20 ms here): the follower sees the same.
  // Under a sanitizer the instrumented hops take longer (core::testing::kSanitized).
  EXPECT_GT(value("latency_s"), 0.2 - 0.005);
  EXPECT_LT(value("latency_s"), 0.2 + (core::testing::kSanitized ? 0.060 : 0.030));
  EXPECT_NEAR(value("wheel_lag_s"), 0.06, 0.010);
  EXPECT_NEAR(value("left_wheel_scale"), 1.006, 0.002);
  EXPECT_NEAR(value("right_wheel_scale"), 0.993, 0.002);
  EXPECT_NEAR(value("wheel_base_m"), 0.2335, 0.001);
  EXPECT_NEAR(value("gyro_scale"), 1.012, 0.002);
  EXPECT_NEAR(value("body_to_base_x_m"), -0.021, 0.001);
  EXPECT_NEAR(value("body_to_base_y_m"), 0.013, 0.001);
  EXPECT_NEAR(value("body_to_base_yaw_rad"), 0.0297, 0.2 * kDeg);
  // Against the odometry's stamps, which the pipeline delays a little too.
  EXPECT_NEAR(value("mocap_latency_s"), 0.006, core::testing::kSanitized ? 0.004 : 0.002);
  EXPECT_LE(j.at("driving_s").get<double>(), 60.0);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "calibration.png"));
  EXPECT_NE((cal.out + cal.err).find("pose_fusion.body_to_base_x_m"), std::string::npos) << (cal.out + cal.err);

  // The params file drives the same world: within the demo's bound of the planned curve.
  std::vector<std::string> args = {"--domain", domain(), "run", AIRPATH_DEPLOY_DIR "/sim.yaml",
                                   "--params-file", AIRPATH_DEPLOY_DIR "/world_nominal.yaml",
                                   "--params-file", (dir_ / "robot.yaml").string(),
                                   "--record", (dir_ / "run").string()};
  args.insert(args.end(), kWorld.begin(), kWorld.end());
  const cli::CommandResult r = run(args, 180.0);
  ASSERT_EQ(r.exit_code, 0) << (r.out + r.err);
  nlohmann::json report;
  std::ifstream(dir_ / "run" / "report.json") >> report;
  EXPECT_LT(report.at("rms_mm").get<double>(), std::max(2.0, kRunRmsBoundMm)) << report.dump();
}

TEST_F(Calibrate, bad_input_is_one_line_before_anything_moves) {
  // Not enough room for the excitation: refused before start, exit 2, nothing written.
  cli::CommandResult r = calibrate({"--room", "0.5"});
  EXPECT_EQ(r.exit_code, 2) << (r.out + r.err);
  EXPECT_NE((r.out + r.err).find("room_m 0.5"), std::string::npos) << (r.out + r.err);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "robot.yaml"));
  // --out in a folder that does not exist.
  r = run({"--domain", domain(), "calibrate", AIRPATH_DEPLOY_DIR "/sim.yaml", "--out",
           (dir_ / "no" / "robot.yaml").string()});
  EXPECT_EQ(r.exit_code, 2) << (r.out + r.err);
  EXPECT_NE((r.out + r.err).find("does not exist"), std::string::npos) << (r.out + r.err);
}

TEST_F(Calibrate, a_rigid_body_nobody_streams_stops_with_one_line_and_writes_nothing) {
  const cli::CommandResult r =
    calibrate({"--set", "pose_fusion.rigid_body_id=7"});
  EXPECT_EQ(r.exit_code, 1) << (r.out + r.err);
  EXPECT_NE((r.out + r.err).find("no tracked pose of rigid body 7"), std::string::npos) << (r.out + r.err);
  EXPECT_NE((r.out + r.err).find("robot stopped, nothing written"), std::string::npos) << (r.out + r.err);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "robot.yaml"));
}

TEST_F(Calibrate, held_wheels_stop_the_calibration) {
  // A dead band of 0.2 m/s holds the wheels in the spins (0.14 m/s), the excitation's start.
  const cli::CommandResult r = calibrate({"--set", "sim_kobuki.dead_band_m_s=0.2"});
  EXPECT_EQ(r.exit_code, 1) << (r.out + r.err);
  EXPECT_NE((r.out + r.err).find("the wheels did not turn"), std::string::npos) << (r.out + r.err);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "robot.yaml"));
}

}  // namespace
}  // namespace airpath::system_tests
