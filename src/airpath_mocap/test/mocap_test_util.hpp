// Copyright 2026 airpath developers. Apache-2.0.
// Helpers shared by the airpath_mocap tests.
#ifndef AIRPATH_MOCAP__TEST__MOCAP_TEST_UTIL_HPP_
#define AIRPATH_MOCAP__TEST__MOCAP_TEST_UTIL_HPP_

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include "airpath_mocap/frames_core.hpp"
#include "airpath_mocap/natnet_core.hpp"

namespace airpath::mocap::test {

inline std::vector<uint8_t> read_fixture(const std::string& name) {
  std::ifstream in(std::string(AIRPATH_MOCAP_FIXTURES) + "/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A frame with something in every section, for round trips.
inline natnet::FrameOfData rich_frame() {
  using natnet::Vec3f;
  natnet::FrameOfData f;
  f.frame_number = 4242;
  const std::vector<Vec3f> m3{{0.1F, 0.2F, 0.3F}, {-0.4F, 0.5F, -0.6F}, {0.7F, -0.8F, 0.9F}};
  f.marker_sets = {{"robot", m3}, {"all", m3}};
  f.other_markers_m = {{1.0F, 2.0F, 3.0F}, {-1.5F, 0.25F, 4.0F}};
  auto body = [&](int32_t id, float x, int16_t params) {
    natnet::RigidBody rb;
    rb.id = id;
    rb.position_m = {x, 0.5F * x, -x};
    rb.orientation_xyzw = {0.1F, -0.2F, 0.3F, 0.927362F};
    rb.marker_positions_m = m3;
    rb.marker_ids = {1, 2, 3};
    rb.marker_sizes_m = {0.014F, 0.015F, 0.016F};
    rb.mean_error_m = 0.00025F;
    rb.params = params;
    return rb;
  };
  f.rigid_bodies = {body(1, 0.25F, 1), body(7, -1.5F, 0)};
  f.skeletons = {{3, {body((3 << 16) | 1, 0.1F, 1), body((3 << 16) | 2, 0.2F, 1)}}};
  natnet::Asset a;
  a.id = 9;
  a.rigid_bodies = {body(9001, 0.3F, 1), body(9002, 0.4F, 0)};
  a.markers = {{1, {0.1F, 0.1F, 0.1F}, 0.012F, 3, 0.0001F},
               {2, {0.2F, 0.2F, 0.2F}, 0.013F, 0, 0.0002F},
               {3, {0.3F, 0.3F, 0.3F}, 0.014F, 1, 0.0003F}};
  f.assets = {a};
  for (int i = 0; i < 4; ++i) {
    natnet::LabeledMarker lm;
    lm.id = (1 << 16) | (i + 1);
    lm.position_m = {0.1F * static_cast<float>(i), 1.0F, -0.5F};
    lm.size_m = 0.014F;
    lm.params = static_cast<int16_t>(0x04 | (i == 2 ? 0x01 : 0));
    lm.residual_m = 0.0003F * static_cast<float>(i);
    f.labeled_markers.push_back(lm);
  }
  f.force_plates = {{1, {{1.0F, 2.0F, 3.0F}, {4.0F, 5.0F, 6.0F}}}};
  f.devices = {{2, {{0.5F, -0.5F}}}};
  f.legacy_latency = 12.5F;
  f.timecode = 0x01020304;
  f.timecode_subframe = 5;
  f.timestamp_s = 123.456789012;
  f.camera_mid_exposure_ticks = 1'000'000;
  f.camera_data_received_ticks = 1'045'000;
  f.transmit_ticks = 1'054'000;
  f.precision_timestamp_s = 1'700'000'000;
  f.precision_timestamp_fraction = 123'456;
  f.params = 0x02;
  return f;
}

/// Model definitions with every description type.
inline natnet::ModelDefinitions rich_model_definitions() {
  natnet::ModelDefinitions d;
  d.marker_sets = {{"robot", {"robot_1", "robot_2", "robot_3"}},
                   {"all", {"robot_1", "robot_2", "robot_3"}}};
  natnet::RigidBodyDescription rb;
  rb.name = "robot";
  rb.id = 1;
  rb.parent_id = -1;
  rb.offset_m = {0.0F, 0.01F, 0.02F};
  rb.rotation_offset_xyzw = {0.0F, 0.0F, 0.70710677F, 0.70710677F};
  rb.marker_positions_m = {{0.1F, 0.0F, 0.0F}, {-0.05F, 0.07F, 0.0F}, {-0.05F, -0.07F, 0.0F}};
  rb.marker_required_labels = {0, 0, 5};
  rb.marker_names = {"Marker1", "Marker2", "Marker3"};
  natnet::RigidBodyDescription other = rb;
  other.name = "wand";
  other.id = 2;
  d.rigid_bodies = {rb, other};
  natnet::RigidBodyDescription bone = rb;
  bone.name = "hip";
  bone.id = 1;
  d.skeletons = {{"walker", 3, {bone, bone}}};
  natnet::ForcePlateDescription fp;
  fp.id = 1;
  fp.serial = "FP-123";
  fp.width_m = 0.6F;
  fp.length_m = 0.4F;
  fp.origin_m = {0.0F, 0.0F, 0.04F};
  fp.calibration_matrix[0] = 1.0F;
  fp.calibration_matrix[143] = 2.0F;
  fp.corners_m = {0, 0, 0, 0.6F, 0, 0, 0.6F, 0.4F, 0, 0, 0.4F, 0};
  fp.plate_type = 2;
  fp.channel_data_type = 1;
  fp.channel_names = {"Fx", "Fy", "Fz"};
  d.force_plates = {fp};
  d.devices = {{5, "NI-DAQ", "DAQ-9", 1, 1, {"ai0", "ai1"}}};
  d.cameras = {{"Prime13 #1", {1.0F, 2.5F, -3.0F}, {0.0F, 0.38268343F, 0.0F, 0.9238795F}}};
  natnet::AssetDescription a;
  a.name = "trolley";
  a.asset_type = 1;
  a.id = 9;
  a.rigid_bodies = {rb};
  a.markers = {{"m1", 1, {0.1F, 0.0F, 0.0F}, 0.014F, 0}, {"m2", 2, {0.0F, 0.1F, 0.0F}, 0.014F, 1}};
  d.assets = {a};
  return d;
}

/// Every version the codec lays out differently.
inline std::vector<natnet::Version> all_versions() {
  std::vector<natnet::Version> v;
  for (const auto& [ma, mi] : std::vector<std::pair<int, int>>{{2, 0},
                                                               {2, 1},
                                                               {2, 3},
                                                               {2, 5},
                                                               {2, 6},
                                                               {2, 7},
                                                               {2, 9},
                                                               {2, 11},
                                                               {3, 0},
                                                               {3, 1},
                                                               {4, 0},
                                                               {4, 1},
                                                               {4, 2}}) {
    v.push_back({static_cast<uint8_t>(ma), static_cast<uint8_t>(mi), 0, 0});
  }
  return v;
}

/// A robot going round a circle of 'radius_m' at 'speed_m_s', heading along it (map frame).
struct Circle {
  double radius_m = 1.0;
  double speed_m_s = 0.3;
  Pose2 at(double t_s) const {
    const double a = speed_m_s / radius_m * t_s;
    return {radius_m * std::cos(a), radius_m * std::sin(a), wrap_angle(a + std::numbers::pi / 2)};
  }
  double w_rad_s() const { return speed_m_s / radius_m; }
};

/// A DDS domain id for this test process (tests of several packages run side by side).
inline int test_domain_id() {
  return 1 + static_cast<int>(getpid() % 200);
}

/// A loopback address of this test process only (127.0.0.0/8 is all loopback on Linux), so
/// ports 1510/1511 never collide with another test or a real Motive.
inline std::string test_loopback_address(int salt = 0) {
  const int p = static_cast<int>(getpid());
  return "127.77." + std::to_string((p >> 8) & 0xFF) + "." + std::to_string(1 + (p + salt) % 250);
}

}  // namespace airpath::mocap::test

#endif  // AIRPATH_MOCAP__TEST__MOCAP_TEST_UTIL_HPP_
