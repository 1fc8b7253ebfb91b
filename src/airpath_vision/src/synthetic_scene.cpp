// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_vision/synthetic_scene.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace airpath::vision {
namespace {

// Sub-positions integrated over the exposure (motion blur).
constexpr int kExposureSamples = 7;
// Sub-pixel samples per axis for the ball's anti-aliased edge.
constexpr int kEdgeSamples = 4;

uint64_t mix(uint64_t x) {  // splitmix64 finaliser: decorrelates seed and frame index
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

int hue_of(const cv::Vec3b& bgr) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
  cv::Mat hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
  return hsv.at<cv::Vec3b>(0, 0)[0];
}

cv::Scalar bgr_of_hsv(int h, int s, int v) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(h, s, v));
  cv::Mat bgr;
  cv::cvtColor(px, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

// A colour for clutter that is never mistaken for the ball: saturated and bright colours
// within 25 hue steps (50 degrees) of the ball's hue are drawn again.
cv::Scalar clutter_colour(cv::RNG& rng, int ball_hue) {
  for (;;) {
    const int h = rng.uniform(0, 180);
    const int s = rng.uniform(0, 256);
    const int v = rng.uniform(40, 256);
    const int dh = std::abs(h - ball_hue);
    if (std::min(dh, 180 - dh) < 25 && s > 70 && v > 60) {
      continue;
    }
    return bgr_of_hsv(h, s, v);
  }
}

}  // namespace

void SyntheticSceneConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (size.width < 32 || size.height < 32) {
    fail("synthetic image must be at least 32x32 px");
  }
  if (!(fps > 0.0)) {
    fail("synthetic fps must be > 0");
  }
  if (!(ball_radius_px >= 2.0) || ball_radius_px * 4 > std::min(size.width, size.height)) {
    fail("ball_radius_px must be in [2, a quarter of the smaller image side]");
  }
  if (noise_sigma < 0.0 || exposure_s < 0.0 || lighting_drift < 0.0 || lighting_drift >= 0.5 ||
      pause_s < 0.0 || clutter < 0 || !(lighting_period_s > 0.0)) {
    fail("synthetic noise_sigma, exposure_s, pause_s and clutter must be >= 0, lighting_drift "
         "in [0, 0.5), lighting_period_s > 0");
  }
  if (distractor && !(distractor_radius_px > 0.0)) {
    fail("distractor_radius_px must be > 0");
  }
}

SyntheticScene::SyntheticScene(const SyntheticSceneConfig& config, GesturePath path)
: config_(config), path_(std::move(path)) {
  config_.validate();
  const double r = config_.ball_radius_px;
  for (const auto& p : path_.points()) {
    if (p.p_px.x < r || p.p_px.y < r || p.p_px.x > config_.size.width - 1 - r ||
        p.p_px.y > config_.size.height - 1 - r) {
      throw std::invalid_argument(
        "path point (" + std::to_string(p.p_px.x) + ", " + std::to_string(p.p_px.y) + ") at " +
        std::to_string(p.t_s) + " s puts the ball (radius " + std::to_string(r) +
        " px) outside the " + std::to_string(config_.size.width) + "x" +
        std::to_string(config_.size.height) + " image");
    }
  }
  // Background: a grey vertical gradient with clutter, drawn once from the seed.
  background_.create(config_.size, CV_8UC3);
  for (int y = 0; y < background_.rows; ++y) {
    const double w = static_cast<double>(y) / (background_.rows - 1);
    background_.row(y).setTo(cv::Scalar(110 - 40 * w, 105 - 30 * w, 100 - 20 * w));
  }
  cv::RNG rng(mix(config_.seed));
  const int ball_hue = hue_of(config_.ball_bgr);
  const int w = config_.size.width;
  const int h = config_.size.height;
  for (int i = 0; i < config_.clutter; ++i) {
    const cv::Scalar colour = clutter_colour(rng, ball_hue);
    const cv::Point c(rng.uniform(0, w), rng.uniform(0, h));
    const int a = rng.uniform(5, 60);
    const int b = rng.uniform(5, 60);
    switch (rng.uniform(0, 4)) {
      case 0:
        cv::rectangle(background_, cv::Rect(c.x - a, c.y - b, 2 * a, 2 * b), colour, cv::FILLED);
        break;
      case 1:
        cv::ellipse(background_, c, cv::Size(a, b), rng.uniform(0.0, 180.0), 0, 360, colour,
                    cv::FILLED, cv::LINE_AA);
        break;
      case 2:
        cv::line(background_, c, cv::Point(c.x + rng.uniform(-120, 120), c.y + rng.uniform(-120, 120)),
                 colour, rng.uniform(2, 7), cv::LINE_AA);
        break;
      default: {
        const std::vector<cv::Point> tri{c, {c.x + a, c.y + rng.uniform(-b, b)},
                                         {c.x + rng.uniform(-a, a), c.y + b}};
        cv::fillConvexPoly(background_, tri, colour, cv::LINE_AA);
        break;
      }
    }
  }
}

uint64_t SyntheticScene::frames_per_cycle() const noexcept {
  return static_cast<uint64_t>(std::ceil(cycle_s() * config_.fps - 1e-9));
}

std::vector<cv::Point2d> SyntheticScene::ball_positions(uint64_t index) const {
  const double t = static_cast<double>(index) / config_.fps;
  const double u = std::fmod(t, cycle_s()) - config_.pause_s;
  const double d = path_.duration_s();
  std::vector<cv::Point2d> out;
  if (u < 0.0 || u > d) {
    return out;
  }
  const int n = config_.exposure_s > 0.0 ? kExposureSamples : 1;
  for (int k = 0; k < n; ++k) {
    const double off = n > 1 ? config_.exposure_s * (static_cast<double>(k) / (n - 1) - 0.5) : 0.0;
    out.push_back(path_.at(std::clamp(u + off, 0.0, d)));
  }
  return out;
}

bool SyntheticScene::truth(uint64_t index, cv::Point2d& centre_px) const {
  const auto pos = ball_positions(index);
  if (pos.empty()) {
    return false;
  }
  cv::Point2d sum;
  for (const auto& p : pos) {
    sum += p;
  }
  centre_px = sum * (1.0 / static_cast<double>(pos.size()));
  return true;
}

void SyntheticScene::draw_face(cv::Mat& img, double t, cv::Rect& box) const {
  const cv::Size sz = config_.size;
  const double two_pi = 2.0 * M_PI;
  const cv::Point2d c(sz.width * (0.75 + 0.06 * std::sin(two_pi * t / 5.3)),
                      sz.height * (0.42 + 0.04 * std::sin(two_pi * t / 3.7)));
  // Leaning towards and away from the camera.
  const double r = config_.distractor_radius_px * (1.0 + 0.25 * std::sin(two_pi * t / 4.1));
  const cv::Size axes(static_cast<int>(0.78 * r), static_cast<int>(r));
  // Hair, face, a lit cheek and the eyes; skin H ~ 12, S ~ 90: outside any saturated range.
  cv::ellipse(img, cv::Point(c + cv::Point2d(0, -0.25 * r)),
              cv::Size(static_cast<int>(0.86 * r), static_cast<int>(0.9 * r)), 0, 180, 360,
              cv::Scalar(30, 35, 45), cv::FILLED, cv::LINE_AA);
  cv::ellipse(img, cv::Point(c), axes, 0, 0, 360, cv::Scalar(140, 170, 215), cv::FILLED,
              cv::LINE_AA);
  cv::ellipse(img, cv::Point(c + cv::Point2d(-0.25 * r, -0.15 * r)),
              cv::Size(static_cast<int>(0.3 * r), static_cast<int>(0.35 * r)), 0, 0, 360,
              cv::Scalar(150, 182, 228), cv::FILLED, cv::LINE_AA);
  for (const double side : {-1.0, 1.0}) {
    cv::ellipse(img, cv::Point(c + cv::Point2d(side * 0.3 * r, -0.1 * r)),
                cv::Size(std::max(1, static_cast<int>(0.1 * r)), std::max(1, static_cast<int>(0.06 * r))),
                0, 0, 360, cv::Scalar(40, 40, 50), cv::FILLED, cv::LINE_AA);
  }
  box = cv::Rect(static_cast<int>(c.x) - axes.width, static_cast<int>(c.y - 1.15 * r),
                 2 * axes.width + 1, static_cast<int>(2.15 * r) + 1) &
        cv::Rect(cv::Point(), sz);
}

void SyntheticScene::draw_ball(cv::Mat& img, const std::vector<cv::Point2d>& centres) const {
  const double r = config_.ball_radius_px;
  double x0 = centres.front().x, x1 = x0, y0 = centres.front().y, y1 = y0;
  for (const auto& c : centres) {
    x0 = std::min(x0, c.x);
    x1 = std::max(x1, c.x);
    y0 = std::min(y0, c.y);
    y1 = std::max(y1, c.y);
  }
  const cv::Rect roi = cv::Rect(cv::Point(static_cast<int>(std::floor(x0 - r - 1)),
                                          static_cast<int>(std::floor(y0 - r - 1))),
                                cv::Point(static_cast<int>(std::ceil(x1 + r + 2)),
                                          static_cast<int>(std::ceil(y1 + r + 2)))) &
                       cv::Rect(cv::Point(), img.size());
  const double r2 = r * r;
  const double weight = 1.0 / (static_cast<double>(centres.size()) * kEdgeSamples * kEdgeSamples);
  const cv::Vec3b ball = config_.ball_bgr;
  for (int y = roi.y; y < roi.br().y; ++y) {
    auto* row = img.ptr<cv::Vec3b>(y);
    for (int x = roi.x; x < roi.br().x; ++x) {
      // Coverage of pixel [x - 0.5, x + 0.5] x [y - 0.5, y + 0.5], averaged over the exposure.
      double a = 0.0;
      for (const auto& c : centres) {
        const double dx = x - c.x;
        const double dy = y - c.y;
        const double d2 = dx * dx + dy * dy;
        if (d2 > (r + 0.71) * (r + 0.71)) {
          continue;
        }
        if (d2 < (r - 0.71) * (r - 0.71)) {
          a += kEdgeSamples * kEdgeSamples;
          continue;
        }
        for (int j = 0; j < kEdgeSamples; ++j) {
          const double sy = dy + (j + 0.5) / kEdgeSamples - 0.5;
          for (int i = 0; i < kEdgeSamples; ++i) {
            const double sx = dx + (i + 0.5) / kEdgeSamples - 0.5;
            a += (sx * sx + sy * sy <= r2) ? 1.0 : 0.0;
          }
        }
      }
      a *= weight;
      if (a > 0.0) {
        for (int ch = 0; ch < 3; ++ch) {
          row[x][ch] = cv::saturate_cast<uint8_t>((1.0 - a) * row[x][ch] + a * ball[ch]);
        }
      }
    }
  }
}

SyntheticFrame SyntheticScene::render(uint64_t index) const {
  SyntheticFrame f;
  f.t_s = static_cast<double>(index) / config_.fps;
  cv::Mat img = background_.clone();
  if (config_.distractor) {
    draw_face(img, f.t_s, f.distractor_box);
  }
  const auto pos = ball_positions(index);
  if (!pos.empty()) {
    draw_ball(img, pos);
    f.visible = truth(index, f.centre_px);
  }
  if (config_.lighting_drift > 0.0 || config_.noise_sigma > 0.0) {
    const double ph = 2.0 * M_PI * f.t_s / config_.lighting_period_s;
    const double a = config_.lighting_drift;
    // A slightly different phase per channel: the white balance drifts too.
    const cv::Scalar gain(1.0 + a * std::sin(ph), 1.0 + a * std::sin(ph + 0.5),
                          1.0 + a * std::sin(ph + 1.0));
    cv::Mat lit;
    img.convertTo(lit, CV_32FC3);
    cv::multiply(lit, gain, lit);
    if (config_.noise_sigma > 0.0) {
      cv::Mat noise(img.size(), CV_32FC3);
      cv::RNG rng(mix(config_.seed ^ mix(index + 1)));
      rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0.0), cv::Scalar::all(config_.noise_sigma));
      lit += noise;
    }
    lit.convertTo(img, CV_8UC3);
  }
  f.bgr = img;
  return f;
}

}  // namespace airpath::vision
