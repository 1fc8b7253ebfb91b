// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "airpath_mocap/pose_fusion_core.hpp"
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

// The map position and orientation of rigid body 1 as the client would read them.
mocap::Vec3 body_position(const natnet::FrameOfData& f, const mocap::AxisMap& axes = {}) {
  const auto& rb = f.rigid_bodies.at(0);
  return axes.apply(mocap::Vec3{rb.position_m[0], rb.position_m[1], rb.position_m[2]});
}
mocap::Quat body_orientation(const natnet::FrameOfData& f, const mocap::AxisMap& axes = {}) {
  const auto& rb = f.rigid_bodies.at(0);
  return axes.apply(mocap::Quat{rb.orientation_xyzw[0], rb.orientation_xyzw[1],
                                rb.orientation_xyzw[2], rb.orientation_xyzw[3]});
}
mocap::Pose2 body_pose(const natnet::FrameOfData& f, const mocap::AxisMap& axes = {}) {
  const mocap::Vec3 p = body_position(f, axes);
  return {p[0], p[1], mocap::yaw_of(body_orientation(f, axes))};
}

// Seconds since the simulator's start (its clock starts at one second of ticks).
double seconds_at(uint64_t ticks, const mocap::SimMotiveSettings& s) {
  return static_cast<double>(ticks) / static_cast<double>(s.clock_frequency_hz) - 1.0;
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

// The streamed rigid body is ground truth ⊕ body_to_base⁻¹: PoseFusion's transform with the same
// offsets gives base_link back within float precision, with zero offsets it does not.
TEST(MotiveSimulator, body_to_base_offsets_are_recovered_by_pose_fusion_with_the_same_offsets) {
  mocap::SimMotiveSettings s = quiet();
  s.body_to_base = {-0.08, 0.03, 0.2};  // the markers' centroid 8 cm ahead of the axle, turned
  mocap::MotiveSimulator sim(s, 0);
  mocap::PoseFilterConfig same;
  same.body_to_base = s.body_to_base;
  const mocap::PoseFilter fusion(same);
  const mocap::PoseFilter nominal({});
  // base_link drives a line and turns: linear in time, so the interpolated truth is exact.
  const auto truth = [](int64_t t) {
    const double ts = 1e-9 * static_cast<double>(t);
    return mocap::Pose2{1.5 - 0.3 * ts, -0.5 + 0.2 * ts, mocap::wrap_angle(-2.5 + 1.1 * ts)};
  };
  natnet::FrameOfData f;
  double worst_m = 0.0;
  double worst_rad = 0.0;
  double nominal_best_m = 1.0;
  sim.add_ground_truth(0, truth(0), 0.36, 1.1);
  for (uint64_t k = 1; k < 600; ++k) {  // 5 s: headings from -2.5 rad round to +3 rad
    sim.add_ground_truth(sim.due_ns(k), truth(sim.due_ns(k)), 0.36, 1.1);
    ASSERT_TRUE(sim.make_frame(k, sim.due_ns(k), f));
    const mocap::Pose2 want =
        truth(static_cast<int64_t>(std::llround(1e9 * seconds_at(f.camera_mid_exposure_ticks, s))));
    const mocap::Pose2 got = fusion.base_from_body(body_position(f), body_orientation(f));
    worst_m = std::max(worst_m, std::hypot(got.x_m - want.x_m, got.y_m - want.y_m));
    worst_rad = std::max(worst_rad, std::abs(mocap::wrap_angle(got.yaw_rad - want.yaw_rad)));
    const mocap::Pose2 raw = nominal.base_from_body(body_position(f), body_orientation(f));
    nominal_best_m = std::min(nominal_best_m, std::hypot(raw.x_m - want.x_m, raw.y_m - want.y_m));
  }
  EXPECT_LT(worst_m, 2e-6);  // float32 positions of about 2 m
  EXPECT_LT(worst_rad, 2e-6);
  EXPECT_GT(nominal_best_m, 0.08);  // |(-0.08, 0.03)| = 85 mm
}

TEST(MotiveSimulator, latency_jitter_stays_within_bounds_frames_in_order_and_is_reported) {
  mocap::SimMotiveSettings s = quiet();
  s.latency_s = 0.005;
  s.latency_jitter_s = 0.003;
  mocap::MotiveSimulator sim(s, 0);
  natnet::FrameOfData f;
  double lo = 1.0;
  double hi = 0.0;
  double sum = 0.0;
  uint64_t last_exposure = 0;
  int32_t last_number = -1;
  const int frames = 2400;
  for (int k = 0; k < frames; ++k) {
    const int64_t t = sim.due_ns(k);
    sim.add_ground_truth(t, {0.05 * 1e-9 * static_cast<double>(t), 0.0, 0.0}, 0.05, 0.0);
    ASSERT_TRUE(sim.make_frame(k, t, f));
    const double latency =
        static_cast<double>(f.transmit_ticks - f.camera_mid_exposure_ticks) / 1e7;
    lo = std::min(lo, latency);
    hi = std::max(hi, latency);
    sum += latency;
    ASSERT_GT(f.frame_number, last_number);
    ASSERT_GT(f.camera_mid_exposure_ticks, last_exposure) << "frame " << k;
    ASSERT_LE(f.camera_mid_exposure_ticks, f.camera_data_received_ticks);
    ASSERT_LE(f.camera_data_received_ticks, f.transmit_ticks);
    last_number = f.frame_number;
    last_exposure = f.camera_mid_exposure_ticks;
    // What the stamps report really happened: the body is where the truth was at that exposure.
    if (k > 0) {  // frame 0 was exposed before the first truth sample
      ASSERT_NEAR(body_pose(f).x_m, 0.05 * seconds_at(f.camera_mid_exposure_ticks, s), 1e-6);
    }
  }
  EXPECT_GE(lo, 0.002 - 1e-7);
  EXPECT_LE(hi, 0.008 + 1e-7);
  EXPECT_LT(lo, 0.0022);  // uniform: 2400 frames reach both ends
  EXPECT_GT(hi, 0.0078);
  EXPECT_NEAR(sum / frames, 0.005, 0.0002);
}

TEST(MotiveSimulator, unreported_latency_is_in_the_pose_but_not_in_the_stamps) {
  mocap::SimMotiveSettings s = quiet();
  s.latency_s = 0.005;
  s.unreported_latency_s = 0.020;
  mocap::MotiveSimulator sim(s, 0);
  natnet::FrameOfData f;
  for (int k = 0; k < 240; ++k) {
    const int64_t t = sim.due_ns(k);
    sim.add_ground_truth(t, {0.5 * 1e-9 * static_cast<double>(t), 0.0, 0.0}, 0.5, 0.0);
    ASSERT_TRUE(sim.make_frame(k, t, f));
  }
  // Reported: transmit - mid-exposure = latency_s only.
  EXPECT_EQ(f.transmit_ticks - f.camera_mid_exposure_ticks, 50'000u);
  // Sent at 'due', but the pose is that of 25 ms before it (0.5 m/s x 25 ms = 12.5 mm).
  const double due_s = 1e-9 * static_cast<double>(sim.due_ns(239));
  EXPECT_NEAR(body_pose(f).x_m, 0.5 * (due_s - 0.025), 2e-6);
  EXPECT_NEAR(seconds_at(f.transmit_ticks, s), due_s - 0.020, 1e-6);
}

TEST(MotiveSimulator, volume_scale_and_yaw_move_every_position_about_the_origin) {
  mocap::SimMotiveSettings s = quiet();
  s.volume_scale = 1.0005;  // 0.05 %
  s.volume_yaw_rad = 0.01;
  mocap::MotiveSimulator sim(s, 0);
  sim.add_ground_truth(0, {2.0, 1.0, 0.3}, 0.0, 0.0);
  natnet::FrameOfData f;
  ASSERT_TRUE(sim.make_frame(0, 0, f));
  const mocap::Vec3 p = body_position(f);
  const double c = std::cos(0.01), sn = std::sin(0.01);
  EXPECT_NEAR(p[0], 1.0005 * (c * 2.0 - sn * 1.0), 1e-6);
  EXPECT_NEAR(p[1], 1.0005 * (sn * 2.0 + c * 1.0), 1e-6);
  EXPECT_NEAR(p[2], 1.0005 * s.body_height_m, 1e-7);
  EXPECT_NEAR(std::hypot(p[0], p[1]), 1.0005 * std::hypot(2.0, 1.0), 1e-6);  // 1.1 mm longer
  EXPECT_NEAR(body_pose(f).yaw_rad, 0.31, 1e-6);
  // The markers are measured in the same volume: 0.05 % farther apart, as in the definitions.
  const auto d = sim.model_definitions().rigid_bodies.at(0).marker_positions_m;
  const auto& m = f.labeled_markers;
  ASSERT_EQ(m.size(), 4u);
  const auto dist = [](const natnet::Vec3f& a, const natnet::Vec3f& b) {
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  };
  const mocap::Vec3 a = s.markers_m[0], b = s.markers_m[1];
  const double nominal = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  EXPECT_NEAR(dist(m[0].position_m, m[1].position_m), 1.0005 * nominal, 1e-6);
  EXPECT_NEAR(dist(d[0], d[1]), 1.0005 * nominal, 1e-7);
}
