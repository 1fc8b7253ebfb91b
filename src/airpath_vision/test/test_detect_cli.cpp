// Copyright 2026 airpath developers. Apache-2.0.
//
// `airpath detect` as a user runs it: the installed executable, its exit code, its output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "airpath_vision/synthetic_scene.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) {
    out.push_back(l);
  }
  return out;
}

class DetectCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("airpath_detect_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt";
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd = std::string(DETECT_EXE) + " " + args + " >" + out.string() + " 2>" +
                            err.string() + " </dev/null";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }

  // Exit 2 and exactly one line on stderr that contains 'what'.
  void expect_bad_input(const std::string& args, const std::string& what) {
    const Result r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    const auto l = lines(r.err);
    ASSERT_EQ(l.size(), 1u) << args << "\n" << r.err;
    EXPECT_EQ(l[0].rfind("airpath detect: ", 0), 0u) << l[0];
    EXPECT_NE(l[0].find(what), std::string::npos) << l[0];
    EXPECT_TRUE(r.out.empty()) << r.out;
  }

  fs::path dir_;
};

TEST_F(DetectCli, missing_inputs_give_one_error_line_and_exit_2) {
  expect_bad_input("--video " + (dir_ / "missing.mp4").string(), "no such file");
  expect_bad_input("--images " + (dir_ / "missing").string(), "no such folder");
  expect_bad_input("--device 97", "/dev/video97");
  std::ofstream(dir_ / "junk.avi") << "junk";
  expect_bad_input("--video " + (dir_ / "junk.avi").string(), "cannot open video");
}

TEST_F(DetectCli, bad_options_give_one_error_line_and_exit_2) {
  expect_bad_input("", "exactly one of");
  expect_bad_input("--video a.avi --images b", "excludes");
  expect_bad_input("--images " + dir_.string() + " --hsv 1,2,3", "H_LO,S_LO,V_LO:H_HI,S_HI,V_HI");
  expect_bad_input("--images " + dir_.string() + " --hsv 0,0,0:200,255,255", "H bound 200");
  expect_bad_input("--images " + dir_.string() + " --bogus", "bogus");
  expect_bad_input("--images " + dir_.string() + " --min-area -3", "min_area_px");
}

// Tests the CSV of an image folder: a ball at known centres, an empty frame, an unreadable
// file (skipped and counted, exit 0), and the debug images.
TEST_F(DetectCli, writes_points_and_debug_images_for_an_image_folder) {
  airpath::vision::SyntheticSceneConfig c;
  c.size = {320, 240};
  c.pause_s = 0.0;
  const airpath::vision::SyntheticScene scene(
    c, airpath::vision::GesturePath::figure(airpath::vision::Figure::kCircle, c.size, 1.0));
  const fs::path images = dir_ / "images";
  fs::create_directories(images);
  std::vector<cv::Point2d> truth;
  for (int i = 0; i < 4; ++i) {
    const auto f = scene.render(static_cast<uint64_t>(8 * i));
    cv::imwrite((images / ("img_" + std::to_string(i) + ".png")).string(), f.bgr);
    truth.push_back(f.centre_px);
  }
  cv::imwrite((images / "img_4.png").string(), cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90)));
  std::ofstream(images / "img_5.png") << "broken";
  const fs::path csv = dir_ / "points.csv";
  const fs::path debug = dir_ / "debug";
  const Result r = run("--images " + images.string() + " --out " + csv.string() + " --debug-dir " +
                       debug.string() + " --fps 10");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("img_5.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("5 frame(s), 4 with a blob, 1 unreadable skipped"), std::string::npos) << r.err;
  const auto rows = lines(slurp(csv));
  ASSERT_EQ(rows.size(), 6u) << slurp(csv);
  EXPECT_EQ(rows[0], "frame,t_s,x_px,y_px,area_px");
  for (int i = 0; i < 4; ++i) {
    int frame = -1;
    double t = 0, x = 0, y = 0, area = 0;
    ASSERT_EQ(std::sscanf(rows[static_cast<size_t>(i + 1)].c_str(), "%d,%lf,%lf,%lf,%lf", &frame,
                          &t, &x, &y, &area), 5) << rows[static_cast<size_t>(i + 1)];
    EXPECT_EQ(frame, i);
    EXPECT_DOUBLE_EQ(t, 0.1 * i);
    EXPECT_LT(std::hypot(x - truth[static_cast<size_t>(i)].x, y - truth[static_cast<size_t>(i)].y), 1.5);
    EXPECT_GT(area, 300.0);  // pi * 12^2 = 452
  }
  EXPECT_EQ(rows[5], "4,0.400000,,,0");
  EXPECT_TRUE(fs::exists(debug / "000000_mask.png"));
  EXPECT_TRUE(fs::exists(debug / "000004_annotated.png"));
  const cv::Mat mask = cv::imread((debug / "000000_mask.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(mask.empty());
  EXPECT_EQ(mask.at<uint8_t>(static_cast<int>(truth[0].y), static_cast<int>(truth[0].x)), 255);
}

// Tests a video: one row per frame with the file's own frame rate in t_s.
TEST_F(DetectCli, writes_one_row_per_video_frame) {
  airpath::vision::SyntheticSceneConfig c;
  c.size = {320, 240};
  c.pause_s = 0.0;
  const airpath::vision::SyntheticScene scene(
    c, airpath::vision::GesturePath::figure(airpath::vision::Figure::kLine, c.size, 1.0));
  const fs::path video = dir_ / "line.avi";
  std::vector<cv::Point2d> truth;
  {
    cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 25.0, c.size);
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 10; ++i) {
      const auto f = scene.render(static_cast<uint64_t>(i));
      w.write(f.bgr);
      truth.push_back(f.centre_px);
    }
  }
  const Result r = run("--video " + video.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = lines(r.out);
  ASSERT_EQ(rows.size(), 11u) << r.out;
  for (int i = 0; i < 10; ++i) {
    int frame = -1;
    double t = 0, x = 0, y = 0, area = 0;
    ASSERT_EQ(std::sscanf(rows[static_cast<size_t>(i + 1)].c_str(), "%d,%lf,%lf,%lf,%lf", &frame,
                          &t, &x, &y, &area), 5);
    EXPECT_EQ(frame, i);
    EXPECT_NEAR(t, i / 25.0, 1e-6);
    EXPECT_LT(std::hypot(x - truth[static_cast<size_t>(i)].x, y - truth[static_cast<size_t>(i)].y), 1.5);
  }
}

TEST_F(DetectCli, prints_help_and_exits_0) {
  const Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--debug-dir"), std::string::npos);
}

}  // namespace
