// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "airpath_vision/frame_source.hpp"

namespace {

namespace fs = std::filesystem;
using airpath::vision::Frame;
using airpath::vision::ImageFolderSource;
using airpath::vision::ReadStatus;
using airpath::vision::VideoFileSource;

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("airpath_vision_src_" + std::to_string(getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

cv::Mat solid(int value) { return cv::Mat(48, 64, CV_8UC3, cv::Scalar(value, value, value)); }

// Tests name order, that other files are ignored, and that an undecodable image is skipped,
// reported and keeps its index so indices stay file positions.
TEST(ImageFolderSource, reads_images_in_name_order_and_skips_unreadable_ones) {
  TempDir dir;
  cv::imwrite(dir / "frame_002.png", solid(20));
  cv::imwrite(dir / "frame_000.png", solid(0));
  cv::imwrite(dir / "frame_003.JPG", solid(30));
  std::ofstream(dir / "frame_001.png") << "not a png";
  std::ofstream(dir / "notes.txt") << "ignored";
  ImageFolderSource src(dir.str(), 10.0);
  ASSERT_EQ(src.files().size(), 4u);
  Frame f;
  ASSERT_EQ(src.read(f), ReadStatus::kFrame);
  EXPECT_EQ(f.index, 0u);
  EXPECT_EQ(f.bgr.at<cv::Vec3b>(0, 0)[0], 0);
  ASSERT_EQ(src.read(f), ReadStatus::kSkipped);
  EXPECT_NE(src.last_error().find("frame_001.png"), std::string::npos);
  ASSERT_EQ(src.read(f), ReadStatus::kFrame);
  EXPECT_EQ(f.index, 2u);
  EXPECT_DOUBLE_EQ(f.t_s, 0.2);
  EXPECT_EQ(f.bgr.at<cv::Vec3b>(0, 0)[0], 20);
  ASSERT_EQ(src.read(f), ReadStatus::kFrame);
  EXPECT_EQ(f.index, 3u);
  EXPECT_EQ(src.read(f), ReadStatus::kEnd);
  src.rewind();
  ASSERT_EQ(src.read(f), ReadStatus::kFrame);
  EXPECT_EQ(f.index, 0u);
}

TEST(ImageFolderSource, explains_a_missing_or_empty_folder) {
  TempDir dir;
  try {
    ImageFolderSource src(dir / "nope", 30.0);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no such folder"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "a.txt") << "x";
  EXPECT_THROW(ImageFolderSource(dir.str(), 30.0), std::runtime_error);
  EXPECT_THROW(ImageFolderSource(dir / "a.txt", 30.0), std::runtime_error);
}

// Tests a video written with OpenCV's VideoWriter (lossless FFV1) read back frame by frame.
TEST(VideoFileSource, reads_a_written_video_with_its_frame_rate) {
  TempDir dir;
  const std::string file = dir / "clip.avi";
  {
    cv::VideoWriter w(file, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 25.0, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 10; ++i) {
      w.write(solid(10 * i));
    }
  }
  VideoFileSource src(file);
  EXPECT_DOUBLE_EQ(src.fps(), 25.0);
  Frame f;
  for (uint64_t i = 0; i < 10; ++i) {
    ASSERT_EQ(src.read(f), ReadStatus::kFrame) << i;
    EXPECT_EQ(f.index, i);
    EXPECT_NEAR(f.t_s, i / 25.0, 1e-12);
    EXPECT_EQ(f.bgr.type(), CV_8UC3);
    EXPECT_EQ(f.bgr.at<cv::Vec3b>(10, 10)[1], 10 * i);
  }
  EXPECT_EQ(src.read(f), ReadStatus::kEnd);
  src.rewind();
  ASSERT_EQ(src.read(f), ReadStatus::kFrame);
  EXPECT_EQ(f.index, 0u);
}

TEST(VideoFileSource, explains_a_missing_or_undecodable_file) {
  TempDir dir;
  try {
    VideoFileSource src(dir / "missing.avi");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open video"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
  std::ofstream(dir / "text.avi") << "this is not a video";
  EXPECT_THROW(VideoFileSource(dir / "text.avi"), std::runtime_error);
  EXPECT_THROW(VideoFileSource(dir.str()), std::runtime_error);
}

// Tests that a missing camera or a non-camera device is an error, not a hang (no hardware).
TEST(V4l2Camera, explains_a_missing_device) {
  try {
    airpath::vision::V4l2Settings s;
    s.device = "97";
    airpath::vision::V4l2Camera cam(s, [] { return int64_t{0}; });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/video97"), std::string::npos) << e.what();
  }
  // A path that exists but is no camera.
  airpath::vision::V4l2Settings s;
  s.device = "/dev/null";
  EXPECT_THROW(airpath::vision::V4l2Camera(s, [] { return int64_t{0}; }), std::runtime_error);
}

TEST(SyntheticSource, plays_one_cycle_or_the_requested_frames) {
  airpath::vision::SyntheticSceneConfig c;
  c.size = {64, 48};
  c.ball_radius_px = 3.0;
  c.pause_s = 0.5;
  const auto path = airpath::vision::GesturePath::figure(airpath::vision::Figure::kLine, c.size, 1.0);
  airpath::vision::SyntheticSource one(airpath::vision::SyntheticScene(c, path), 0);
  airpath::vision::SyntheticSource some(airpath::vision::SyntheticScene(c, path), 70);
  Frame f;
  int n = 0;
  while (one.read(f) == ReadStatus::kFrame) {
    EXPECT_EQ(f.index, static_cast<uint64_t>(n++));
  }
  EXPECT_EQ(n, 60);  // (0.5 + 1 + 0.5) s at 30 fps
  n = 0;
  while (some.read(f) == ReadStatus::kFrame) {
    ++n;
  }
  EXPECT_EQ(n, 70);
}

}  // namespace
