// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "airpath_mocap/sim_motive_core.hpp"

namespace mocap = airpath::mocap;
namespace natnet = airpath::mocap::natnet;

namespace {

constexpr int64_t kMs = 1'000'000;

mocap::SimMotiveSettings quiet() {
  mocap::SimMotiveSettings s;
  s.position_noise_m = 0.0;
  s.orientation_noise_rad = 0.0;
  return s;
}

// The map pose of rigid body 1 as the client would read it.
mocap::Pose2 body_pose(const natnet::FrameOfData& f, const mocap::AxisMap& axes = {}) {
  const auto& rb = f.rigid_bodies.at(0);
  const mocap::Vec3 p =
      axes.apply(mocap::Vec3{rb.position_m[0], rb.position_m[1], rb.position_m[2]});
  const mocap::Quat q = axes.apply(mocap::Quat{rb.orientation_xyzw[0], rb.orientation_xyzw[1],
                                               rb.orientation_xyzw[2], rb.orientation_xyzw[3]});
  return {p[0], p[1], mocap::yaw_of(q)};
}

}  // namespace

TEST(MotiveSimulator, samples_ground_truth_at_the_exposure_time) {
  mocap::SimMotiveSettings s = quiet();
  s.latency_s = 0.010;
  mocap::MotiveSimulator sim(s, 0);
  sim.add_ground_truth(0, {0.0, 0.0, 0.0}, 0.0, 0.0);
  sim.add_ground_truth(100 * kMs, {1.0, 2.0, 0.5}, 0.0, 0.0);
  natnet::FrameOfData f;
  // Frame 7 is due at 7 / 120 s = 58.33 ms and exposed 10 ms earlier: 48.33 % of the way.
  ASSERT_TRUE(sim.make_frame(7, sim.due_ns(7), f));
  const mocap::Pose2 p = body_pose(f);
  const double a = (7.0 / 120.0 - 0.010) / 0.1;
  EXPECT_NEAR(p.x_m, a * 1.0, 1e-6);
  EXPECT_NEAR(p.y_m, a * 2.0, 1e-6);
  EXPECT_NEAR(p.yaw_rad, a * 0.5, 1e-6);
  EXPECT_TRUE(f.rigid_bodies[0].tracking_valid());
  EXPECT_EQ(f.frame_number, mocap::MotiveSimulator::kFirstFrameNumber + 7);
  EXPECT_DOUBLE_EQ(f.timestamp_s, f.frame_number / 120.0);  // Motive: frame / rate
  // Camera stamps: 10 MHz clock, transmit - mid-exposure = latency.
  EXPECT_EQ(f.transmit_ticks - f.camera_mid_exposure_ticks, 100'000u);
  EXPECT_GT(f.camera_data_received_ticks, f.camera_mid_exposure_ticks);
  EXPECT_LT(f.camera_data_received_ticks, f.transmit_ticks);
  // Y-up on the wire: the body's height is Motive's y.
  EXPECT_NEAR(f.rigid_bodies[0].position_m[1], s.body_height_m, 1e-6);
}

TEST(MotiveSimulator, markers_labeled_markers_and_model_definitions_agree) {
  mocap::MotiveSimulator sim(quiet(), 0);
  sim.add_ground_truth(0, {0.5, -0.25, 1.0}, 0.0, 0.0);
  natnet::FrameOfData f;
  ASSERT_TRUE(sim.make_frame(0, 0, f));
  const auto defs = sim.model_definitions();
  ASSERT_EQ(defs.rigid_bodies.size(), 1u);
  const auto& d = defs.rigid_bodies[0];
  EXPECT_EQ(d.name, "kobuki");
  ASSERT_EQ(d.marker_positions_m.size(), 4u);
  EXPECT_EQ(d.marker_names.size(), 4u);  // 4.1: names
  ASSERT_EQ(f.labeled_markers.size(), 4u);
  ASSERT_EQ(f.marker_sets.size(), 2u);
  EXPECT_EQ(f.marker_sets[1].name, "all");
  // Each labeled marker = body pose applied to its model-definition position (all Motive frame).
  const auto& rb = f.rigid_bodies[0];
  const mocap::Quat q{rb.orientation_xyzw[0], rb.orientation_xyzw[1], rb.orientation_xyzw[2],
                      rb.orientation_xyzw[3]};
  for (size_t i = 0; i < 4; ++i) {
    const auto& m = d.marker_positions_m[i];
    const mocap::Vec3 r = mocap::rotate(q, mocap::Vec3{m[0], m[1], m[2]});
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(f.labeled_markers[i].position_m[k], rb.position_m[k] + r[k], 1e-5);
    }
    EXPECT_EQ(f.labeled_markers[i].model_id(), 1);
    EXPECT_EQ(f.labeled_markers[i].marker_id(), static_cast<int32_t>(i + 1));
  }
}

TEST(MotiveSimulator, injects_flips_at_the_configured_rate) {
  mocap::SimMotiveSettings s = quiet();
  s.flip_probability = 0.01;
  mocap::MotiveSimulator sim(s, 0);
  sim.add_ground_truth(0, {0.0, 0.0, 0.3}, 0.0, 0.0);
  natnet::FrameOfData f;
  int flips = 0;
  const int frames = 20000;
  for (int k = 0; k < frames; ++k) {
    sim.add_ground_truth(sim.due_ns(k), {0.0, 0.0, 0.3}, 0.0, 0.0);
    ASSERT_TRUE(sim.make_frame(k, sim.due_ns(k), f));
    const double yaw = body_pose(f).yaw_rad;
    if (std::abs(mocap::wrap_angle(yaw - 0.3 - std::numbers::pi)) < 1e-4) {
      ++flips;
    } else {
      ASSERT_NEAR(yaw, 0.3, 1e-4);
    }
  }
  EXPECT_EQ(static_cast<uint64_t>(flips), sim.counters().flipped_frames);
  // Binomial(20000, 0.01): 200 +- 14 (1 sigma).
  EXPECT_GT(flips, 140);
  EXPECT_LT(flips, 260);
}

TEST(MotiveSimulator, dropouts_have_the_configured_length_and_period) {
  mocap::SimMotiveSettings s = quiet();
  s.dropout_s = 0.5;
  s.dropout_start_s = 1.0;
  s.dropout_every_s = 2.0;
  mocap::MotiveSimulator sim(s, 0);
  natnet::FrameOfData f;
  int dropped = 0;
  int first_dropped = -1;
  for (int k = 0; k < 120 * 4; ++k) {  // 4 s: dropouts at [1, 1.5) and [3, 3.5)
    if (!sim.make_frame(k, sim.due_ns(k), f)) {
      ++dropped;
      if (first_dropped < 0) {
        first_dropped = k;
      }
    }
  }
  EXPECT_EQ(first_dropped, 120);
  EXPECT_EQ(dropped, 2 * 60);
  EXPECT_EQ(sim.counters().frames_dropped, 120u);
}

TEST(MotiveSimulator, a_dropout_from_motion_waits_for_the_robot_to_move) {
  mocap::SimMotiveSettings s = quiet();
  s.dropout_s = 0.5;
  s.dropout_start_s = 1.0;
  s.dropout_from_motion = true;
  mocap::MotiveSimulator sim(s, 0);
  natnet::FrameOfData f;
  int first_dropped = -1;
  int dropped = 0;
  for (int k = 0; k < 120 * 6; ++k) {  // 6 s; the robot stands for 2.5 s, then drives
    const int64_t t = sim.due_ns(k);
    const bool moving = k >= 300;
    sim.add_ground_truth(t, mocap::Pose2{moving ? 0.1 * (k - 300) / 120.0 : 0.0, 0.0, 0.0},
                         moving ? 0.1 : 0.0, 0.0);
    if (!sim.make_frame(k, t, f)) {
      ++dropped;
      if (first_dropped < 0) {
        first_dropped = k;
      }
    }
  }
  // From the first moving sample (frame 300, 2.5 s) plus 1 s: [3.5, 4) s, once.
  EXPECT_EQ(first_dropped, 300 + 120);
  EXPECT_EQ(dropped, 60);
}

TEST(MotiveSimulator, tracking_loss_and_missing_truth_send_the_body_untracked) {
  mocap::SimMotiveSettings s = quiet();
  s.tracking_loss_rate_hz = 2.0;
  s.tracking_loss_s = 0.1;
  mocap::MotiveSimulator sim(s, 0);
  natnet::FrameOfData f;
  ASSERT_TRUE(sim.make_frame(0, 0, f));
  EXPECT_FALSE(f.rigid_bodies[0].tracking_valid());  // no ground truth yet
  EXPECT_TRUE(f.labeled_markers.empty());
  int untracked = 0;
  const int frames = 120 * 60;
  for (int k = 1; k <= frames; ++k) {
    sim.add_ground_truth(sim.due_ns(k), {1.0, 1.0, 0.0}, 0.0, 0.0);
    ASSERT_TRUE(sim.make_frame(k, sim.due_ns(k), f));
    untracked += f.rigid_bodies[0].tracking_valid() ? 0 : 1;
  }
  // About 2 losses/s x 0.1 s = 20 % of the time.
  EXPECT_GT(untracked, frames / 10);
  EXPECT_LT(untracked, frames * 3 / 10);
}

TEST(MotiveSimulator, server_info_follows_the_version) {
  mocap::SimMotiveSettings s;
  s.version = {2, 9, 0, 0};
  EXPECT_FALSE(mocap::MotiveSimulator(s, 0).server_info().has_connection_info);
  s.version = {3, 0, 0, 0};
  s.multicast = false;
  const auto info = mocap::MotiveSimulator(s, 0).server_info();
  EXPECT_TRUE(info.has_connection_info);
  EXPECT_FALSE(info.is_multicast);
  EXPECT_EQ(info.data_port, 1511);
  EXPECT_EQ(info.multicast_group, (std::array<uint8_t, 4>{239, 255, 42, 99}));
  EXPECT_EQ(info.high_res_clock_frequency, 10'000'000u);
}

TEST(GroundTruthTrack, extrapolates_only_within_the_timeout) {
  mocap::GroundTruthTrack t;
  t.add(0, {0.0, 0.0, 0.0}, 1.0, 0.0);
  const auto p = t.at(100 * kMs, 200 * kMs);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x_m, 0.1, 1e-9);  // 1 m/s for 0.1 s
  EXPECT_FALSE(t.at(300 * kMs, 200 * kMs).has_value());
}

TEST(MotiveSimulator, streams_a_leader_moving_on_its_circle_at_its_speed) {
  mocap::SimMotiveSettings s = quiet();
  s.latency_s = 0.0;
  s.leader.enabled = true;
  s.leader.rigid_body_id = 7;
  s.leader.x_m = 1.0;
  s.leader.y_m = 0.5;
  s.leader.radius_m = 0.8;
  s.leader.speed_m_s = 0.2;
  s.leader.start_s = 1.0;
  mocap::MotiveSimulator sim(s, 0);
  sim.add_ground_truth(0, {0.0, 0.0, 0.0}, 0.0, 0.0);
  const auto leader_at = [&](uint64_t k) {
    natnet::FrameOfData f;
    EXPECT_TRUE(sim.make_frame(k, sim.due_ns(k), f));
    EXPECT_EQ(f.rigid_bodies.size(), 2u);
    std::swap(f.rigid_bodies[0], f.rigid_bodies[1]);
    EXPECT_EQ(f.rigid_bodies[0].id, 7);
    return body_pose(f);
  };
  // Frame 60 (0.5 s): still at the start angle 0, heading +90 deg (counter-clockwise).
  const mocap::Pose2 still = leader_at(60);
  EXPECT_NEAR(still.x_m, 1.8, 1e-6);
  EXPECT_NEAR(still.y_m, 0.5, 1e-6);
  EXPECT_NEAR(still.yaw_rad, std::numbers::pi / 2, 1e-6);
  // Frame 360 (3 s): 2 s of motion = 0.4 m of arc = 0.5 rad.
  const mocap::Pose2 moved = leader_at(360);
  EXPECT_NEAR(moved.x_m, 1.0 + 0.8 * std::cos(0.5), 1e-6);
  EXPECT_NEAR(moved.y_m, 0.5 + 0.8 * std::sin(0.5), 1e-6);
  EXPECT_NEAR(moved.yaw_rad, 0.5 + std::numbers::pi / 2, 1e-6);
  const natnet::ModelDefinitions d = sim.model_definitions();
  ASSERT_EQ(d.rigid_bodies.size(), 2u);
  EXPECT_EQ(d.rigid_bodies[1].id, 7);
  EXPECT_EQ(d.rigid_bodies[1].name, "leader");
}

TEST(LeaderPose, a_line_stops_after_its_length) {
  mocap::LeaderSettings l;
  l.figure = "line";
  l.x_m = 0.0;
  l.y_m = 0.0;
  l.yaw_rad = std::numbers::pi / 2;
  l.speed_m_s = 0.5;
  l.start_s = 0.0;
  l.length_m = 1.0;
  EXPECT_NEAR(mocap::leader_pose(l, 1.0).y_m, 0.5, 1e-12);
  EXPECT_NEAR(mocap::leader_pose(l, 10.0).y_m, 1.0, 1e-12);
  EXPECT_NEAR(mocap::leader_pose(l, 10.0).x_m, 0.0, 1e-12);
}
