// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

#include "airpath_vision/synthetic_scene.hpp"

namespace {

using airpath::vision::Figure;
using airpath::vision::GesturePath;
using airpath::vision::SyntheticScene;
using airpath::vision::SyntheticSceneConfig;

SyntheticScene make_scene(uint64_t seed, double pause_s = 1.0) {
  SyntheticSceneConfig c;
  c.size = {320, 240};
  c.seed = seed;
  c.pause_s = pause_s;
  return SyntheticScene(c, GesturePath::figure(Figure::kCircle, c.size, 2.0));
}

// Tests that frames are a pure function of seed and index: rendering twice, in any order, from
// two scene objects gives identical pixels, and another seed gives other pixels.
TEST(SyntheticScene, renders_deterministically_from_the_seed) {
  const auto a = make_scene(5);
  const auto b = make_scene(5);
  const auto other = make_scene(6);
  for (uint64_t i : {40u, 3u, 40u, 77u}) {
    const auto fa = a.render(i);
    const auto fb = b.render(i);
    EXPECT_EQ(cv::norm(fa.bgr, fb.bgr, cv::NORM_INF), 0.0) << i;
    EXPECT_EQ(fa.centre_px, fb.centre_px);
    EXPECT_GT(cv::norm(fa.bgr, other.render(i).bgr, cv::NORM_L1), 0.0);
  }
}

// Tests the time line: 1 s pause, 2 s stroke, 1 s pause at 30 fps = 120 frames, and the truth
// on the circle (radius 0.3 * 240 = 72 px) while visible.
TEST(SyntheticScene, hides_the_ball_during_pauses_and_knows_its_centre) {
  const auto scene = make_scene(1);
  EXPECT_EQ(scene.frames_per_cycle(), 120u);
  cv::Point2d c;
  EXPECT_FALSE(scene.truth(0, c));
  EXPECT_FALSE(scene.truth(29, c));
  ASSERT_TRUE(scene.truth(30, c));  // t = 1.0 s: the stroke starts
  EXPECT_NEAR(c.x, 159.5 + 72.0, 0.1);
  ASSERT_TRUE(scene.truth(60, c));
  EXPECT_NEAR(std::hypot(c.x - 159.5, c.y - 119.5), 72.0, 0.2);  // blur pulls inwards slightly
  EXPECT_FALSE(scene.truth(91, c));
  EXPECT_FALSE(scene.render(100).visible);
  EXPECT_TRUE(scene.truth(150, c));  // the next cycle draws again
}

// Tests that the ball is drawn where the truth says, in its colour.
TEST(SyntheticScene, draws_the_ball_at_its_true_centre) {
  const auto scene = make_scene(2);
  const auto f = scene.render(45);
  ASSERT_TRUE(f.visible);
  const cv::Vec3b px = f.bgr.at<cv::Vec3b>(static_cast<int>(std::lround(f.centre_px.y)),
                                           static_cast<int>(std::lround(f.centre_px.x)));
  const cv::Vec3b ball = scene.config().ball_bgr;
  for (int ch = 0; ch < 3; ++ch) {
    EXPECT_NEAR(px[ch], ball[ch], 40) << ch;  // noise 3, lighting drift 10 %
  }
  EXPECT_FALSE(f.distractor_box.empty());
}

TEST(SyntheticScene, rejects_a_path_that_leaves_the_image) {
  SyntheticSceneConfig c;
  c.size = {320, 240};
  const auto path = GesturePath::from_points({{0.0, {100, 100}}, {1.0, {315, 100}}});
  EXPECT_THROW(SyntheticScene(c, path), std::invalid_argument);
  c.ball_radius_px = 0.5;
  EXPECT_THROW(SyntheticScene(c, GesturePath::figure(Figure::kLine, c.size, 1.0)),
               std::invalid_argument);
}

}  // namespace
