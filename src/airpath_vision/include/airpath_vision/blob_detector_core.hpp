// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_VISION__BLOB_DETECTOR_CORE_HPP_
#define AIRPATH_VISION__BLOB_DETECTOR_CORE_HPP_

#include <opencv2/core.hpp>

#include <memory>
#include <vector>

#include "airpath_vision/colour_table.hpp"

namespace airpath::vision {

namespace internal {
struct DetectorScratch;
}  // namespace internal

/// Settings of the colour-blob detector.
struct BlobDetectorConfig {
  HsvRange hsv{{45, 100, 70}, {75, 255, 255}};  ///< colour of the object (default: bright green)
  double min_area_px = 50.0;  ///< smaller blobs are ignored ("none"), px
  int open_kernel_px = 5;     ///< elliptical opening that removes speckle (0 or 1: none; odd)
  bool track = true;          ///< search a window around the predicted position first
  int search_step_px = 0;     ///< coarse grid step (0: from min_area_px, see BlobDetector)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The detector's answer for one frame.
///
/// Image coordinates: x right, y down, the centre of the top-left pixel at (0, 0), as in
/// OpenCV's moments.
struct Detection {
  bool found = false;
  double x_px = 0.0;       ///< centroid m10 / m00
  double y_px = 0.0;       ///< centroid m01 / m00
  double area_px = 0.0;    ///< pixels in the blob (m00 of the binary blob)
  cv::Rect box;            ///< bounding box, px
  double confidence = 0.0; ///< area / area of the ellipse inscribed in 'box', clamped to [0, 1]
  bool tracked = false;    ///< found in the window around the predicted position
};

/// Finds the centroid of the largest blob of one colour in a BGR image, fast.
///
/// Same answer as the naive pipeline (NaiveBlobDetector) without converting the whole frame:
/// - A ColourTable replaces cvtColor + inRange with one exact lookup per pixel.
/// - Coarse to fine: only every 'step'-th pixel of every 'step'-th row is classified. Each
///   connected group of hits is a candidate, and only a region around it is refined at full
///   resolution (threshold, the same elliptical opening, 8-connected components, pixel
///   moments; the opening and labelling are our own, exact, without OpenCV's per-call set-up
///   that dominates on small regions). The region grows until the blob stays clear of its edges, so the refined blob
///   equals the naive pipeline's. Candidates are refined largest-possible first and the
///   search stops when no remaining one could beat the best blob found.
/// - Tracking (config.track): with a blob in the previous frame, the search first covers a
///   window around the position predicted at constant velocity; the whole frame is searched
///   only when the window holds no blob. So the answer is the largest blob near the tracked
///   object, or the largest in the frame when there is no track.
/// The default step is the largest s with (2s - 1)^2 <= min_area_px (at most 8): a blob of
/// that area cannot fit between the samples unless it is thinner than s somewhere, which the
/// opening removes anyway for s <= open_kernel_px.
class BlobDetector {
 public:
  /// Builds the colour table (tens of ms). Throws std::invalid_argument for a bad config.
  explicit BlobDetector(const BlobDetectorConfig& config);
  BlobDetector(BlobDetector&&) noexcept;
  BlobDetector& operator=(BlobDetector&&) noexcept;
  ~BlobDetector();

  /// Detects the blob in 'bgr' (CV_8UC3) and updates the track.
  Detection detect(const cv::Mat& bgr);
  /// Forgets the track: the next detect() searches the whole frame.
  void reset() noexcept { have_track_ = false; }

  /// The full-frame binary mask detect() works on (threshold then opening), 0 or 255, for
  /// debugging a threshold.
  void mask(const cv::Mat& bgr, cv::Mat& out) const;

  const BlobDetectorConfig& config() const noexcept { return config_; }
  const ColourTable& table() const noexcept { return *table_; }
  int search_step_px() const noexcept { return step_; }

 private:
  /// Best blob among the candidates of the coarse grid inside 'region'; false if none.
  bool search(const cv::Mat& bgr, const cv::Rect& region, Detection& best);
  /// Refines around 'core' (the pixels between a candidate's outer samples).
  Detection refine(const cv::Mat& bgr, cv::Rect core, cv::Rect& refined_roi);
  void threshold(const cv::Mat& bgr, const cv::Rect& roi, cv::Mat& out) const;

  BlobDetectorConfig config_;
  std::shared_ptr<const ColourTable> table_;
  cv::Mat kernel_;
  std::unique_ptr<internal::DetectorScratch> scratch_;
  int step_ = 4;
  int margin_px_ = 0;  // band at a region's edge in which the opening can differ from full frame

  bool have_track_ = false;
  cv::Point2d last_;
  cv::Point2d velocity_;
  cv::Rect last_box_;
  cv::Size frame_size_;

  std::vector<cv::Rect> refined_;  // regions judged in the current frame
};

/// The naive OpenCV pipeline, kept as the reference for tests and the benchmark:
/// cvtColor to HSV, inRange (two for a wrapping hue), morphological opening with the same
/// elliptical kernel, findContours (external), the largest contourArea, and its moments
/// (centroid m10/m00, m01/m00; area = contourArea).
class NaiveBlobDetector {
 public:
  explicit NaiveBlobDetector(const BlobDetectorConfig& config);
  Detection detect(const cv::Mat& bgr);

 private:
  BlobDetectorConfig config_;
  cv::Mat kernel_;
  cv::Mat hsv_, mask_, mask2_;
  std::vector<std::vector<cv::Point>> contours_;
};

}  // namespace airpath::vision

#endif  // AIRPATH_VISION__BLOB_DETECTOR_CORE_HPP_
