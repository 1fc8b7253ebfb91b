// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "../src/binary_image.hpp"
#include "airpath_vision/blob_detector_core.hpp"
#include "airpath_vision/synthetic_scene.hpp"

namespace {

using airpath::vision::BlobDetector;
using airpath::vision::BlobDetectorConfig;
using airpath::vision::Detection;
using airpath::vision::Figure;
using airpath::vision::GesturePath;
using airpath::vision::HsvRange;
using airpath::vision::NaiveBlobDetector;
using airpath::vision::SyntheticScene;
using airpath::vision::SyntheticSceneConfig;

struct Colour {
  const char* name;
  cv::Vec3b bgr;
  HsvRange range;
};

// Ball colours and ranges a user would pick; the skin-coloured face (H ~ 12, S ~ 90) is
// outside every one of them, also orange's, whose hue is close to skin.
const std::vector<Colour> kColours{
  {"green", {40, 200, 40}, {{45, 100, 70}, {75, 255, 255}}},
  {"red", {30, 30, 220}, {{170, 120, 70}, {10, 255, 255}}},
  {"blue", {220, 80, 30}, {{100, 120, 70}, {125, 255, 255}}},
  {"yellow", {30, 210, 220}, {{20, 120, 70}, {36, 255, 255}}},
  {"orange", {0, 140, 255}, {{8, 170, 100}, {24, 255, 255}}},
};

BlobDetectorConfig config_for(const HsvRange& range) {
  BlobDetectorConfig c;
  c.hsv = range;
  return c;
}

cv::Mat grey_frame(cv::Size size = {320, 240}) { return cv::Mat(size, CV_8UC3, cv::Scalar(90, 90, 90)); }

class BlobDetectorColours : public ::testing::TestWithParam<Colour> {};

// Tests that on a full synthetic stroke (clutter, a face larger than the ball, blur, noise,
// lighting drift) every visible ball is found within 1.5 px of its true centre, 0.5 px on
// average, the face is never taken, and nothing is found while the ball is hidden.
TEST_P(BlobDetectorColours, finds_the_true_centre_and_never_the_distractor) {
  const Colour& colour = GetParam();
  SyntheticSceneConfig sc;
  sc.size = {320, 240};
  sc.distractor_radius_px = 40.0;  // the face still covers several times the ball
  sc.ball_bgr = colour.bgr;
  sc.seed = 11;
  sc.pause_s = 0.3;
  const SyntheticScene scene(sc, GesturePath::figure(Figure::kFigureEight, sc.size, 3.0));
  BlobDetector detector(config_for(colour.range));
  double sum = 0.0, worst = 0.0;
  int visible = 0, face_larger = 0;
  for (uint64_t i = 0; i < scene.frames_per_cycle(); ++i) {
    const auto f = scene.render(i);
    const Detection d = detector.detect(f.bgr);
    if (!f.visible) {
      EXPECT_FALSE(d.found) << colour.name << " frame " << i << ": found (" << d.x_px << ", "
                            << d.y_px << ") with no ball in view";
      continue;
    }
    ++visible;
    ASSERT_TRUE(d.found) << colour.name << " frame " << i;
    const double e = std::hypot(d.x_px - f.centre_px.x, d.y_px - f.centre_px.y);
    EXPECT_LT(e, 1.5) << colour.name << " frame " << i << " (face at " << f.distractor_box << ")";
    sum += e;
    worst = std::max(worst, e);
    face_larger += f.distractor_box.area() > 2 * d.area_px;
  }
  ASSERT_GT(visible, 60);
  EXPECT_LT(sum / visible, 0.5) << colour.name;
  EXPECT_LT(worst, 1.5) << colour.name;
  EXPECT_GT(face_larger, 0) << "the distractor must be larger than the ball in some frames";
}

INSTANTIATE_TEST_SUITE_P(Colours, BlobDetectorColours, ::testing::ValuesIn(kColours),
                         [](const auto& info) { return std::string(info.param.name); });

// Tests that the fast detector returns the naive pipeline's centroid within 0.25 px, with and
// without a track, on a noisy cluttered sequence.
TEST(BlobDetector, agrees_with_the_naive_pipeline) {
  SyntheticSceneConfig sc;
  sc.size = {320, 240};
  sc.ball_bgr = kColours[1].bgr;  // red: the wrapping hue
  sc.pause_s = 0.0;
  sc.noise_sigma = 4.0;
  sc.clutter = 60;
  const SyntheticScene scene(sc, GesturePath::figure(Figure::kSCurve, sc.size, 2.0));
  BlobDetector tracked(config_for(kColours[1].range));
  BlobDetector isolated(config_for(kColours[1].range));
  NaiveBlobDetector naive(config_for(kColours[1].range));
  int tracked_frames = 0;
  for (uint64_t i = 0; i < 40; ++i) {
    const auto f = scene.render(i);
    const Detection want = naive.detect(f.bgr);
    ASSERT_TRUE(want.found);
    isolated.reset();
    for (BlobDetector* d : {&tracked, &isolated}) {
      const Detection got = d->detect(f.bgr);
      ASSERT_TRUE(got.found) << i;
      EXPECT_LE(std::hypot(got.x_px - want.x_px, got.y_px - want.y_px), 0.25) << "frame " << i;
      EXPECT_NEAR(got.area_px, want.area_px, 0.2 * want.area_px);
      tracked_frames += got.tracked;
    }
  }
  EXPECT_GE(tracked_frames, 38);  // all but the first frame of the tracked detector
}

// Tests "none" below min_area_px: a radius-3 disc has about 29 px < 50 px.
TEST(BlobDetector, reports_none_when_no_blob_reaches_the_minimum_area) {
  cv::Mat img = grey_frame();
  BlobDetector detector(config_for(kColours[0].range));
  EXPECT_FALSE(detector.detect(img).found);
  cv::circle(img, {100, 100}, 3, cv::Scalar(40, 200, 40), cv::FILLED);
  EXPECT_FALSE(detector.detect(img).found);
  cv::circle(img, {200, 150}, 6, cv::Scalar(40, 200, 40), cv::FILLED);  // ~113 px
  const Detection d = detector.detect(img);
  ASSERT_TRUE(d.found);
  EXPECT_NEAR(d.x_px, 200.0, 1e-9);
  EXPECT_NEAR(d.y_px, 150.0, 1e-9);
}

// Tests that without a track the largest blob wins, that a track keeps following its object
// when a larger one appears elsewhere, and that reset() returns to the largest.
TEST(BlobDetector, takes_the_largest_blob_or_the_tracked_one) {
  const cv::Scalar green(40, 200, 40);
  cv::Mat small_only = grey_frame();
  cv::circle(small_only, {60, 60}, 8, green, cv::FILLED);
  cv::Mat both = small_only.clone();
  cv::circle(both, {250, 180}, 15, green, cv::FILLED);
  BlobDetector detector(config_for(kColours[0].range));
  Detection d = detector.detect(both);
  EXPECT_NEAR(d.x_px, 250.0, 1e-9);
  detector.reset();
  d = detector.detect(small_only);
  EXPECT_NEAR(d.x_px, 60.0, 1e-9);
  d = detector.detect(both);
  EXPECT_TRUE(d.tracked);
  EXPECT_NEAR(d.x_px, 60.0, 1e-9);
  detector.reset();
  d = detector.detect(both);
  EXPECT_FALSE(d.tracked);
  EXPECT_NEAR(d.x_px, 250.0, 1e-9);
}

// Tests blobs cut by the image border and blobs much larger than the search region, where the
// refinement has to grow its region, against the naive pipeline.
TEST(BlobDetector, matches_naive_at_the_border_and_for_large_blobs) {
  const cv::Scalar green(40, 200, 40);
  BlobDetector detector(config_for(kColours[0].range));
  NaiveBlobDetector naive(config_for(kColours[0].range));
  std::vector<cv::Mat> frames;
  frames.push_back(grey_frame());
  cv::circle(frames.back(), {3, 120}, 14, green, cv::FILLED);
  frames.push_back(grey_frame());
  cv::circle(frames.back(), {318, 238}, 20, green, cv::FILLED);
  frames.push_back(grey_frame());
  cv::ellipse(frames.back(), {160, 120}, {110, 70}, 30, 0, 360, green, cv::FILLED);
  frames.push_back(grey_frame());  // a ring: a hole and a thin band
  cv::circle(frames.back(), {160, 120}, 60, green, 9);
  for (size_t i = 0; i < frames.size(); ++i) {
    detector.reset();
    const Detection got = detector.detect(frames[i]);
    const Detection want = naive.detect(frames[i]);
    ASSERT_TRUE(got.found && want.found) << i;
    EXPECT_LE(std::hypot(got.x_px - want.x_px, got.y_px - want.y_px), 0.25) << "frame " << i;
  }
}

// Tests that the colour table and detector reject a bad config with a message.
TEST(BlobDetector, rejects_a_bad_config) {
  BlobDetectorConfig c;
  c.open_kernel_px = 4;
  EXPECT_THROW(BlobDetector{c}, std::invalid_argument);
  c = BlobDetectorConfig{};
  c.min_area_px = 0.0;
  EXPECT_THROW(BlobDetector{c}, std::invalid_argument);
  c = BlobDetectorConfig{};
  c.hsv.hi[1] = 300;
  EXPECT_THROW(BlobDetector{c}, std::invalid_argument);
}

// Tests the detector's own binary opening against cv::morphologyEx, pixel for pixel, on random
// masks of several sizes and kernels (the refinement depends on it being exact).
TEST(BinaryImage, opening_equals_opencv) {
  cv::RNG rng(3);
  for (int size : {1, 3, 5, 7, 9}) {
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size));
    const auto runs = airpath::vision::internal::row_runs(kernel);
    std::vector<cv::Mat> scratch;
    for (int trial = 0; trial < 20; ++trial) {
      cv::Mat noise(rng.uniform(1, 60), rng.uniform(1, 60), CV_8U);
      rng.fill(noise, cv::RNG::UNIFORM, 0, 100);
      cv::Mat mask = noise < rng.uniform(20, 80);
      cv::Mat want, got;
      cv::morphologyEx(mask, want, cv::MORPH_OPEN, kernel);
      airpath::vision::internal::open_binary(mask, runs, scratch, got);
      ASSERT_EQ(cv::countNonZero(want != got), 0) << "kernel " << size << " trial " << trial;
    }
  }
}

// Tests blob labelling against cv::connectedComponentsWithStats: the same blobs, in raster
// order of their first pixel, with the same areas, boxes and centroids.
TEST(BinaryImage, blobs_equal_opencv_connected_components) {
  cv::RNG rng(5);
  airpath::vision::internal::BlobScratch scratch;
  std::vector<airpath::vision::internal::Blob> blobs;
  for (int trial = 0; trial < 30; ++trial) {
    cv::Mat noise(rng.uniform(1, 80), rng.uniform(1, 80), CV_8U);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 100);
    const cv::Mat mask = noise < rng.uniform(10, 70);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    airpath::vision::internal::find_blobs(mask, scratch, blobs);
    ASSERT_EQ(static_cast<int>(blobs.size()), n - 1) << trial;
    // OpenCV's parallel labelling may number blobs differently: order them by first pixel.
    std::vector<int> order;
    std::vector<bool> seen(static_cast<size_t>(n), false);
    for (int y = 0; y < labels.rows; ++y) {
      for (int x = 0; x < labels.cols; ++x) {
        const int l = labels.at<int>(y, x);
        if (l > 0 && !seen[static_cast<size_t>(l)]) {
          seen[static_cast<size_t>(l)] = true;
          order.push_back(l);
        }
      }
    }
    for (size_t k = 0; k < order.size(); ++k) {
      const int i = order[k];
      const auto& b = blobs[k];
      EXPECT_EQ(b.area, stats.at<int>(i, cv::CC_STAT_AREA));
      EXPECT_EQ(b.box, cv::Rect(stats.at<int>(i, 0), stats.at<int>(i, 1), stats.at<int>(i, 2),
                                stats.at<int>(i, 3)));
      EXPECT_NEAR(b.sum_x / b.area, centroids.at<double>(i, 0), 1e-9);
      EXPECT_NEAR(b.sum_y / b.area, centroids.at<double>(i, 1), 1e-9);
    }
  }
}

}  // namespace
