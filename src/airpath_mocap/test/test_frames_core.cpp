// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "airpath_mocap/frames_core.hpp"

using airpath::mocap::AxisMap;
using airpath::mocap::Pose2;
using airpath::mocap::Quat;
using airpath::mocap::Vec3;
using airpath::mocap::wrap_angle;
using airpath::mocap::yaw_of;

namespace {

constexpr double kPi = std::numbers::pi;

double deg(double d) {
  return d * kPi / 180.0;
}

// A Motive (Y-up) quaternion for a turn of 'yaw' about the vertical (+Y), with a small tilt
// about Motive's X and Z so that the test is not only about pure yaw.
Quat motive_quat(double yaw, double tilt = 0.0) {
  const Quat about_y{0.0, std::sin(0.5 * yaw), 0.0, std::cos(0.5 * yaw)};
  const Quat tilt_x{std::sin(0.5 * tilt), 0.0, 0.0, std::cos(0.5 * tilt)};
  return airpath::mocap::multiply(about_y, tilt_x);
}

Quat negated(const Quat& q) {
  return {-q[0], -q[1], -q[2], -q[3]};
}

}  // namespace

// Known Y-up quaternions give the expected yaw in all four quadrants, with either sign of the
// quaternion (captured data has qw < 0, natnet.md §5).
TEST(Heading, yaw_from_y_up_quaternions_in_every_quadrant_and_both_signs) {
  const AxisMap y_up;  // default "x,-z,y": a rotation about motive +Y is a yaw about map +Z
  for (const double yaw_deg : {30.0, 120.0, -150.0, -60.0, 179.0, -179.0, 90.0, 0.0}) {
    for (const double tilt : {0.0, deg(3.0)}) {
      const Quat q = motive_quat(deg(yaw_deg), tilt);
      for (const Quat& signed_q : {q, negated(q)}) {
        const double yaw = yaw_of(y_up.apply(signed_q));
        EXPECT_NEAR(wrap_angle(yaw - deg(yaw_deg)), 0.0, 1e-3 + 0.5 * tilt * tilt)
            << yaw_deg << " deg, tilt " << tilt << ", qw " << signed_q[3];
      }
    }
  }
}

TEST(Heading, captured_quaternion_with_negative_w_is_near_zero_yaw) {
  // frame-motive-1.9.0-001: (0.00192, -0.01607, -0.00029, -0.99987), Y up: yaw = rotation about
  // +Y, here 2 * asin(0.01607) = 1.84 deg with the sign of qy / qw.
  const double yaw = yaw_of(AxisMap().apply(Quat{0.00192, -0.01607, -0.00029, -0.99987}));
  EXPECT_NEAR(yaw, deg(1.842), deg(0.05));
}

TEST(AxisMap, y_up_maps_like_mocap_optitrack) {
  // p_ros = (x, -z, y), q_ros = (qx, -qz, qy, qw) (natnet.md §5).
  const AxisMap m;
  const Vec3 p = m.apply(Vec3{1.0, 2.0, 3.0});
  EXPECT_EQ(p, (Vec3{1.0, -3.0, 2.0}));
  const Quat q = m.apply(Quat{0.1, 0.2, 0.3, 0.9});
  EXPECT_EQ(q, (Quat{0.1, -0.3, 0.2, 0.9}));
  EXPECT_EQ(m.invert(p), (Vec3{1.0, 2.0, 3.0}));
  EXPECT_EQ(m.invert(q), (Quat{0.1, 0.2, 0.3, 0.9}));
  // Motive's up (+Y) is the map's +Z.
  EXPECT_EQ(m.apply(Vec3{0.0, 1.0, 0.0}), (Vec3{0.0, 0.0, 1.0}));
}

TEST(AxisMap, parses_rotations_and_rejects_mirrors_and_typos) {
  EXPECT_EQ(AxisMap::parse("x,y,z").apply(Vec3{1, 2, 3}), (Vec3{1, 2, 3}));
  EXPECT_EQ(AxisMap::parse(" z , x , y ").apply(Vec3{1, 2, 3}), (Vec3{3, 1, 2}));
  EXPECT_EQ(AxisMap::parse("x,-z,y").to_string(), "x,-z,y");
  EXPECT_EQ(AxisMap::parse("-x,z,y").apply(Vec3{1, 2, 3}), (Vec3{-1, 3, 2}));  // Motive 1.7-1.x
  for (const char* bad : {"x,z,y", "-x,y,z", "x,y", "x,y,z,x", "x,x,y", "x,y,w", "", "x,,y"}) {
    EXPECT_THROW(AxisMap::parse(bad), std::invalid_argument) << bad;
  }
}

TEST(Pose2, compose_and_inverse_undo_each_other) {
  const Pose2 a{1.0, 2.0, deg(90)};
  const Pose2 b{0.5, 0.0, deg(-30)};
  const Pose2 c = airpath::mocap::compose(a, b);
  // 0.5 m forward while facing +Y: (1, 2.5), heading 60 deg.
  EXPECT_NEAR(c.x_m, 1.0, 1e-12);
  EXPECT_NEAR(c.y_m, 2.5, 1e-12);
  EXPECT_NEAR(c.yaw_rad, deg(60), 1e-12);
  const Pose2 back = airpath::mocap::between(a, c);
  EXPECT_NEAR(back.x_m, b.x_m, 1e-12);
  EXPECT_NEAR(back.y_m, b.y_m, 1e-12);
  EXPECT_NEAR(back.yaw_rad, b.yaw_rad, 1e-12);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
}
