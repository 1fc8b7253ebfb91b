// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "airpath_control/follower_core.hpp"
#include "airpath_control/sim_loop.hpp"

using airpath::control::FollowerCore;
using airpath::control::FollowerSettings;
using airpath::control::FollowerState;
using airpath::control::Pose2;
using airpath::control::TrajectorySample;
using airpath::control::Twist;
using airpath::control::Vec2;

namespace {

constexpr int64_t kTick = 20'000'000;  // 50 Hz

std::vector<TrajectorySample> straight() {
  std::vector<Vec2> pts;
  for (int i = 0; i <= 10; ++i) {
    pts.push_back({0.1 * i, 0.0});
  }
  airpath::planning::TrajectoryLimits l;
  l.v_max_m_s = 0.3;
  return airpath::control::sim::make_trajectory(pts, l);
}

// The follower ticked at 50 Hz on synthetic time, with a pose at every tick while 'poses'.
struct Rig {
  FollowerCore core;
  int64_t now = 0;
  bool poses = true;
  explicit Rig(FollowerSettings s = {}) : core(std::move(s)) {}
  Twist tick() {
    now += kTick;
    if (poses) {
      core.on_pose({0.0, 0.0, 0.0}, now - 4'000'000);  // 4 ms old, like mocap
    }
    return core.tick(now);
  }
};

}  // namespace

TEST(FollowerCore, idle_and_zero_without_a_trajectory) {
  Rig rig;
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(rig.tick(), Twist{});
  }
  EXPECT_EQ(rig.core.state(), FollowerState::kIdle);
  EXPECT_EQ(rig.core.changes(), 0u);
}

TEST(FollowerCore, follows_a_new_trajectory_within_the_limits) {
  Rig rig;
  rig.tick();
  rig.core.set_trajectory(straight(), 7);
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
  EXPECT_EQ(rig.core.trajectory_id(), 7u);
  Twist last;
  for (int i = 0; i < 20; ++i) {
    const Twist t = rig.tick();
    EXPECT_LE(t.v_m_s - last.v_m_s, 0.5 * 0.02 + 1e-12);  // +0.5 m/s^2
    last = t;
  }
  EXPECT_GT(last.v_m_s, 0.05);
}

TEST(FollowerCore, stale_pose_zeroes_the_command_within_the_timeout_and_resumes) {
  FollowerSettings s;
  s.pose_timeout_s = 0.2;
  s.pose_jump_m = 0.0;  // the rig's robot never moves, whatever is commanded
  Rig rig(s);
  rig.core.set_trajectory(straight(), 1);
  for (int i = 0; i < 25; ++i) {
    rig.tick();
  }
  ASSERT_GT(rig.core.tick(rig.now).v_m_s, 0.0);
  rig.poses = false;
  const int64_t last_pose = rig.now - 4'000'000;
  int64_t first_zero = -1;
  for (int i = 0; i < 20; ++i) {
    const Twist t = rig.tick();
    if (t == Twist{} && first_zero < 0) {
      first_zero = rig.now;
    }
    if (first_zero >= 0) {
      EXPECT_EQ(t, Twist{}) << "moved again at tick " << i;
    }
  }
  ASSERT_GE(first_zero, 0);
  // The first tick at which the newest pose is older than 0.2 s: within one tick of it.
  EXPECT_GT(first_zero - last_pose, 200'000'000);
  EXPECT_LE(first_zero - last_pose, 200'000'000 + kTick);
  EXPECT_EQ(rig.core.state(), FollowerState::kIdle);
  EXPECT_EQ(rig.core.reason(), "stale pose");
  rig.poses = true;
  rig.tick();
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
}

TEST(FollowerCore, pose_lost_for_longer_stops_until_a_new_trajectory) {
  FollowerSettings s;
  s.pose_timeout_s = 0.2;
  s.pose_lost_s = 1.0;
  Rig rig(s);
  rig.core.set_trajectory(straight(), 1);
  rig.tick();
  rig.poses = false;
  for (int i = 0; i < 70; ++i) {  // 1.4 s: 0.2 s to stale, 1 s more to lost
    rig.tick();
  }
  EXPECT_EQ(rig.core.state(), FollowerState::kStopped);
  EXPECT_EQ(rig.core.reason(), "pose lost");
  rig.poses = true;
  EXPECT_EQ(rig.tick(), Twist{});
  EXPECT_EQ(rig.core.state(), FollowerState::kStopped);
  rig.core.set_trajectory(straight(), 2);
  rig.tick();
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
}

TEST(FollowerCore, bumper_stops_at_once_with_the_reason_and_blocks_new_trajectories) {
  Rig rig;
  rig.core.set_trajectory(straight(), 1);
  for (int i = 0; i < 30; ++i) {
    rig.tick();
  }
  rig.core.on_safety(true, false, true);
  EXPECT_EQ(rig.core.state(), FollowerState::kStopped);
  EXPECT_EQ(rig.core.reason(), "bumper, wheel drop");
  EXPECT_EQ(rig.tick(), Twist{});
  rig.core.set_trajectory(straight(), 2);  // still pressed: stays stopped
  EXPECT_EQ(rig.tick(), Twist{});
  EXPECT_EQ(rig.core.state(), FollowerState::kStopped);
  rig.core.on_safety(false, false, false);
  EXPECT_EQ(rig.tick(), Twist{});  // released: still stopped until the next trajectory
  rig.core.set_trajectory(straight(), 3);
  rig.tick();
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
  EXPECT_EQ(rig.core.trajectory_id(), 3u);
}

TEST(FollowerCore, a_bad_trajectory_is_refused_and_the_old_one_kept) {
  Rig rig;
  rig.core.set_trajectory(straight(), 1);
  auto bad = straight();
  bad.resize(1);
  EXPECT_THROW(rig.core.set_trajectory(bad, 2), std::invalid_argument);
  EXPECT_EQ(rig.core.trajectory_id(), 1u);
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
}

TEST(FollowerCore, settings_list_the_controller_and_its_parameters) {
  FollowerSettings s;
  s.controller = "pure_pursuit";
  const FollowerCore core(s);
  const auto kv = core.settings();
  auto value = [&](const std::string& k) {
    for (const auto& [key, v] : kv) {
      if (key == k) {
        return v;
      }
    }
    return std::string("(missing)");
  };
  EXPECT_EQ(value("controller"), "pure_pursuit");
  EXPECT_EQ(value("lookahead_m"), "0.04");
  EXPECT_EQ(value("latency_s"), "0.1");
  EXPECT_EQ(value("track_k_x_1_s"), "(missing)");
}

TEST(FollowerSettings, validate_names_the_bad_setting) {
  FollowerSettings s;
  s.controller = "mpc";
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = {};
  s.pose_timeout_s = 0.0;
  try {
    s.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pose_timeout_s"), std::string::npos);
  }
}

TEST(FollowerCore, a_trajectory_before_the_first_pose_waits_for_it_instead_of_stopping) {
  // A latched trajectory can reach the follower before the robot's first pose (another host
  // starting later): with nothing to lose it waits (zero, IDLE "no pose"), then drives.
  Rig rig;
  rig.poses = false;
  rig.core.set_trajectory(straight(), 3);
  for (int i = 0; i < 200; ++i) {  // 4 s, well beyond pose_timeout_s + pose_lost_s = 1.2 s
    ASSERT_EQ(rig.tick(), Twist{});
  }
  EXPECT_EQ(rig.core.state(), FollowerState::kIdle);
  EXPECT_EQ(rig.core.reason(), "no pose");
  rig.poses = true;
  for (int i = 0; i < 50; ++i) {
    rig.tick();
  }
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
  EXPECT_GT(rig.tick().v_m_s, 0.0);
}

TEST(FollowerCore, follow_mode_resumes_after_a_bumper_clears_and_after_a_pose_loss) {
  FollowerSettings s;
  s.follow_mode = true;
  Rig rig(s);
  const auto target_ahead = [&] { rig.core.on_target({1.0, 0.0}, rig.now); };
  for (int i = 0; i < 20; ++i) {
    target_ahead();
    rig.tick();
  }
  ASSERT_EQ(rig.core.state(), FollowerState::kFollowing);
  rig.core.on_safety(true, false, false);
  target_ahead();
  EXPECT_EQ(rig.tick(), Twist{});
  EXPECT_EQ(rig.core.state(), FollowerState::kStopped);
  EXPECT_EQ(rig.core.reason(), "bumper");
  rig.core.on_safety(false, false, false);
  target_ahead();
  rig.tick();
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
  // No pose for 3 s: zero and IDLE, never STOPPED (there is no next trajectory to restart it).
  rig.poses = false;
  for (int i = 0; i < 150; ++i) {
    target_ahead();
    const Twist cmd = rig.tick();
    if (i >= 11) {  // the last pose is older than pose_timeout_s (0.2 s) from the 11th tick on
      ASSERT_EQ(cmd, Twist{}) << i;
    }
  }
  EXPECT_EQ(rig.core.state(), FollowerState::kIdle);
  EXPECT_EQ(rig.core.reason(), "stale pose");
  rig.poses = true;
  target_ahead();
  rig.tick();
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
}

TEST(FollowerCore, odometry_alone_for_too_long_brakes_to_a_stop_and_mocap_resumes_the_path) {
  // Poses keep coming (the odometry-only writer), but from odometry alone: after
  // dead_reckoning_max_s (1 s) the follower brakes within the limits instead of driving blind.
  FollowerSettings s;
  s.controller = "tracking";  // drives off at once, whatever the pose
  Rig rig(s);
  rig.core.set_trajectory(straight(), 5);
  for (int i = 0; i < 50; ++i) {
    rig.tick();
  }
  const double cruising = rig.tick().v_m_s;
  ASSERT_GT(cruising, 0.05);
  rig.poses = false;  // this test feeds the poses itself below
  std::vector<double> v;
  for (int i = 0; i < 150; ++i) {  // 3 s of dead reckoning
    rig.now += kTick;
    rig.core.on_pose({0.0, 0.0, 0.0}, rig.now - 4'000'000, true);
    v.push_back(rig.core.tick(rig.now).v_m_s);
  }
  // Driving on for the first second (0.05 s margin for the first pose's age), then braking at
  // no more than a_decel = 0.6 m/s^2 (0.012 m/s per 20 ms tick), down to zero.
  for (int i = 0; i < 48; ++i) {
    EXPECT_GT(v[static_cast<size_t>(i)], 0.0) << i;
  }
  for (size_t i = 1; i < v.size(); ++i) {
    EXPECT_LE(v[i - 1] - v[i], 0.6 * 0.02 + 1e-9) << i;
  }
  EXPECT_EQ(v.back(), 0.0);
  EXPECT_EQ(rig.core.state(), FollowerState::kIdle);
  EXPECT_EQ(rig.core.reason(), "dead reckoning");
  // Mocap back: the path goes on.
  rig.poses = true;
  for (int i = 0; i < 25; ++i) {
    rig.tick();
  }
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
  EXPECT_GT(rig.tick().v_m_s, 0.0);
}

TEST(FollowerCore, a_pose_far_from_where_the_commands_took_the_robot_stops_the_trajectory) {
  // A restarted robot process starts its odometry (in simulation, the world) from zero: after
  // a 0.3 s gap the pose is suddenly 0.8 m behind, which the commands sent cannot explain.
  FollowerCore core{FollowerSettings{}};
  int64_t now = 0;
  core.set_trajectory(straight(), 1);
  for (int i = 0; i < 20; ++i) {
    now += kTick;
    core.on_pose({0.001 * i, 0.0, 0.0}, now);
    (void)core.tick(now);
  }
  ASSERT_EQ(core.state(), FollowerState::kFollowing);
  // 2 cm further than the last pose after 0.3 s at under 0.3 m/s: explained, not a jump.
  now += 15 * kTick;
  core.on_pose({0.039, 0.0, 0.0}, now);
  EXPECT_EQ(core.state(), FollowerState::kFollowing);
  now += 15 * kTick;
  core.on_pose({-0.8, 0.0, 0.0}, now);
  EXPECT_EQ(core.state(), FollowerState::kStopped);
  const std::string reason = core.reason();
  ASSERT_EQ(reason.rfind("pose jumped by ", 0), 0u) << reason;
  const long off_mm = std::stol(reason.substr(15));
  EXPECT_GT(off_mm, 800) << reason;
  EXPECT_LT(off_mm, 950) << reason;
  EXPECT_NE(reason.find(" mm, 0 deg"), std::string::npos) << reason;
  EXPECT_EQ(core.tick(now), Twist{});
  // The next trajectory starts from the new pose.
  core.set_trajectory(straight(), 2);
  now += kTick;
  core.on_pose({-0.8, 0.0, 0.0}, now);
  EXPECT_EQ(core.state(), FollowerState::kFollowing);
}

TEST(FollowerCore, a_heading_that_flips_stops_the_trajectory_and_zero_turns_it_off) {
  for (const double margin_rad : {0.5, 0.0}) {
    FollowerSettings s;
    s.pose_jump_rad = margin_rad;
    FollowerCore core(s);
    core.set_trajectory(straight(), 1);
    core.on_pose({0.0, 0.0, 0.0}, kTick);
    // A rigid body flipped by 180 deg between two 120 Hz frames.
    core.on_pose({0.0, 0.0, 3.1}, kTick + 8'000'000);
    EXPECT_EQ(core.state(), margin_rad > 0.0 ? FollowerState::kStopped
                                             : FollowerState::kFollowing) << margin_rad;
  }
}

TEST(FollowerCore, no_progress_for_the_stall_timeout_stops_with_where_it_stalled) {
  // Wheels held: the robot never moves, whatever is commanded.
  for (const double timeout_s : {5.0, 0.0}) {
    FollowerSettings s;
    s.controller = "tracking";
    s.pose_jump_m = 0.0;
    s.stall_timeout_s = timeout_s;
    Rig rig(s);
    rig.core.set_trajectory(straight(), 1);
    for (int i = 0; i < 245; ++i) {  // 4.9 s
      rig.tick();
    }
    ASSERT_EQ(rig.core.state(), FollowerState::kFollowing) << timeout_s;
    for (int i = 0; i < 50; ++i) {  // 1 s more
      rig.tick();
    }
    if (timeout_s == 0.0) {
      EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);  // off
      continue;
    }
    EXPECT_EQ(rig.core.state(), FollowerState::kStopped);
    EXPECT_EQ(rig.core.reason(), "stalled: no progress for 5 s at 0.000 of 1.000 m");
    EXPECT_EQ(rig.tick(), Twist{});
  }
}

// A planned crawl is no stall: the stall clock allows what the plan takes for the next 5 mm
// (here the first 5 mm are planned to take 8 s), then stops as before.
TEST(FollowerCore, a_planned_slow_stretch_is_not_a_stall) {
  FollowerSettings s;
  s.controller = "tracking";
  s.pose_jump_m = 0.0;
  Rig rig(s);  // wheels held: the pose never moves
  std::vector<TrajectorySample> slow = straight();
  for (TrajectorySample& q : slow) {
    q.t_s += q.s_m <= 0.005 ? q.s_m / 0.005 * 8.0 : 8.0;  // 5 mm at 0.6 mm/s, then as before
  }
  rig.core.set_trajectory(slow, 1);
  for (int i = 0; i < 600; ++i) {  // 12 s: 5 s + the plan's 8 s not yet over
    rig.tick();
  }
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing) << rig.core.reason();
  for (int i = 0; i < 100; ++i) {  // 2 s more
    rig.tick();
  }
  EXPECT_EQ(rig.core.state(), FollowerState::kStopped);
  EXPECT_EQ(rig.core.reason().rfind("stalled: no progress", 0), 0u) << rig.core.reason();
}

TEST(FollowerCore, a_new_gesture_brakes_to_rest_within_the_limits_and_drops_the_path) {
  FollowerSettings s;
  s.controller = "tracking";  // drives off at once, whatever the pose
  s.pose_jump_m = 0.0;
  Rig rig(s);
  rig.core.set_trajectory(straight(), 4, 11u);
  for (int i = 0; i < 50; ++i) {
    rig.tick();
  }
  const double cruising = rig.tick().v_m_s;
  ASSERT_GT(cruising, 0.2);
  // The stroke this trajectory was planned from, delivered late: nothing changes.
  const uint64_t changes = rig.core.changes();
  rig.core.on_gesture(11);
  EXPECT_EQ(rig.core.changes(), changes);
  EXPECT_GT(rig.tick().v_m_s, 0.2);
  rig.core.on_gesture(12);
  EXPECT_EQ(rig.core.state(), FollowerState::kIdle);
  EXPECT_EQ(rig.core.reason(), "new gesture");
  std::vector<double> v{cruising};
  for (int i = 0; i < 60; ++i) {
    const Twist t = rig.tick();
    EXPECT_EQ(t.w_rad_s, 0.0);
    v.push_back(t.v_m_s);
  }
  for (size_t i = 1; i < v.size(); ++i) {
    EXPECT_LE(v[i - 1] - v[i], 0.6 * 0.02 + 1e-9) << i;  // a_decel 0.6 m/s^2
    EXPECT_LE(v[i], v[i - 1]) << i;
  }
  EXPECT_GT(v[5], 0.0);  // a ramp, not a step to zero
  EXPECT_EQ(v.back(), 0.0);
  EXPECT_EQ(rig.core.state(), FollowerState::kIdle);
  EXPECT_EQ(rig.core.reason(), "new gesture");
  // The same stroke again (a latched sample delivered twice) and at rest: nothing changes.
  rig.core.on_gesture(12);
  EXPECT_EQ(rig.tick(), Twist{});
  // The trajectory planned from the new stroke at the rest pose starts the robot again.
  rig.core.set_trajectory(straight(), 5, 12u);
  rig.tick();
  EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
  EXPECT_EQ(rig.core.trajectory_id(), 5u);
  // An idle follower has nothing to brake.
  FollowerCore idle{FollowerSettings{}};
  idle.on_gesture(3);
  EXPECT_EQ(idle.state(), FollowerState::kIdle);
  EXPECT_EQ(idle.changes(), 0u);
  // A finished robot is at rest already: a new stroke leaves FINISHED as it is.
  airpath::control::sim::LoopSettings loop;
  const auto path = straight();
  loop.robot.x_m = path.front().x_m;
  loop.robot.y_m = path.front().y_m;
  loop.robot.yaw_rad = path.front().yaw_rad;
  airpath::control::sim::ClosedLoop cl(FollowerSettings{}, loop);
  cl.run_until(loop.warmup_s);
  cl.follower().set_trajectory(path, 1);
  ASSERT_TRUE(cl.run_while_following(60.0));
  ASSERT_EQ(cl.follower().state(), FollowerState::kFinished);
  const uint64_t finished_changes = cl.follower().changes();
  cl.follower().on_gesture(4);
  EXPECT_EQ(cl.follower().state(), FollowerState::kFinished);
  EXPECT_EQ(cl.follower().changes(), finished_changes);
}

namespace {

// Two straight legs of 0.5 m at 90 deg joined by a planned corner (sim::make_cornered_trajectory).
airpath::control::sim::CorneredTrajectory right_angle() {
  std::vector<std::vector<Vec2>> legs(2);
  for (int i = 0; i <= 5; ++i) {
    legs[0].push_back({0.1 * i, 0.0});
    legs[1].push_back({0.5, 0.1 * i});
  }
  airpath::planning::TrajectoryLimits l;
  l.v_max_m_s = 0.3;
  return airpath::control::sim::make_cornered_trajectory(legs, l);
}

}  // namespace

TEST(SplitAtCorners, cuts_at_each_corner_and_rebases_every_piece_after_the_first) {
  using airpath::control::split_at_corners;
  const auto c = right_angle();
  const size_t k = c.corners[0].index;
  EXPECT_NEAR(c.corners[0].turn_rad, std::acos(0.0), 1e-9);
  EXPECT_GT(c.corners[0].turn_s, 0.0);
  const auto pieces = split_at_corners(c.samples, c.corners);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0].ref.samples().size(), k + 1);
  EXPECT_EQ(pieces[1].ref.samples().size(), c.samples.size() - k - 1);
  EXPECT_EQ(pieces[0].s0_m, 0.0);
  EXPECT_DOUBLE_EQ(pieces[1].s0_m, c.samples[k].s_m);
  EXPECT_NEAR(pieces[0].ref.goal().x_m, 0.5, 1e-9);
  EXPECT_EQ(pieces[0].ref.goal().v_m_s, 0.0);
  EXPECT_EQ(pieces[1].ref.samples().front().s_m, 0.0);
  EXPECT_EQ(pieces[1].ref.samples().front().t_s, 0.0);
  EXPECT_NEAR(pieces[1].ref.samples().front().yaw_rad, std::acos(0.0), 1e-9);
  EXPECT_NEAR(pieces[1].s0_m + pieces[1].ref.length_m(), c.samples.back().s_m, 1e-12);
  // The second piece's timing is the plan's after the turn.
  EXPECT_NEAR(pieces[1].ref.duration_s(),
              c.samples.back().t_s - c.samples[k].t_s - c.corners[0].turn_s, 1e-9);
  // No corners: one piece, the samples as they were.
  const auto whole = split_at_corners(c.samples, {});
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_EQ(whole[0].ref.samples().size(), c.samples.size());
  EXPECT_EQ(whole[0].ref.duration_s(), c.samples.back().t_s);
  // Two corners in a row (a piece of zero length): one turn.
  auto twice = c.samples;
  twice.insert(twice.begin() + static_cast<std::ptrdiff_t>(k) + 1, twice[k + 1]);
  for (size_t i = k + 2; i < twice.size(); ++i) {
    twice[i].t_s += 0.5;
  }
  const std::vector<airpath::planning::TrajectoryCorner> two{{k, 1.0, 0.5}, {k + 1, 0.57, 0.5}};
  EXPECT_EQ(split_at_corners(twice, two).size(), 2u);
}

TEST(FollowerCore, corners_that_do_not_fit_the_points_are_refused_and_the_old_trajectory_kept) {
  const auto c = right_angle();
  const size_t k = c.corners[0].index;
  Rig rig;
  rig.core.set_trajectory(straight(), 1);
  rig.tick();
  const auto refused = [&](std::vector<airpath::planning::TrajectoryCorner> corners,
                           const std::string& says) {
    try {
      rig.core.set_trajectory(c.samples, 2, std::nullopt, std::move(corners));
      ADD_FAILURE() << "accepted; expected: " << says;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
    EXPECT_EQ(rig.core.trajectory_id(), 1u);
    EXPECT_EQ(rig.core.corner_count(), 0u);
    EXPECT_EQ(rig.core.state(), FollowerState::kFollowing);
  };
  refused({{k, 1.57, 1.0}, {k, 1.57, 1.0}}, "corner 2 (sample " + std::to_string(k) +
                                              "): corner indices must increase");
  refused({{c.samples.size() - 1, 0.0, 0.0}}, "index + 1 is not one of the");
  refused({{k - 1, 1.57, 1.0}}, "(must be the same place)");
  rig.core.set_trajectory(c.samples, 3, std::nullopt, c.corners);
  EXPECT_EQ(rig.core.trajectory_id(), 3u);
  EXPECT_EQ(rig.core.corner_count(), 1u);
  EXPECT_EQ(rig.core.corners_passed(), 0u);
}
