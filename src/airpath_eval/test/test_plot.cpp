// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "airpath_eval/evaluator_core.hpp"
#include "airpath_eval/plot_core.hpp"
#include "eval_test_util.hpp"

using airpath::eval::PlotFrame;
using airpath::eval::RunData;
using airpath::eval::Vec2;
using airpath::eval::test::corner_plan;
using airpath::eval::test::corner_run;
using airpath::eval::test::offset_run;
using airpath::eval::test::straight_plan;
using airpath::eval::test::TempDir;

namespace {

bool is_red(const cv::Vec3b& bgr) { return bgr[2] > 200 && bgr[1] < 90 && bgr[0] < 90; }
bool is_blue(const cv::Vec3b& bgr) { return bgr[0] > 200 && bgr[1] < 90 && bgr[2] < 90; }
bool is_green(const cv::Vec3b& bgr) { return bgr[1] > 100 && bgr[0] < 90 && bgr[2] < 90; }

// Green pixels of 'img' in the square of half side 'half_px' around 'centre'.
int green_around(const cv::Mat& img, Vec2 centre, int half_px) {
  int n = 0;
  for (int dy = -half_px; dy <= half_px; ++dy) {
    for (int dx = -half_px; dx <= half_px; ++dx) {
      n += is_green(img.at<cv::Vec3b>(static_cast<int>(std::lround(centre.y)) + dy,
                                      static_cast<int>(std::lround(centre.x)) + dx)) ? 1 : 0;
    }
  }
  return n;
}

cv::Vec3b at(const cv::Mat& img, Vec2 px) {
  return img.at<cv::Vec3b>(static_cast<int>(std::lround(px.y)),
                           static_cast<int>(std::lround(px.x)));
}

// Writes the plot of 'run' and reads it back.
cv::Mat plot(const RunData& run, const TempDir& tmp) {
  const auto path = tmp.path() / "plot.png";
  airpath::eval::write_plot(path, run, airpath::eval::evaluate(run));
  return cv::imread(path.string(), cv::IMREAD_COLOR);
}

}  // namespace

// One mm is the same number of pixels along x and y, and y points up.
TEST(PlotFrame, has_equal_scale_and_y_up) {
  const std::vector<Vec2> planned{{0.0, 0.0}, {2.0, 0.0}, {2.0, 0.5}};
  const PlotFrame f = airpath::eval::plot_frame(planned, {});
  const Vec2 o = f.to_pixel({0.0, 0.0});
  const Vec2 ex = f.to_pixel({1.0, 0.0});
  const Vec2 ey = f.to_pixel({0.0, 1.0});
  EXPECT_NEAR(ex.x - o.x, 1000.0 * f.px_per_mm, 1e-9);
  EXPECT_NEAR(o.y - ey.y, 1000.0 * f.px_per_mm, 1e-9);
  EXPECT_NEAR(ex.y, o.y, 1e-9);
  // The wider side (2 m + 2 x 5 %) fills the 870 px wide plot area.
  EXPECT_NEAR(f.px_per_mm, 870.0 / 2200.0, 1e-12);
  // Every point is inside the plot area.
  for (const Vec2& p : planned) {
    const Vec2 px = f.to_pixel(p);
    EXPECT_GT(px.x, PlotFrame::kLeftPx);
    EXPECT_LT(px.x, PlotFrame::kWidthPx - PlotFrame::kRightPx);
    EXPECT_GT(px.y, PlotFrame::kTopPx);
    EXPECT_LT(px.y, PlotFrame::kHeightPx - PlotFrame::kBottomPx);
  }
  // Ticks at least 80 px apart: 80 px / (0.395 px/mm) = 202 mm -> 500 mm (1, 2, 5 x 10^k).
  EXPECT_EQ(f.tick_mm, 500.0);
}

// A single point gets the minimum span of 2 mm: 680 px / 2 mm on the 680 px high area.
TEST(PlotFrame, gives_a_single_point_the_minimum_span) {
  const std::vector<Vec2> one{{5.0, -3.0}};
  const PlotFrame f = airpath::eval::plot_frame(one, one);
  EXPECT_NEAR(f.px_per_mm, 680.0 / PlotFrame::kMinSpanMm, 1e-9);
  const Vec2 px = f.to_pixel(one[0]);
  EXPECT_NEAR(px.x, PlotFrame::kLeftPx + 435.0, 1e-6);  // centre of the 870 x 680 px area
  EXPECT_NEAR(px.y, PlotFrame::kTopPx + 340.0, 1e-6);
  EXPECT_THROW(airpath::eval::plot_frame({}, {}), std::invalid_argument);
}

// The planned line is red and the actual one blue where the frame says they are.
TEST(WritePlot, draws_planned_in_red_and_actual_in_blue_at_their_positions) {
  const TempDir tmp("plot");
  RunData run;
  run.controller = "pure_pursuit";
  run.planned = straight_plan();
  run.actual = offset_run(0.1);  // 100 mm beside: ~80 px apart
  const cv::Mat img = plot(run, tmp);
  ASSERT_EQ(img.cols, PlotFrame::kWidthPx);
  ASSERT_EQ(img.rows, PlotFrame::kHeightPx);
  const PlotFrame f = airpath::eval::plot_frame(airpath::eval::planned_points(run),
                                                airpath::eval::actual_points(run));
  int red = 0;
  for (const auto& p : run.planned) {
    red += is_red(at(img, f.to_pixel({p.x_m, p.y_m}))) ? 1 : 0;
  }
  EXPECT_EQ(red, static_cast<int>(run.planned.size()));
  int blue = 0;
  for (const auto& a : run.actual) {
    blue += is_blue(at(img, f.to_pixel({a.x_m, a.y_m}))) ? 1 : 0;
  }
  EXPECT_EQ(blue, static_cast<int>(run.actual.size()));
  // Halfway between the two lines, and in the corners, the background is white (no grid there).
  EXPECT_EQ(at(img, f.to_pixel({0.5123, 0.05})), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(img.at<cv::Vec3b>(2, 2), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(img.at<cv::Vec3b>(797, 997), cv::Vec3b(255, 255, 255));
  // Tick labels and the axis title are drawn below the plot area.
  const cv::Mat labels = img(cv::Rect(PlotFrame::kLeftPx, PlotFrame::kHeightPx -
                                      PlotFrame::kBottomPx + 8, 870, 60));
  cv::Mat gray;
  cv::extractChannel(labels, gray, 1);
  EXPECT_GT(cv::countNonZero(gray < 100), 100);
}

// Close lines (3 mm apart, ~2.4 px): the thinner blue line is on top, the red one shows.
TEST(WritePlot, keeps_the_planned_line_visible_under_a_close_actual_line) {
  const TempDir tmp("plot_close");
  RunData run;
  run.planned = straight_plan();
  run.actual = offset_run(0.003);
  const cv::Mat img = plot(run, tmp);
  const PlotFrame f = airpath::eval::plot_frame(airpath::eval::planned_points(run),
                                                airpath::eval::actual_points(run));
  const Vec2 mid = f.to_pixel({0.5, 0.003});
  EXPECT_TRUE(is_blue(at(img, mid)));
  int red = 0;
  for (int dy = 1; dy <= 5; ++dy) {
    red += is_red(img.at<cv::Vec3b>(static_cast<int>(std::lround(mid.y)) + dy,
                                    static_cast<int>(std::lround(mid.x)))) ? 1 : 0;
  }
  EXPECT_GE(red, 1);
}

// Degenerate and huge extents still make a plot.
TEST(WritePlot, works_for_a_single_point_and_for_kilometres) {
  const TempDir tmp("plot_extent");
  RunData tiny;
  tiny.planned = {{0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0}};
  tiny.actual = {{0.0, 1.0, 1.0, 0.0, 0}};
  const cv::Mat a = plot(tiny, tmp);
  const PlotFrame ft = airpath::eval::plot_frame(airpath::eval::planned_points(tiny),
                                                 airpath::eval::actual_points(tiny));
  EXPECT_TRUE(is_blue(at(a, ft.to_pixel({1.0, 1.0}))));

  RunData far;
  far.planned = {{0.0, 0.0, -5000.0, 2000.0, 0.0, 0.0, 0.0},
                 {1e4, 0.0, 5000.0, 2000.0, 0.0, 0.0, 0.0}};
  far.actual = {{0.0, -5000.0, 2000.5, 0.0, 0}, {1.0, 5000.0, 2000.5, 0.0, 0}};
  const cv::Mat b = plot(far, tmp);
  const PlotFrame ff = airpath::eval::plot_frame(airpath::eval::planned_points(far),
                                                 airpath::eval::actual_points(far));
  EXPECT_EQ(ff.tick_mm, 2e6);  // 80 px / (870 px / 11e6 mm) = 1.01e6 mm -> 2e6
  const cv::Vec3b middle = at(b, ff.to_pixel({0.0, 2000.0}));  // 0.5 mm apart: one line
  EXPECT_TRUE(is_red(middle) || is_blue(middle));
}

TEST(WritePlot, names_the_file_it_cannot_write) {
  RunData run;
  run.planned = straight_plan();
  run.actual = offset_run(0.003);
  try {
    airpath::eval::write_plot("/nonexistent_dir/plot.png", run, airpath::eval::evaluate(run));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/plot.png"), std::string::npos);
  }
}

// The title of a run that did not finish says so first; a finished run's does not.
TEST(WritePlot, titles_an_unfinished_run_unfinished_first) {
  airpath::eval::Report r;
  r.controller = "tracking";
  r.trajectory_id = 3;
  r.rms_mm = 10.5;
  r.max_mm = 20.25;
  r.completion = 0.62;
  r.duration_s = 120.0;
  r.finished = false;
  r.reason = "goal not reached";
  EXPECT_EQ(airpath::eval::plot_title(r),
            "UNFINISHED (goal not reached, 62 % of the path): tracking, trajectory 3: RMS 10.500 "
            "mm, max 20.250 mm, 120.00 s");
  r.finished = true;
  r.reason.clear();
  r.tracking_rms_mm = 3.24;
  EXPECT_EQ(airpath::eval::plot_title(r),
            "tracking, trajectory 3: RMS 10.500 mm, max 20.250 mm, tracking 3.2 mm, 120.00 s");
  r.finished.reset();  // offline: unknown, so not called unfinished
  EXPECT_EQ(airpath::eval::plot_title(r).rfind("tracking,", 0), 0u);
}

// The long title of an unfinished run fits the image: drawn in the title band, clear of the
// left and right edges.
TEST(WritePlot, fits_a_long_title_into_the_image) {
  const TempDir tmp("plot_title");
  RunData run;
  run.controller = "pure_pursuit_with_a_long_name";
  run.trajectory_id = 123456;
  run.finished = true;
  run.planned = straight_plan();
  run.actual = offset_run(0.003);  // 100 mm short of the end: unfinished
  const airpath::eval::Report report = airpath::eval::evaluate(run);
  ASSERT_EQ(airpath::eval::plot_title(report).rfind("UNFINISHED (goal not reached, 90 % ", 0), 0u);
  const cv::Mat img = plot(run, tmp);
  cv::Mat gray;
  cv::cvtColor(img(cv::Rect(0, 5, PlotFrame::kWidthPx, 35)), gray, cv::COLOR_BGR2GRAY);
  const cv::Mat dark = gray < 128;
  EXPECT_GT(cv::countNonZero(dark), 300);
  EXPECT_EQ(cv::countNonZero(dark(cv::Rect(0, 0, 8, 35))), 0);
  EXPECT_EQ(cv::countNonZero(dark(cv::Rect(PlotFrame::kWidthPx - 8, 0, 8, 35))), 0);
}

// Each corner of the plan gets a green diamond (14 px) over both paths, and the legend a row
// for it; a plan without corners has no green anywhere.
TEST(WritePlot, marks_each_corner_with_a_green_diamond) {
  const TempDir tmp("plot_corner");
  RunData run;
  run.planned = corner_plan();
  run.actual = corner_run();
  run.planned[50].corner = true;  // a second corner, halfway along the first leg
  const cv::Mat img = plot(run, tmp);
  const PlotFrame f = airpath::eval::plot_frame(airpath::eval::planned_points(run),
                                                airpath::eval::actual_points(run));
  for (const Vec2 c : {Vec2{0.5, 0.0}, Vec2{0.25, 0.0}}) {
    const Vec2 px = f.to_pixel(c);
    EXPECT_GT(green_around(img, px, 8), 20) << c.x;
    EXPECT_EQ(green_around(img, px, 2), 0) << "a diamond's outline, not a blob: " << c.x;
  }
  // Away from the corners along the path: no mark.
  EXPECT_EQ(green_around(img, f.to_pixel({0.5, 0.25}), 8), 0);
  // The legend (in the empty top left of the L) shows the mark too.
  const cv::Mat legend = img(cv::Rect(PlotFrame::kLeftPx, PlotFrame::kTopPx, 160, 100));
  int legend_green = 0;
  for (int y = 0; y < legend.rows; ++y) {
    for (int x = 0; x < legend.cols; ++x) {
      legend_green += is_green(legend.at<cv::Vec3b>(y, x)) ? 1 : 0;
    }
  }
  EXPECT_GT(legend_green, 20);

  for (auto& p : run.planned) {
    p.corner = false;
  }
  const cv::Mat smooth = plot(run, tmp);
  int green = 0;
  for (int y = 0; y < smooth.rows; ++y) {
    for (int x = 0; x < smooth.cols; ++x) {
      green += is_green(smooth.at<cv::Vec3b>(y, x)) ? 1 : 0;
    }
  }
  EXPECT_EQ(green, 0);
}
