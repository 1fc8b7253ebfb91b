// Copyright 2026 airpath developers. Apache-2.0.
// Follow mode in the closed loop: a leader on a line or a circle, seen like a mocap body.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "airpath_control/follow_core.hpp"
#include "airpath_control/sim_loop.hpp"

using airpath::control::FollowerSettings;
using airpath::control::FollowerState;
using airpath::control::TargetEstimator;
using airpath::control::Twist;
using airpath::control::Vec2;
namespace sim = airpath::control::sim;

namespace {

FollowerSettings follow_settings() {
  FollowerSettings s;
  s.follow_mode = true;
  s.follow.standoff_m = 0.5;
  return s;
}

// Runs until 'end_s' and returns the largest |distance - stand-off| after 'settle_s'.
double worst_standoff_error(sim::ClosedLoop& cl, const std::function<Vec2(double)>& leader,
                            double settle_s, double end_s) {
  double worst = 0.0;
  while (cl.now_s() < end_s) {
    cl.run_until(cl.now_s() + 0.01);
    if (cl.now_s() >= settle_s) {
      const Vec2 q = leader(cl.now_s());
      const double d = std::hypot(q.x - cl.truth().x_m, q.y - cl.truth().y_m);
      worst = std::max(worst, std::abs(d - 0.5));
    }
  }
  return worst;
}

}  // namespace

TEST(TargetEstimator, fits_position_and_velocity_of_a_moving_target) {
  TargetEstimator e(0.3);
  for (int i = 0; i <= 36; ++i) {
    const double t = i / 120.0;
    e.add({1.0 + 0.2 * t, -0.1 * t}, static_cast<int64_t>(t * 1e9));
  }
  const auto est = e.at(static_cast<int64_t>(0.4e9));
  ASSERT_TRUE(est);
  EXPECT_NEAR(est->velocity.x, 0.2, 1e-9);
  EXPECT_NEAR(est->velocity.y, -0.1, 1e-9);
  EXPECT_NEAR(est->position.x, 1.0 + 0.2 * 0.4, 1e-9);  // extrapolated
}

TEST(Follow, keeps_the_standoff_within_2_cm_behind_a_leader_on_a_line) {
  // Leader from (1, 0) along +x at 0.2 m/s; the robot at rest at the origin.
  const auto leader = [](double t) { return Vec2{1.0 + 0.2 * t, 0.0}; };
  sim::ClosedLoop cl(follow_settings(), sim::LoopSettings{});
  cl.set_target([&](double t) { return std::optional<Vec2>(leader(t)); });
  EXPECT_LE(worst_standoff_error(cl, leader, 8.0, 20.0), 0.02);
  EXPECT_EQ(cl.follower().state(), FollowerState::kFollowing);
  EXPECT_NEAR(cl.truth().v_m_s, 0.2, 0.01);
}

TEST(Follow, keeps_the_standoff_within_2_cm_behind_a_leader_on_a_circle) {
  // Leader on a circle of radius 1 m around (0, 1) at 0.15 m/s, counter-clockwise from the
  // origin; the robot starts 0.8 m behind it on the tangent.
  const auto leader = [](double t) {
    const double a = 0.15 * t - std::numbers::pi / 2.0;
    return Vec2{std::cos(a), 1.0 + std::sin(a)};
  };
  sim::LoopSettings loop;
  loop.robot.x_m = -0.8;
  sim::ClosedLoop cl(follow_settings(), loop);
  cl.set_target([&](double t) { return std::optional<Vec2>(leader(t)); });
  EXPECT_LE(worst_standoff_error(cl, leader, 10.0, 40.0), 0.02);
}

TEST(Follow, stale_target_gives_zero_commands) {
  FollowerSettings s = follow_settings();
  s.pose_timeout_s = 0.2;
  bool visible = true;
  sim::ClosedLoop cl(s, sim::LoopSettings{});
  cl.set_target([&](double t) {
    return visible ? std::optional<Vec2>(Vec2{1.0 + 0.2 * t, 0.0}) : std::nullopt;
  });
  cl.run_until(3.0);
  ASSERT_GT(cl.truth().v_m_s, 0.1);
  visible = false;
  cl.run_until(3.3);
  EXPECT_EQ(cl.follower().state(), FollowerState::kIdle);
  EXPECT_EQ(cl.follower().reason(), "stale target");
  EXPECT_EQ(cl.ticks().back().command, Twist{});
}
