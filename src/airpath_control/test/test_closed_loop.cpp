// Copyright 2026 airpath developers. Apache-2.0.
// Each controller in the closed loop with the simulated Kobuki (0.1 s dead time, wheel lag,
// firmware limits, BaseControl quantisation) and mocap-like poses, on simulated time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "airpath_control/sim_loop.hpp"

using airpath::control::FollowerSettings;
using airpath::control::FollowerState;
using airpath::control::TrajectorySample;
using airpath::control::Twist;
using airpath::control::Vec2;
namespace sim = airpath::control::sim;

namespace {

airpath::planning::TrajectoryLimits limits() {
  airpath::planning::TrajectoryLimits l;
  l.v_max_m_s = 0.3;  // as tools/bench_tracking
  return l;
}

std::vector<TrajectorySample> path(const std::string& name) {
  std::vector<Vec2> pts;
  const double pi = std::numbers::pi;
  if (name == "straight") {
    for (int i = 0; i <= 10; ++i) {
      pts.push_back({0.1 * i, 0.0});
    }
  } else if (name == "circle") {  // radius 0.5 m, once around
    for (int i = 0; i <= 32; ++i) {
      const double a = 2.0 * pi * i / 32.0 - pi / 2.0;
      pts.push_back({0.5 * std::cos(a), 0.5 + 0.5 * std::sin(a)});
    }
  } else {  // S: y = 0.2 sin(pi x), 2 m, min radius 1 / (0.2 pi^2) = 0.5 m
    for (int i = 0; i <= 20; ++i) {
      pts.push_back({0.1 * i, 0.2 * std::sin(pi * 0.1 * i)});
    }
  }
  return sim::make_trajectory(pts, limits());
}

// Every command obeys the speed limits, and changes no faster than the acceleration limits
// (growing |x|) or the braking limits (shrinking |x| or changing sign), as the firmware's.
void expect_within_limits(const std::vector<sim::TickRecord>& ticks) {
  Twist prev;
  double prev_t = ticks.empty() ? 0.0 : ticks.front().t_s - 0.02;
  for (const auto& r : ticks) {
    const Twist& c = r.command;
    const double dt = r.t_s - prev_t;
    ASSERT_LE(std::abs(c.v_m_s), 0.7 + 1e-9) << "t " << r.t_s;
    ASSERT_LE(std::abs(c.w_rad_s), std::numbers::pi + 1e-9) << "t " << r.t_s;
    ASSERT_LE(std::abs(c.v_m_s) + 0.115 * std::abs(c.w_rad_s), 0.7 + 1e-9) << "t " << r.t_s;
    const auto check = [&](double now, double before, double acc, double dec, const char* what) {
      const bool growing = std::abs(now) > std::abs(before) && now * before >= 0.0;
      EXPECT_LE(std::abs(now - before), (growing ? acc : dec) * dt + 1e-9)
        << what << " at t " << r.t_s << ": " << before << " -> " << now;
    };
    check(c.v_m_s, prev.v_m_s, 0.5, 0.6, "v");
    check(c.w_rad_s, prev.w_rad_s, 3.5, 4.2, "w");
    prev = c;
    prev_t = r.t_s;
  }
}

class ClosedLoop : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

}  // namespace

TEST_P(ClosedLoop, ends_at_the_goal_within_5_mm_and_never_exceeds_a_limit) {
  const auto& [controller, name] = GetParam();
  FollowerSettings fs;
  fs.controller = controller;
  const auto traj = path(name);
  const sim::PathRun run = sim::run_path(fs, sim::LoopSettings{}, traj, 120.0);
  EXPECT_EQ(run.state, FollowerState::kFinished) << run.reason;
  EXPECT_EQ(run.reason, "");
  EXPECT_LE(run.goal_error_m, 0.005);
  expect_within_limits(run.ticks);
  EXPECT_EQ(run.ticks.back().command, Twist{});
  if (controller != "seed_arc") {
    // The 50 Hz laws stay within 2 mm of the curve (tools/bench_tracking measures < 1 mm).
    EXPECT_LT(run.deviation.max_m, 0.002) << "RMS " << run.deviation.rms_m;
  }
}

INSTANTIATE_TEST_SUITE_P(
  ControllersAndPaths, ClosedLoop,
  ::testing::Combine(::testing::Values("seed_arc", "pure_pursuit", "tracking"),
                     ::testing::Values("straight", "circle", "s")),
  [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

TEST(ClosedLoopFaults, stale_pose_gives_zero_commands_within_the_configured_time) {
  FollowerSettings fs;
  fs.controller = "tracking";
  fs.pose_timeout_s = 0.15;
  sim::LoopSettings loop;
  const auto traj = path("circle");
  sim::ClosedLoop cl(fs, loop);
  cl.run_until(0.2);
  cl.follower().set_trajectory(traj, 1);
  cl.run_until(2.0);
  ASSERT_GT(cl.truth().v_m_s, 0.1);
  cl.set_pose_feed(false);  // mocap keeps running, but nothing reaches the follower
  const double off_s = cl.now_s();
  const size_t from = cl.ticks().size();
  cl.run_until(off_s + 1.0);  // not yet 'pose lost' (pose_lost_s 1 s after the timeout)
  double first_zero = -1.0;
  for (size_t i = from; i < cl.ticks().size(); ++i) {
    const auto& r = cl.ticks()[i];
    if (first_zero < 0.0 && r.command == Twist{}) {
      first_zero = r.t_s;
    }
    if (first_zero >= 0.0) {
      EXPECT_EQ(r.command, Twist{}) << "t " << r.t_s;
    }
  }
  ASSERT_GE(first_zero, 0.0);
  // The newest pose was delivered at most 4 ms + one mocap period before 'off_s'; zero at the
  // first tick after 0.15 s from its stamp.
  EXPECT_LE(first_zero - off_s, 0.15 + 0.02 + 1e-9);
  EXPECT_EQ(cl.follower().state(), FollowerState::kIdle);
  EXPECT_EQ(cl.follower().reason(), "stale pose");
  EXPECT_NEAR(cl.truth().v_m_s, 0.0, 1e-3);  // the base braked to rest (the lag tail left)
  cl.set_pose_feed(true);
  cl.run_until(cl.now_s() + 0.1);
  EXPECT_EQ(cl.follower().state(), FollowerState::kFollowing);
}

TEST(ClosedLoopFaults, bumper_stops_the_follower_and_the_robot) {
  FollowerSettings fs;
  const auto traj = path("straight");
  sim::ClosedLoop cl(fs, sim::LoopSettings{});
  cl.run_until(0.2);
  cl.follower().set_trajectory(traj, 1);
  cl.run_until(1.5);
  ASSERT_GT(cl.truth().v_m_s, 0.1);
  cl.robot().set_bumper(0x02);
  const double hit_s = cl.now_s();
  cl.run_until(hit_s + 0.05);  // the next feedback packet carries it (50 Hz)
  EXPECT_EQ(cl.follower().state(), FollowerState::kStopped);
  EXPECT_EQ(cl.follower().reason(), "bumper");
  EXPECT_EQ(cl.ticks().back().command, Twist{});
  cl.run_until(hit_s + 1.5);
  EXPECT_NEAR(cl.truth().v_m_s, 0.0, 1e-6);
  for (const auto& r : cl.ticks()) {
    if (r.t_s > hit_s + 0.05) {
      EXPECT_EQ(r.command, Twist{});
    }
  }
}

TEST(ClosedLoopFusion, poses_through_the_pose_filter_keep_the_path_within_2_mm) {
  sim::LoopSettings loop;
  loop.fusion = true;  // mocap + the driver's odometry, as pose_fusion does
  for (const char* controller : {"pure_pursuit", "tracking"}) {
    FollowerSettings fs;
    fs.controller = controller;
    const sim::PathRun run = sim::run_path(fs, loop, path("s"), 120.0);
    EXPECT_EQ(run.state, FollowerState::kFinished) << controller;
    EXPECT_LE(run.goal_error_m, 0.005) << controller;
    EXPECT_LT(run.deviation.max_m, 0.002) << controller;
  }
}

TEST(ClosedLoopStart, a_robot_pointing_away_from_the_path_turns_first_and_stays_on_the_curve) {
  // The planner anchors a drawing at the robot, but the stroke's first direction is the
  // person's: here the path leaves along +x while the robot faces 60 deg to the left of it.
  sim::LoopSettings loop;
  loop.start_yaw_offset_rad = std::numbers::pi / 3.0;
  const auto traj = path("s");
  for (const char* controller : {"pure_pursuit", "tracking"}) {
    FollowerSettings fs;
    fs.controller = controller;
    const sim::PathRun aligned = sim::run_path(fs, loop, traj, 120.0);
    EXPECT_EQ(aligned.state, FollowerState::kFinished) << controller << ": " << aligned.reason;
    EXPECT_LE(aligned.goal_error_m, 0.005) << controller;
    EXPECT_LT(aligned.deviation.max_m, 0.002) << controller;
    expect_within_limits(aligned.ticks);
    // Without the turn the same start cuts a loop into the curve: centimetres off it.
    fs.align_heading_rad = 0.0;
    const sim::PathRun cut = sim::run_path(fs, loop, traj, 120.0);
    EXPECT_GT(cut.deviation.max_m, 5.0 * aligned.deviation.max_m) << controller;
    std::printf("%s, 60 deg off at the start: max %.3f mm turning first, %.3f mm without\n",
                controller, 1e3 * aligned.deviation.max_m, 1e3 * cut.deviation.max_m);
  }
}

TEST(ClosedLoopAdapt, an_uncalibrated_robot_is_learnt_within_10_s_and_followed_closer) {
  // The base's dead time is 0.2 s (a real Kobuki, yujinrobot/kobuki issue #389), the follower
  // is told 0.1 s.
  sim::LoopSettings loop;
  loop.robot.latency_s = 0.2;
  const auto traj = path("s");
  for (const char* controller : {"pure_pursuit", "tracking"}) {
    FollowerSettings fs;
    fs.controller = controller;
    fs.adapt_latency = false;
    const sim::PathRun fixed = sim::run_path(fs, loop, traj, 120.0);
    fs.adapt_latency = true;
    const sim::PathRun adapted = sim::run_path(fs, loop, traj, 120.0);
    EXPECT_EQ(adapted.state, FollowerState::kFinished) << controller << ": " << adapted.reason;
    EXPECT_LE(adapted.goal_error_m, 0.005) << controller;
    EXPECT_LT(adapted.deviation.rms_m, 0.5 * fixed.deviation.rms_m) << controller;
    expect_within_limits(adapted.ticks);
    std::printf("%s, dead time 0.2 s told 0.1 s: RMS %.3f / max %.3f mm adapted, %.3f / %.3f mm "
                "fixed\n", controller, 1e3 * adapted.deviation.rms_m,
                1e3 * adapted.deviation.max_m, 1e3 * fixed.deviation.rms_m,
                1e3 * fixed.deviation.max_m);
  }
  // The estimate during 12 s of driving round the circle.
  FollowerSettings fs;
  sim::ClosedLoop cl(fs, [&] {
    sim::LoopSettings l = loop;
    l.robot.x_m = 0.0;
    l.robot.y_m = 0.0;
    return l;
  }());
  cl.run_until(0.2);
  cl.follower().set_trajectory(path("circle"), 1);
  double moving_since = -1.0;
  double within_since = -1.0;
  while (cl.now_s() < 14.0 && cl.follower().state() == FollowerState::kFollowing) {
    cl.run_until(cl.now_s() + 0.1);
    if (moving_since < 0.0 && cl.truth().v_m_s + std::abs(cl.truth().w_rad_s) > 0.01) {
      moving_since = cl.now_s();
    }
    const double error = std::abs(cl.follower().latency_estimate_s() - 0.2);
    if (error > 0.010) {
      within_since = -1.0;
    } else if (within_since < 0.0) {
      within_since = cl.now_s();
    }
  }
  ASSERT_GE(moving_since, 0.0);
  ASSERT_GE(within_since, 0.0) << "estimate " << cl.follower().latency_estimate_s();
  EXPECT_LE(within_since - moving_since, 10.0);
  EXPECT_NEAR(cl.follower().latency_estimate_s(), 0.2, 0.010);
  std::printf("circle: within 10 ms of 0.2 s from %.1f s after the first motion on, %.4f s at "
              "%.1f s\n", within_since - moving_since, cl.follower().latency_estimate_s(),
              cl.now_s());
}

TEST(ClosedLoopStall, a_robot_that_makes_no_progress_stops_instead_of_spinning_on) {
  // The wheels turn but the ground does not move (pushed against an obstacle, lifted):
  // commands keep coming, the measured pose stays where it was.
  sim::LoopSettings loop;
  loop.robot.slip_fraction = 1.0;
  for (const char* controller : {"pure_pursuit", "tracking"}) {
    FollowerSettings fs;
    fs.controller = controller;
    const sim::PathRun run = sim::run_path(fs, loop, path("s"), 120.0);
    EXPECT_EQ(run.state, FollowerState::kStopped) << run.reason;
    // Where it stalled: the start, within the mocap noise.
    EXPECT_EQ(run.reason.rfind("stalled: no progress for 5 s at 0.00", 0), 0u) << run.reason;
    EXPECT_NE(run.reason.find(" of 2.185 m"), std::string::npos) << run.reason;
    EXPECT_GT(run.duration_s, 5.0) << controller;
    EXPECT_LT(run.duration_s, 5.5) << controller;
    EXPECT_EQ(run.ticks.back().command, Twist{}) << controller;
  }
}

namespace {

// Two straight legs of 0.5 m at 90 deg (a left turn) joined by a planned corner.
sim::CorneredTrajectory right_angle() {
  std::vector<std::vector<Vec2>> legs(2);
  for (int i = 0; i <= 5; ++i) {
    legs[0].push_back({0.1 * i, 0.0});
    legs[1].push_back({0.5, 0.1 * i});
  }
  return sim::make_cornered_trajectory(legs, limits());
}

// The ground truth at time 't_s' of 'run' (the first mocap sample at or after it).
size_t trace_index(const sim::PathRun& run, double t_s) {
  size_t i = 0;
  while (i + 1 < run.trace_t_s.size() && run.trace_t_s[i] < t_s) {
    ++i;
  }
  return i;
}

}  // namespace

TEST(ClosedLoopCorners, the_50_hz_laws_stop_at_a_planned_corner_turn_in_place_and_go_on) {
  const sim::CorneredTrajectory c = right_angle();
  ASSERT_EQ(c.corners.size(), 1u);
  const TrajectorySample& corner = c.samples[c.corners[0].index];
  ASSERT_NEAR(corner.x_m, 0.5, 1e-9);
  ASSERT_NEAR(c.samples[c.corners[0].index + 1].yaw_rad, std::numbers::pi / 2.0, 1e-9);
  for (const char* controller : {"pure_pursuit", "tracking"}) {
    FollowerSettings fs;
    fs.controller = controller;
    const sim::PathRun run = sim::run_path(fs, sim::LoopSettings{}, c.samples, 120.0, c.corners);
    EXPECT_EQ(run.state, FollowerState::kFinished) << controller << ": " << run.reason;
    EXPECT_EQ(run.reason, "") << controller;
    EXPECT_LE(run.goal_error_m, 0.003) << controller;
    EXPECT_LE(run.deviation.rms_m, 0.001) << controller;
    EXPECT_LE(run.deviation.max_m, 0.003) << controller;
    expect_within_limits(run.ticks);
    // FOLLOWING throughout: "corner 1 of 1" while stopping and turning, then the second leg.
    double corner_from = -1.0;
    double corner_to = -1.0;
    for (const sim::ChangeRecord& r : run.changes) {
      EXPECT_NE(r.state, FollowerState::kStopped) << controller << " at " << r.t_s << ": "
                                                  << r.reason;
      if (r.reason == "corner 1 of 1") {
        EXPECT_EQ(r.state, FollowerState::kFollowing) << controller;
        EXPECT_LT(corner_from, 0.0) << controller << ": the corner once";
        corner_from = r.t_s;
      } else if (corner_from >= 0.0 && corner_to < 0.0) {
        EXPECT_EQ(r.state, FollowerState::kFollowing) << controller;
        EXPECT_EQ(r.reason, "") << controller;
        corner_to = r.t_s;
      }
    }
    ASSERT_GE(corner_from, 0.0) << controller;
    ASSERT_GT(corner_to, corner_from) << controller;
    // At the end of the turn: at rest on the corner, facing along the second leg.
    const size_t i = trace_index(run, corner_to);
    EXPECT_LE(std::hypot(run.trace[i].x - corner.x_m, run.trace[i].y - corner.y_m), 0.003)
      << controller;
    EXPECT_NEAR(run.trace_yaw_rad[i], std::numbers::pi / 2.0, 0.02) << controller;
    // The turn is in place: once the forward command has ramped to zero at the corner it
    // stays zero while the heading turns.
    bool stopped = false;
    double w_max = 0.0;
    for (const sim::TickRecord& r : run.ticks) {
      const double t_s = r.t_s - (run.ticks.front().t_s - 0.02);  // from the trajectory's start
      if (t_s < corner_from || t_s >= corner_to) {
        continue;
      }
      stopped = stopped || r.command.v_m_s == 0.0;
      if (stopped) {
        EXPECT_EQ(r.command.v_m_s, 0.0) << controller << " at " << r.t_s;
        w_max = std::max(w_max, r.command.w_rad_s);
      }
    }
    // Turned left faster than the start's align_w_max_rad_s (1.5 rad/s), at the corner's rate,
    // and stopped and turned within 1.3 times the plan's turn (1.34 s; the start's law of 3 1/s
    // took 2.5 s).
    EXPECT_GT(w_max, 1.6) << controller;
    EXPECT_LE(corner_to - corner_from, 1.3 * c.corners[0].turn_s) << controller;
    std::printf("%s, right-angle corner: RMS %.3f / max %.3f mm, goal %.2f mm, stop and turn "
                "%.2f s, run %.1f s of %.1f s planned\n", controller,
                1e3 * run.deviation.rms_m, 1e3 * run.deviation.max_m, 1e3 * run.goal_error_m,
                corner_to - corner_from, run.duration_s, run.planned_duration_s);
    // The same samples as one smooth path: the laws cut the corner.
    const sim::PathRun cut = sim::run_path(fs, sim::LoopSettings{}, c.samples, 120.0);
    EXPECT_GT(cut.deviation.max_m, 3.0 * run.deviation.max_m) << controller;
    for (const sim::ChangeRecord& r : cut.changes) {
      EXPECT_EQ(r.reason.find("corner"), std::string::npos) << controller;
    }
    std::printf("%s, the same without the corner: RMS %.3f / max %.3f mm\n", controller,
                1e3 * cut.deviation.rms_m, 1e3 * cut.deviation.max_m);
  }
}

TEST(ClosedLoopCorners, seed_arc_stops_and_turns_at_a_planned_corner_too) {
  // The seed's law has no prediction: it aims its arcs at the corner as at the end (at most 5
  // from rest until the resting point is within twice the goal tolerance), then turns in place
  // on the measured heading and starts its arcs on the second leg.
  const sim::CorneredTrajectory c = right_angle();
  FollowerSettings fs;
  fs.controller = "seed_arc";
  const sim::PathRun run = sim::run_path(fs, sim::LoopSettings{}, c.samples, 120.0, c.corners);
  EXPECT_EQ(run.state, FollowerState::kFinished) << run.reason;
  EXPECT_LE(run.goal_error_m, 0.005);
  expect_within_limits(run.ticks);
  bool cornered = false;
  for (const sim::ChangeRecord& r : run.changes) {
    EXPECT_NE(r.state, FollowerState::kStopped) << r.reason;
    cornered = cornered || r.reason == "corner 1 of 1";
  }
  EXPECT_TRUE(cornered);
  const sim::PathRun cut = sim::run_path(fs, sim::LoopSettings{}, c.samples, 120.0);
  EXPECT_LT(run.deviation.max_m, 0.5 * cut.deviation.max_m);
  std::printf("seed_arc, right-angle corner: RMS %.3f / max %.3f mm, goal %.2f mm, run %.1f s; "
              "without the corner RMS %.3f / max %.3f mm\n", 1e3 * run.deviation.rms_m,
              1e3 * run.deviation.max_m, 1e3 * run.goal_error_m, run.duration_s,
              1e3 * cut.deviation.rms_m, 1e3 * cut.deviation.max_m);
}
