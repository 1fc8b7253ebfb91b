// Copyright 2026 airpath developers. Apache-2.0.
//
// A video written with OpenCV's VideoWriter, played by the camera component's `video` source
// through the host into the detector: the observations match the known centres.
#include <gtest/gtest.h>
#include <unistd.h>

#include <opencv2/videoio.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "airpath_core/host.hpp"
#include "airpath_core/testing.hpp"
#include "airpath_vision/synthetic_scene.hpp"

namespace {

namespace fs = std::filesystem;
using airpath::core::ComponentIndex;

TEST(VideoRoundtrip, detections_of_a_played_video_match_the_known_centres) {
  const fs::path file = fs::temp_directory_path() / ("airpath_roundtrip_" + std::to_string(getpid()) + ".avi");
  airpath::vision::SyntheticSceneConfig c;
  c.size = {320, 240};
  c.pause_s = 0.0;
  c.ball_bgr = {30, 30, 220};  // red
  const airpath::vision::SyntheticScene scene(
    c, airpath::vision::GesturePath::figure(airpath::vision::Figure::kFigureEight, c.size, 2.0));
  constexpr int kFrames = 60;
  std::vector<cv::Point2d> truth;
  {
    // FFV1 is lossless, so what the detector sees is what was rendered.
    cv::VideoWriter w(file.string(), cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 30.0, c.size);
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < kFrames; ++i) {
      const auto f = scene.render(static_cast<uint64_t>(i));
      w.write(f.bgr);
      truth.push_back(f.centre_px);
    }
  }

  airpath::core::ProcessSpec spec;
  spec.name = "roundtrip";
  spec.domain_id = airpath::core::testing::test_domain();
  spec.instances.push_back({"camera", "airpath_vision::Camera",
                            YAML::Load("{source: video, exit_at_end: true, exit_delay_s: 0.2, video_file: '" +
                                       file.string() + "'}"),
                            {}, {}, 1});
  spec.instances.push_back({"detector", "airpath_vision::BlobDetector",
                            YAML::Load("{hsv_lo: [170, 120, 70], hsv_hi: [10, 255, 255]}"), {}, {}, 2});
  airpath::core::Participant participant(spec.domain_id);
  auto qos = airpath::core::qos_profile("sensor");
  qos.depth = 1000;
  airpath::core::Reader<airpath::msg::BlobObservation> blobs(participant, "vision/blob", qos);
  airpath::core::Host host(spec, ComponentIndex());
  // The camera ends the run at the end of the video (exit 0); the duration is only a bound.
  ASSERT_EQ(host.run(30.0), 0);

  std::map<uint64_t, airpath::msg::BlobObservation> got;
  int64_t last_stamp = 0;
  bool increasing = true;
  blobs.take([&](const airpath::msg::BlobObservation& o, const dds_sample_info_t&) {
    increasing = increasing && o.header.stamp_ns > last_stamp;
    last_stamp = o.header.stamp_ns;
    EXPECT_STREQ(o.header.frame_id, "camera");
    EXPECT_EQ(o.image_width_px, 320u);
    EXPECT_EQ(o.image_height_px, 240u);
    got[o.frame_index] = o;
  });
  EXPECT_TRUE(increasing);
  // Frames go out at the file's 30 fps; the sensor profile may drop one now and then.
  ASSERT_GE(got.size(), static_cast<size_t>(kFrames * 8 / 10));
  double sum = 0.0;
  for (const auto& [i, o] : got) {
    ASSERT_LT(i, static_cast<uint64_t>(kFrames));
    ASSERT_TRUE(o.found) << "frame " << i;
    const double e = std::hypot(o.x_px - truth[i].x, o.y_px - truth[i].y);
    EXPECT_LT(e, 1.5) << "frame " << i;
    sum += e;
  }
  EXPECT_LT(sum / static_cast<double>(got.size()), 0.5);
  fs::remove(file);
}

}  // namespace
