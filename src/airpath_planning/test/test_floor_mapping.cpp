// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "airpath_planning/floor_mapping_core.hpp"

using airpath::planning::Anchor;
using airpath::planning::FloorMapping;
using airpath::planning::MappingError;
using airpath::planning::Pose2;
using airpath::planning::Scaling;
using airpath::planning::Vec2;

namespace {

constexpr double kPi = std::numbers::pi;

void expect_near(Vec2 a, Vec2 b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
}

// Twice the signed area (positive counter-clockwise).
double signed_area2(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    a += airpath::planning::cross(p[i], p[(i + 1) % p.size()]);
  }
  return a;
}

FloorMapping fixed_scale(double m_per_px, bool mirror) {
  FloorMapping m;
  m.scaling = Scaling::kFixed;
  m.scale_m_per_px = m_per_px;
  m.mirror = mirror;
  return m;
}

}  // namespace

TEST(FloorMapping, fit_makes_the_larger_side_of_the_drawing_fit_size_m) {
  FloorMapping m;
  m.fit_size_m = 1.5;
  const std::vector<Vec2> px{{100, 400}, {300, 350}, {500, 300}};  // 400 x 100 px
  EXPECT_DOUBLE_EQ(airpath::planning::scale_m_per_px(px, m), 1.5 / 400.0);
  const auto floor = airpath::planning::map_to_floor(px, m, Pose2{});
  // Image x spans 400 px; at the robot (origin, yaw 0) image x becomes map y.
  EXPECT_NEAR(std::abs(floor.back().y - floor.front().y), 1.5, 1e-12);
}

TEST(FloorMapping, fixed_scale_uses_scale_m_per_px) {
  const auto m = fixed_scale(0.002, false);
  const std::vector<Vec2> px{{0, 0}, {0, -50}};  // 50 px up in the image
  EXPECT_DOUBLE_EQ(airpath::planning::scale_m_per_px(px, m), 0.002);
  const auto floor = airpath::planning::map_to_floor(px, m, Pose2{});
  expect_near(floor[1], {0.1, 0.0});  // 50 px * 2 mm = 0.1 m straight ahead
}

// The path starts at the robot and the drawing's "up" (image y decreasing) is its heading.
TEST(FloorMapping, robot_anchor_starts_at_the_robot_with_up_along_its_heading) {
  const auto m = fixed_scale(0.01, false);
  const Pose2 robot{1.0, 2.0, kPi / 2};  // facing +y
  const std::vector<Vec2> px{{320, 240}, {320, 140}, {420, 140}};  // up 100 px, then right 100
  const auto floor = airpath::planning::map_to_floor(px, m, robot);
  expect_near(floor[0], {1.0, 2.0});
  expect_near(floor[1], {1.0, 3.0});  // 1 m forward along +y
  expect_near(floor[2], {2.0, 3.0});  // then 1 m to the robot's right, i.e. +x
}

// Mirroring swaps left and right (the camera faces the user) and nothing else.
TEST(FloorMapping, mirror_turns_image_right_into_the_robots_left) {
  const std::vector<Vec2> px{{0, 0}, {100, 0}};
  const auto plain = airpath::planning::map_to_floor(px, fixed_scale(0.01, false), Pose2{});
  const auto mirrored = airpath::planning::map_to_floor(px, fixed_scale(0.01, true), Pose2{});
  expect_near(plain[1], {0.0, -1.0});    // robot's right at yaw 0 is -y
  expect_near(mirrored[1], {0.0, 1.0});  // left
}

// No mirroring beyond the configured one: a counter-clockwise loop in the drawing frame
// (x right, y up) stays counter-clockwise on the floor for every heading.
TEST(FloorMapping, keeps_the_handedness_of_the_drawing) {
  const std::vector<Vec2> px{{0, 0}, {100, 0}, {100, -100}, {0, -100}};  // CCW with y up
  std::vector<Vec2> drawing;
  for (Vec2 p : px) {
    drawing.push_back({p.x, -p.y});
  }
  ASSERT_GT(signed_area2(drawing), 0.0);
  for (double yaw : {0.0, 1.0, -2.5, kPi}) {
    const auto floor = airpath::planning::map_to_floor(px, fixed_scale(0.01, false),
                                                       Pose2{3.0, -1.0, yaw});
    EXPECT_NEAR(signed_area2(floor), 2.0, 1e-12) << yaw;  // 1 m^2, counter-clockwise
    const auto mirrored = airpath::planning::map_to_floor(px, fixed_scale(0.01, true),
                                                          Pose2{3.0, -1.0, yaw});
    EXPECT_NEAR(signed_area2(mirrored), -2.0, 1e-12) << yaw;
  }
}

TEST(FloorMapping, fixed_anchor_ignores_the_robot_pose) {
  auto m = fixed_scale(0.01, false);
  m.anchor = Anchor::kFixed;
  m.fixed_pose = {-1.0, 0.5, kPi};
  const std::vector<Vec2> px{{10, 10}, {10, -90}};
  const auto floor = airpath::planning::map_to_floor(px, m, std::nullopt);
  expect_near(floor[0], {-1.0, 0.5});
  expect_near(floor[1], {-2.0, 0.5});  // up = heading pi = -x
  const auto with_robot = airpath::planning::map_to_floor(px, m, Pose2{5, 5, 1});
  expect_near(with_robot[1], floor[1]);
}

TEST(FloorMapping, robot_anchor_without_a_pose_is_an_error_naming_the_fix) {
  const std::vector<Vec2> px{{0, 0}, {1, 1}};
  try {
    (void)airpath::planning::map_to_floor(px, FloorMapping{}, std::nullopt);
    FAIL();
  } catch (const MappingError& e) {
    EXPECT_NE(std::string(e.what()).find("no robot pose"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("anchor 'fixed'"), std::string::npos) << e.what();
  }
}

TEST(FloorMapping, fitting_a_zero_size_drawing_is_an_error) {
  const std::vector<Vec2> px{{5, 5}, {5, 5}};
  EXPECT_THROW((void)airpath::planning::map_to_floor(px, FloorMapping{}, Pose2{}), MappingError);
}

TEST(FloorMapping, validate_rejects_bad_sizes_and_names) {
  FloorMapping m;
  m.fit_size_m = 0.0;
  EXPECT_THROW(m.validate(), std::invalid_argument);
  m = FloorMapping{};
  m.scale_m_per_px = std::nan("");
  EXPECT_THROW(m.validate(), std::invalid_argument);
  m = FloorMapping{};
  m.fixed_pose.yaw_rad = std::numeric_limits<double>::infinity();
  EXPECT_THROW(m.validate(), std::invalid_argument);
  EXPECT_NO_THROW(FloorMapping{}.validate());
  EXPECT_EQ(airpath::planning::parse_scaling("fixed"), Scaling::kFixed);
  EXPECT_EQ(airpath::planning::parse_anchor("robot"), Anchor::kRobot);
  EXPECT_THROW((void)airpath::planning::parse_scaling("auto"), std::invalid_argument);
  EXPECT_THROW((void)airpath::planning::parse_anchor("camera"), std::invalid_argument);
}
