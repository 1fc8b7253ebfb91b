// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_VISION__SYNTHETIC_SCENE_HPP_
#define AIRPATH_VISION__SYNTHETIC_SCENE_HPP_

#include <opencv2/core.hpp>

#include <cstdint>

#include "airpath_vision/gesture_path.hpp"

namespace airpath::vision {

/// What the synthetic camera films.
struct SyntheticSceneConfig {
  cv::Size size{640, 480};          ///< image size, px
  double fps = 30.0;                ///< frame rate, Hz: frame i is at t = i / fps
  cv::Vec3b ball_bgr{40, 200, 40};  ///< colour of the ball (B, G, R)
  double ball_radius_px = 12.0;     ///< radius of the ball, px
  uint64_t seed = 1;                ///< same seed, same frames
  double noise_sigma = 3.0;         ///< sensor noise, standard deviation in grey levels
  double exposure_s = 0.012;        ///< the ball is integrated over this (motion blur), s
  double lighting_drift = 0.1;      ///< relative amplitude of the slow per-channel gain drift
  double lighting_period_s = 7.0;   ///< period of the lighting drift, s
  int clutter = 40;                 ///< shapes of random colours (never the ball's) behind
  bool distractor = true;           ///< a skin-coloured face, larger than the ball, moving
  double distractor_radius_px = 60.0;  ///< half height of the face, px (varies by +-25 %)
  double pause_s = 1.0;             ///< ball hidden before and after each stroke, s

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// One rendered frame and what is true about it.
struct SyntheticFrame {
  cv::Mat bgr;             ///< CV_8UC3
  double t_s = 0.0;        ///< time of the frame (middle of the exposure), s
  bool visible = false;    ///< the ball is in view
  cv::Point2d centre_px;   ///< true centre of the (blurred) ball, see SyntheticScene::truth
  cv::Rect distractor_box; ///< where the face is (empty without a distractor)
};

/// A deterministic synthetic camera: a ball drawn along a GesturePath over a cluttered
/// background, with a skin-coloured distractor (the user's face), motion blur, lighting drift
/// and sensor noise, so the pipeline and its tests run without hardware.
///
/// Time line, repeated: 'pause_s' without the ball, the stroke ('path.duration_s()'), and
/// 'pause_s' without the ball. render(i) is a pure function of (config, path, i): the clutter
/// comes from 'seed', the noise of frame i from 'seed' and i.
/// Image coordinates as in Detection: the centre of the top-left pixel is (0, 0).
class SyntheticScene {
 public:
  /// Throws std::invalid_argument for a bad config or a path that leaves the image.
  SyntheticScene(const SyntheticSceneConfig& config, GesturePath path);

  /// Frame 'index'.
  SyntheticFrame render(uint64_t index) const;

  /// Centre of the ball in frame 'index' (false while it is hidden): the mean of its
  /// positions over the exposure, i.e. the centroid of its blurred image.
  bool truth(uint64_t index, cv::Point2d& centre_px) const;

  /// Length of one pause-stroke-pause cycle, s.
  double cycle_s() const noexcept { return 2.0 * config_.pause_s + path_.duration_s(); }
  /// Frames in one cycle.
  uint64_t frames_per_cycle() const noexcept;

  const SyntheticSceneConfig& config() const noexcept { return config_; }
  const GesturePath& path() const noexcept { return path_; }

 private:
  /// The ball's sub-exposure positions for frame 'index'; empty while hidden.
  std::vector<cv::Point2d> ball_positions(uint64_t index) const;
  void draw_face(cv::Mat& img, double t_s, cv::Rect& box) const;
  void draw_ball(cv::Mat& img, const std::vector<cv::Point2d>& centres) const;

  SyntheticSceneConfig config_;
  GesturePath path_;
  cv::Mat background_;
};

}  // namespace airpath::vision

#endif  // AIRPATH_VISION__SYNTHETIC_SCENE_HPP_
