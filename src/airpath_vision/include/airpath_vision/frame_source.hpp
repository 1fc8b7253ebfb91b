// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_VISION__FRAME_SOURCE_HPP_
#define AIRPATH_VISION__FRAME_SOURCE_HPP_

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "airpath_vision/synthetic_scene.hpp"

namespace airpath::vision {

/// One camera frame.
struct Frame {
  cv::Mat bgr;           ///< CV_8UC3
  uint64_t index = 0;    ///< position in the source, 0-based (a skipped file keeps its number)
  double t_s = 0.0;      ///< media time: position in the video or sequence, s
  int64_t stamp_ns = 0;  ///< capture time on the host clock (devices only; 0: not known)
};

/// Result of FrameSource::read().
enum class ReadStatus {
  kFrame,    ///< 'out' holds the next frame
  kSkipped,  ///< an unreadable image was skipped (last_error() says which); read on
  kEnd,      ///< no more frames (last_error() notes a video that ended early)
};

/// A pull source of frames (files and synthetic scenes); devices are V4l2Camera.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Reads the next frame into 'out'.
  virtual ReadStatus read(Frame& out) = 0;
  /// Starts again from the first frame.
  virtual void rewind() = 0;
  /// The source's own frame rate, Hz (0 when it has none).
  virtual double fps() const = 0;
  /// For logs: "video 'a.avi' (640x480, 30 fps)".
  virtual std::string describe() const = 0;
  /// Why the last read() returned kSkipped, or why a video ended early.
  const std::string& last_error() const noexcept { return last_error_; }

 protected:
  std::string last_error_;
};

/// A video file in any format the installed OpenCV reads (its FFmpeg backend when present,
/// else whichever backend accepts it).
/// Frames that do not decode are skipped by OpenCV's reader itself; a failed read is the end.
class VideoFileSource : public FrameSource {
 public:
  /// Throws std::runtime_error ("cannot open video 'f': ...") for a missing or unreadable file.
  explicit VideoFileSource(std::string file);
  ReadStatus read(Frame& out) override;
  void rewind() override;
  double fps() const override { return fps_; }
  std::string describe() const override;

 private:
  void open();
  std::string file_;
  cv::VideoCapture capture_;
  double fps_ = 0.0;
  double frame_count_ = 0.0;
  uint64_t next_index_ = 0;
};

/// The image files of a folder (png, jpg, jpeg, bmp, tif, tiff, ppm, pgm, pbm, pnm, webp,
/// case-insensitive) in name order; other files are ignored. A file that does not decode is
/// skipped (kSkipped) and keeps its index.
class ImageFolderSource : public FrameSource {
 public:
  /// 'fps' gives the media time of image i (i / fps). Throws std::runtime_error for a missing
  /// folder or one without images.
  ImageFolderSource(std::string dir, double fps);
  ReadStatus read(Frame& out) override;
  void rewind() override { next_ = 0; }
  double fps() const override { return fps_; }
  std::string describe() const override;
  const std::vector<std::string>& files() const noexcept { return files_; }

 private:
  std::string dir_;
  double fps_;
  std::vector<std::string> files_;
  size_t next_ = 0;
};

/// A SyntheticScene as a source: one pause-stroke-pause cycle, or 'frames' frames when > 0
/// (later cycles repeat the stroke).
class SyntheticSource : public FrameSource {
 public:
  SyntheticSource(SyntheticScene scene, uint64_t frames);
  ReadStatus read(Frame& out) override;
  void rewind() override { next_ = 0; }
  double fps() const override { return scene_.config().fps; }
  std::string describe() const override;
  const SyntheticScene& scene() const noexcept { return scene_; }

 private:
  SyntheticScene scene_;
  uint64_t frames_;
  uint64_t next_ = 0;
};

/// Settings of a V4L2 webcam.
struct V4l2Settings {
  std::string device = "0";  ///< index N (/dev/videoN) or a device path
  int width_px = 640;
  int height_px = 480;
  double fps = 0.0;          ///< requested rate (0: the driver's default)
  double exposure = -1.0;    ///< CAP_PROP_EXPOSURE in the driver's units (< 0: automatic)
};

/// A webcam through OpenCV's V4L2 backend with a grab thread that keeps only the newest frame,
/// so frames queued in the driver never add latency
/// (../shared/reference/control_spline_vision.md §3.3).
///
/// The grab thread blocks in VideoCapture::read(); after each frame (and when the device
/// fails) it calls the 'on_frame' notification, which must be cheap and thread-safe (set a
/// guard condition). Each frame is stamped with its capture time: the driver's buffer time
/// (CAP_PROP_POS_MSEC is the V4L2 buffer timestamp, CLOCK_MONOTONIC, in OpenCV's cap_v4l.cpp)
/// mapped onto the 'now_ns' clock, or the time read() returned if the driver gives none.
class V4l2Camera {
 public:
  /// Opens the device. Throws std::runtime_error ("cannot open camera ...") on failure.
  V4l2Camera(const V4l2Settings& settings, std::function<int64_t()> now_ns);
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;
  ~V4l2Camera();

  /// Starts the grab thread.
  void start(std::function<void()> on_frame);
  /// Stops and joins it (returns within one frame period).
  void stop();

  /// Moves the newest frame not taken yet into 'out'; false if there is none.
  bool take_newest(Frame& out);
  /// Frames replaced by a newer one before they were taken.
  uint64_t overwritten() const noexcept { return overwritten_.load(); }
  /// Non-empty once the device failed; the grab thread has then ended.
  std::string error() const;
  std::string describe() const;

 private:
  void grab_loop();
  void fail(const std::string& what);
  /// Calls on_frame_; false (and error() set) if it threw.
  bool notify();

  V4l2Settings settings_;
  std::function<int64_t()> now_ns_;
  cv::VideoCapture capture_;
  std::function<void()> on_frame_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> overwritten_{0};
  mutable std::mutex mutex_;  // guards newest_, have_newest_, error_
  Frame newest_;
  bool have_newest_ = false;
  std::string error_;
  uint64_t grabbed_ = 0;
};

}  // namespace airpath::vision

#endif  // AIRPATH_VISION__FRAME_SOURCE_HPP_
