// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_vision/blob_detector_core.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "binary_image.hpp"

namespace airpath::vision {
namespace internal {

/// Buffers reused between frames.
struct DetectorScratch {
  RowRuns kernel;
  cv::Mat grid;
  cv::Mat roi_mask;
  cv::Mat roi_open;
  std::vector<cv::Mat> morph;
  BlobScratch blob_scratch;
  std::vector<Blob> blobs;
};

}  // namespace internal

namespace {

cv::Mat make_kernel(int size_px) {
  return size_px > 1 ? cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size_px, size_px))
                     : cv::Mat();
}

double fill_confidence(double area_px, const cv::Rect& box) {
  // A disc fills pi/4 of its bounding box; blur, occlusion or a ragged blob fill less.
  const double ellipse = M_PI / 4.0 * box.width * box.height;
  return ellipse > 0.0 ? std::clamp(area_px / ellipse, 0.0, 1.0) : 0.0;
}

cv::Rect clip(const cv::Rect& r, const cv::Size& size) { return r & cv::Rect(cv::Point(), size); }

cv::Rect grow(const cv::Rect& r, int by) {
  return {r.x - by, r.y - by, r.width + 2 * by, r.height + 2 * by};
}

bool inside(const cv::Rect& inner, const cv::Rect& outer) { return (inner & outer) == inner; }

}  // namespace

void BlobDetectorConfig::validate() const {
  hsv.validate();
  if (!(min_area_px > 0.0)) {
    throw std::invalid_argument("min_area_px must be > 0, got " + std::to_string(min_area_px));
  }
  if (open_kernel_px < 0 || open_kernel_px > 31 || (open_kernel_px > 1 && open_kernel_px % 2 == 0)) {
    throw std::invalid_argument("open_kernel_px must be 0, 1 or an odd size up to 31, got " +
                                std::to_string(open_kernel_px));
  }
  if (search_step_px < 0 || search_step_px > 32) {
    throw std::invalid_argument("search_step_px must be in [0, 32] (0: automatic), got " +
                                std::to_string(search_step_px));
  }
}

BlobDetector::BlobDetector(const BlobDetectorConfig& config) : config_(config) {
  config_.validate();
  table_ = std::make_shared<const ColourTable>(config_.hsv);
  kernel_ = make_kernel(config_.open_kernel_px);
  scratch_ = std::make_unique<internal::DetectorScratch>();
  if (!kernel_.empty()) {
    scratch_->kernel = internal::row_runs(kernel_);
  }
  step_ = config_.search_step_px > 0
            ? config_.search_step_px
            : std::clamp(static_cast<int>((std::sqrt(config_.min_area_px) + 1.0) / 2.0), 1, 8);
  // The opening at a pixel depends on the mask up to 2 * radius away; one more pixel decides
  // whether the blob is connected to something beyond.
  margin_px_ = 2 * (config_.open_kernel_px / 2) + 1;
}

BlobDetector::BlobDetector(BlobDetector&&) noexcept = default;
BlobDetector& BlobDetector::operator=(BlobDetector&&) noexcept = default;
BlobDetector::~BlobDetector() = default;

void BlobDetector::threshold(const cv::Mat& bgr, const cv::Rect& roi, cv::Mat& out) const {
  out.create(roi.size(), CV_8U);
  const ColourTable& table = *table_;
  for (int y = 0; y < roi.height; ++y) {
    const uint8_t* src = bgr.ptr<uint8_t>(roi.y + y) + 3 * roi.x;
    uint8_t* dst = out.ptr<uint8_t>(y);
    for (int x = 0; x < roi.width; ++x) {
      dst[x] = table.contains(src + 3 * x) ? 255 : 0;
    }
  }
}

void BlobDetector::mask(const cv::Mat& bgr, cv::Mat& out) const {
  CV_Assert(bgr.type() == CV_8UC3);
  threshold(bgr, cv::Rect(cv::Point(), bgr.size()), out);
  if (!kernel_.empty()) {
    cv::morphologyEx(out, out, cv::MORPH_OPEN, kernel_);
  }
}

Detection BlobDetector::detect(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.empty()) {
    throw std::invalid_argument("BlobDetector::detect needs a non-empty 8-bit BGR image");
  }
  if (bgr.size() != frame_size_) {
    frame_size_ = bgr.size();
    have_track_ = false;
  }
  refined_.clear();
  Detection best;
  if (config_.track && have_track_) {
    const cv::Point2d predicted = last_ + velocity_;
    const int pad = std::max(2 * step_ + margin_px_, std::max(last_box_.width, last_box_.height) / 2);
    const int half_w = last_box_.width / 2 + static_cast<int>(std::abs(velocity_.x)) + pad;
    const int half_h = last_box_.height / 2 + static_cast<int>(std::abs(velocity_.y)) + pad;
    const cv::Rect window(static_cast<int>(std::lround(predicted.x)) - half_w,
                          static_cast<int>(std::lround(predicted.y)) - half_h, 2 * half_w + 1,
                          2 * half_h + 1);
    const cv::Rect region = clip(window, frame_size_);
    if (!region.empty() && search(bgr, region, best)) {
      best.tracked = true;
    }
  }
  if (!best.found) {
    search(bgr, cv::Rect(cv::Point(), frame_size_), best);
  }
  if (best.found) {
    const cv::Point2d centre(best.x_px, best.y_px);
    velocity_ = have_track_ ? centre - last_ : cv::Point2d();
    last_ = centre;
    last_box_ = best.box;
    have_track_ = true;
  } else {
    have_track_ = false;
  }
  return best;
}

bool BlobDetector::search(const cv::Mat& bgr, const cv::Rect& region, Detection& best) {
  const int s = step_;
  // Samples on the global grid of multiples of s, so windows and the frame agree.
  const int gx0 = (region.x + s - 1) / s;
  const int gy0 = (region.y + s - 1) / s;
  const int nx = (region.x + region.width + s - 1) / s - gx0;
  const int ny = (region.y + region.height + s - 1) / s - gy0;
  if (nx <= 0 || ny <= 0) {
    return false;
  }
  cv::Mat& grid = scratch_->grid;
  grid.create(ny, nx, CV_8U);
  const ColourTable& table = *table_;
  int hits = 0;
  for (int j = 0; j < ny; ++j) {
    const uint8_t* row = bgr.ptr<uint8_t>((gy0 + j) * s);
    uint8_t* g = grid.ptr<uint8_t>(j);
    for (int i = 0; i < nx; ++i) {
      const bool in = table.contains(row + 3 * (gx0 + i) * s);
      g[i] = in ? 255 : 0;
      hits += in;
    }
  }
  if (hits == 0) {
    return false;
  }
  internal::find_blobs(grid, scratch_->blob_scratch, scratch_->blobs);
  struct Candidate {
    cv::Rect core;
    double bound;
  };
  std::vector<Candidate> candidates;
  candidates.reserve(scratch_->blobs.size());
  const cv::Rect frame(cv::Point(), bgr.size());
  constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  for (const internal::Blob& b : scratch_->blobs) {
    const int gl = b.box.x;
    const int gt = b.box.y;
    const int gw = b.box.width;
    const int gh = b.box.height;
    // The blob lies between the nearest samples that missed it.
    const cv::Rect core = clip(cv::Rect((gx0 + gl - 1) * s + 1, (gy0 + gt - 1) * s + 1,
                                        (gw + 1) * s - 1, (gh + 1) * s - 1), frame.size());
    // At an edge of a window (not of the frame) the blob may continue unsampled.
    const bool cut = (gl == 0 && region.x > 0) || (gt == 0 && region.y > 0) ||
                     (gl + gw == nx && region.br().x < frame.width) ||
                     (gt + gh == ny && region.br().y < frame.height);
    candidates.push_back({core, cut ? kUnbounded : static_cast<double>(core.area())});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.bound > b.bound; });
  for (const Candidate& c : candidates) {
    if (c.bound < config_.min_area_px || c.bound <= best.area_px) {
      break;
    }
    const bool seen = std::any_of(refined_.begin(), refined_.end(),
                                  [&](const cv::Rect& r) { return inside(c.core, r); });
    if (seen) {
      continue;
    }
    cv::Rect roi;
    const Detection d = refine(bgr, c.core, roi);
    // What lies well inside 'roi' has been judged: its largest blob was taken.
    const int m = margin_px_;
    refined_.push_back(cv::Rect(roi.x > 0 ? roi.x + m : 0, roi.y > 0 ? roi.y + m : 0,
                                roi.width - (roi.x > 0 ? m : 0) - (roi.br().x < frame.width ? m : 0),
                                roi.height - (roi.y > 0 ? m : 0) -
                                  (roi.br().y < frame.height ? m : 0)));
    if (d.found && d.area_px > best.area_px) {
      best = d;
    }
  }
  return best.found;
}

Detection BlobDetector::refine(const cv::Mat& bgr, cv::Rect core, cv::Rect& refined_roi) {
  const cv::Size frame = bgr.size();
  const int m = margin_px_;
  cv::Rect roi = clip(grow(core, m), frame);
  Detection out;
  internal::DetectorScratch& sc = *scratch_;
  for (;;) {
    threshold(bgr, roi, sc.roi_mask);
    const cv::Mat* opened = &sc.roi_mask;
    if (!kernel_.empty()) {
      internal::open_binary(sc.roi_mask, sc.kernel, sc.morph, sc.roi_open);
      opened = &sc.roi_open;
    }
    internal::find_blobs(*opened, sc.blob_scratch, sc.blobs);
    const internal::Blob* best = nullptr;
    for (const internal::Blob& b : sc.blobs) {
      if (best == nullptr || b.area > best->area) {
        best = &b;
      }
    }
    refined_roi = roi;
    if (best == nullptr) {
      return out;
    }
    const int best_area = best->area;
    const cv::Rect box = best->box + roi.tl();
    // Inside the band next to a cut edge the opening saw a false border: grow and redo.
    const bool touches = (roi.x > 0 && box.x < roi.x + m) || (roi.y > 0 && box.y < roi.y + m) ||
                         (roi.br().x < frame.width && box.br().x > roi.br().x - m) ||
                         (roi.br().y < frame.height && box.br().y > roi.br().y - m);
    const cv::Rect grown = clip(grow(box, m + step_), frame) | roi;
    if (touches && grown != roi) {
      roi = grown;
      continue;
    }
    if (best_area < config_.min_area_px) {
      return out;
    }
    out.found = true;
    out.area_px = best_area;
    out.x_px = best->sum_x / best_area + roi.x;
    out.y_px = best->sum_y / best_area + roi.y;
    out.box = box;
    out.confidence = fill_confidence(out.area_px, box);
    return out;
  }
}

NaiveBlobDetector::NaiveBlobDetector(const BlobDetectorConfig& config) : config_(config) {
  config_.validate();
  kernel_ = make_kernel(config_.open_kernel_px);
}

Detection NaiveBlobDetector::detect(const cv::Mat& bgr) {
  const HsvRange& r = config_.hsv;
  cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
  if (r.wraps()) {
    cv::inRange(hsv_, cv::Scalar(r.lo[0], r.lo[1], r.lo[2]), cv::Scalar(179, r.hi[1], r.hi[2]),
                mask_);
    cv::inRange(hsv_, cv::Scalar(0, r.lo[1], r.lo[2]), cv::Scalar(r.hi[0], r.hi[1], r.hi[2]),
                mask2_);
    cv::bitwise_or(mask_, mask2_, mask_);
  } else {
    cv::inRange(hsv_, cv::Scalar(r.lo[0], r.lo[1], r.lo[2]), cv::Scalar(r.hi[0], r.hi[1], r.hi[2]),
                mask_);
  }
  if (!kernel_.empty()) {
    cv::morphologyEx(mask_, mask_, cv::MORPH_OPEN, kernel_);
  }
  cv::findContours(mask_, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  Detection out;
  double best_area = -1.0;
  const std::vector<cv::Point>* best = nullptr;
  for (const auto& c : contours_) {
    const double a = cv::contourArea(c);
    if (a > best_area) {
      best_area = a;
      best = &c;
    }
  }
  if (best == nullptr || best_area < config_.min_area_px) {
    return out;
  }
  const cv::Moments m = cv::moments(*best);
  if (m.m00 <= 0.0) {
    return out;
  }
  out.found = true;
  out.x_px = m.m10 / m.m00;
  out.y_px = m.m01 / m.m00;
  out.area_px = best_area;
  out.box = cv::boundingRect(*best);
  out.confidence = fill_confidence(best_area, out.box);
  return out;
}

}  // namespace airpath::vision
