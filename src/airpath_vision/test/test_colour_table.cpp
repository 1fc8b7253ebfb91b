// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

#include "airpath_vision/colour_table.hpp"

namespace {

using airpath::vision::ColourTable;
using airpath::vision::HsvRange;
using airpath::vision::parse_hsv_range;

// cvtColor + inRange (two for a wrapping hue) over 'bgr': the definition the table must match.
cv::Mat reference_mask(const cv::Mat& bgr, const HsvRange& r) {
  cv::Mat hsv, a, b;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  if (r.wraps()) {
    cv::inRange(hsv, cv::Scalar(r.lo[0], r.lo[1], r.lo[2]), cv::Scalar(179, r.hi[1], r.hi[2]), a);
    cv::inRange(hsv, cv::Scalar(0, r.lo[1], r.lo[2]), cv::Scalar(r.hi[0], r.hi[1], r.hi[2]), b);
    cv::bitwise_or(a, b, a);
  } else {
    cv::inRange(hsv, cv::Scalar(r.lo[0], r.lo[1], r.lo[2]), cv::Scalar(r.hi[0], r.hi[1], r.hi[2]), a);
  }
  return a;
}

// Tests that the two-level table answers exactly like cvtColor + inRange on 16 whole
// blue-slices of the colour cube and on a million random colours.
void expect_matches_opencv(const HsvRange& range) {
  const ColourTable table(range);
  cv::Mat slice(256, 256, CV_8UC3);
  for (int b = 0; b < 256; b += 17) {
    for (int g = 0; g < 256; ++g) {
      for (int r = 0; r < 256; ++r) {
        slice.at<cv::Vec3b>(g, r) = cv::Vec3b(static_cast<uint8_t>(b), static_cast<uint8_t>(g),
                                              static_cast<uint8_t>(r));
      }
    }
    const cv::Mat want = reference_mask(slice, range);
    int wrong = 0;
    for (int g = 0; g < 256; ++g) {
      for (int r = 0; r < 256; ++r) {
        wrong += table.contains(slice.ptr<uint8_t>(g) + 3 * r) != (want.at<uint8_t>(g, r) != 0);
      }
    }
    ASSERT_EQ(wrong, 0) << "blue " << b << ", range " << range.to_string();
  }
  cv::Mat random(1000, 1000, CV_8UC3);
  cv::RNG rng(42);
  rng.fill(random, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat want = reference_mask(random, range);
  int wrong = 0;
  for (int y = 0; y < random.rows; ++y) {
    for (int x = 0; x < random.cols; ++x) {
      wrong += table.contains(random.ptr<uint8_t>(y) + 3 * x) != (want.at<uint8_t>(y, x) != 0);
    }
  }
  EXPECT_EQ(wrong, 0) << range.to_string();
}

TEST(ColourTable, matches_cvtcolor_and_inrange_for_green) {
  expect_matches_opencv({{45, 100, 70}, {75, 255, 255}});
}

TEST(ColourTable, matches_cvtcolor_and_inrange_for_red_that_wraps_through_zero) {
  expect_matches_opencv({{170, 120, 70}, {10, 255, 255}});
}

TEST(ColourTable, matches_cvtcolor_and_inrange_for_a_thin_range) {
  expect_matches_opencv({{100, 37, 201}, {101, 38, 203}});
}

TEST(ColourTable, stores_only_cells_cut_by_the_range_surface) {
  const ColourTable table({{45, 100, 70}, {75, 255, 255}});
  EXPECT_GT(table.mixed_cells(), 0u);
  EXPECT_LT(table.mixed_cells(), 32768u / 4);
}

TEST(HsvRange, parses_the_detect_syntax) {
  const HsvRange r = parse_hsv_range("170,120,70:10,255,255");
  EXPECT_EQ(r.lo, (std::array<int, 3>{170, 120, 70}));
  EXPECT_EQ(r.hi, (std::array<int, 3>{10, 255, 255}));
  EXPECT_TRUE(r.wraps());
  EXPECT_EQ(r.to_string(), "170,120,70:10,255,255");
  EXPECT_TRUE(r.contains_hsv(175, 200, 200));
  EXPECT_TRUE(r.contains_hsv(3, 200, 200));
  EXPECT_FALSE(r.contains_hsv(90, 200, 200));
  EXPECT_FALSE(r.contains_hsv(3, 100, 200));  // S below 120
}

TEST(HsvRange, rejects_malformed_text_with_a_message_naming_the_problem) {
  for (const char* bad : {"", "1,2,3", "1,2:4,5,6", "1,2,3,4:5,6,7", "a,2,3:4,5,6", "1,2,3:4,5,6:7"}) {
    EXPECT_THROW(parse_hsv_range(bad), std::invalid_argument) << bad;
  }
  try {
    parse_hsv_range("0,0,0:180,255,255");
    FAIL() << "H 180 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("H bound 180"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_hsv_range("0,200,0:179,100,255"), std::invalid_argument);  // S lo > hi
}

}  // namespace
