// Copyright 2026 airpath developers. Apache-2.0.
//
// `airpath detect`: runs the blob detector offline over a video, an image folder or a webcam
// and writes one CSV row per frame; --debug-dir shows what the threshold let through.

#include <pthread.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "airpath_vision/blob_detector_core.hpp"
#include "airpath_vision/frame_source.hpp"

namespace {

using airpath::vision::BlobDetector;
using airpath::vision::Detection;
using airpath::vision::Frame;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

/// A bad command line or input: one line, exit 2.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Turns SIGINT/SIGTERM into a flag and a wake-up, from a thread that waits in sigwait.
class StopSignal {
 public:
  StopSignal() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
    thread_ = std::thread([this] {
      int sig = 0;
      while (sigwait(&set_, &sig) == 0) {
        if (done_.load()) {
          return;
        }
        {
          std::lock_guard<std::mutex> lock(mutex);
          stop = true;
        }
        cv.notify_all();
      }
    });
  }
  ~StopSignal() {
    done_.store(true);
    pthread_kill(thread_.native_handle(), SIGTERM);
    thread_.join();
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }

  std::mutex mutex;
  std::condition_variable cv;
  bool stop = false;  // guarded by mutex

 private:
  sigset_t set_{};
  sigset_t old_{};
  std::atomic<bool> done_{false};
  std::thread thread_;
};

class Detector {
 public:
  Detector(BlobDetector detector, std::ostream& out, std::string debug_dir)
  : detector_(std::move(detector)), out_(out), debug_dir_(std::move(debug_dir)) {
    out_ << "frame,t_s,x_px,y_px,area_px\n";
  }

  void process(const Frame& f) {
    const Detection d = detector_.detect(f.bgr);
    ++frames_;
    char row[160];
    if (d.found) {
      ++found_;
      std::snprintf(row, sizeof row, "%llu,%.6f,%.3f,%.3f,%.0f\n",
                    static_cast<unsigned long long>(f.index), f.t_s, d.x_px, d.y_px, d.area_px);
    } else {
      std::snprintf(row, sizeof row, "%llu,%.6f,,,0\n", static_cast<unsigned long long>(f.index),
                    f.t_s);
    }
    out_ << row;
    if (!debug_dir_.empty()) {
      write_debug(f, d);
    }
  }

  uint64_t frames() const { return frames_; }
  uint64_t found() const { return found_; }

 private:
  void write_debug(const Frame& f, const Detection& d) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "%06llu", static_cast<unsigned long long>(f.index));
    const std::string base = (std::filesystem::path(debug_dir_) / stem).string();
    cv::Mat mask;
    detector_.mask(f.bgr, mask);
    cv::Mat annotated = f.bgr.clone();
    // Everything the threshold let through, then the chosen blob.
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(annotated, contours, -1, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
    char text[200];
    if (d.found) {
      cv::rectangle(annotated, d.box, cv::Scalar(0, 255, 0), 1);
      const cv::Point c(static_cast<int>(d.x_px + 0.5), static_cast<int>(d.y_px + 0.5));
      cv::drawMarker(annotated, c, cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 12, 1);
      std::snprintf(text, sizeof text, "frame %llu: x %.2f y %.2f area %.0f conf %.2f",
                    static_cast<unsigned long long>(f.index), d.x_px, d.y_px, d.area_px,
                    d.confidence);
    } else {
      std::snprintf(text, sizeof text, "frame %llu: no blob >= %.0f px in HSV %s",
                    static_cast<unsigned long long>(f.index), detector_.config().min_area_px,
                    detector_.config().hsv.to_string().c_str());
    }
    cv::putText(annotated, text, cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(annotated, text, cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    if (!cv::imwrite(base + "_mask.png", mask) || !cv::imwrite(base + "_annotated.png", annotated)) {
      throw BadInput("cannot write debug images to '" + debug_dir_ + "'");
    }
  }

  BlobDetector detector_;
  std::ostream& out_;
  std::string debug_dir_;
  uint64_t frames_ = 0;
  uint64_t found_ = 0;
};

int run(int argc, char** argv) {
  CLI::App app{"Runs the colour-blob detector over a video, an image folder or a webcam and writes "
               "frame,t_s,x_px,y_px,area_px rows (x and y empty when no blob was found).",
               "airpath detect"};
  std::string video;
  std::string images;
  std::string device;
  std::string hsv_text = airpath::vision::BlobDetectorConfig{}.hsv.to_string();
  std::string out_file;
  std::string debug_dir;
  double min_area_px = airpath::vision::BlobDetectorConfig{}.min_area_px;
  double fps = 30.0;
  uint64_t max_frames = 0;
  bool no_track = false;
  auto* o_video = app.add_option("--video", video, "video file to read");
  auto* o_images = app.add_option("--images", images, "folder of images, read in name order");
  auto* o_device = app.add_option("--device", device, "V4L2 camera: index N (/dev/videoN) or path");
  o_video->excludes(o_images)->excludes(o_device);
  o_images->excludes(o_device);
  app.add_option("--hsv", hsv_text, "colour range H_LO,S_LO,V_LO:H_HI,S_HI,V_HI (OpenCV 8-bit "
                                    "HSV: H 0..179; H_LO > H_HI wraps through red)")
    ->capture_default_str();
  app.add_option("--out", out_file, "CSV file to write (default: standard output)");
  app.add_option("--debug-dir", debug_dir, "write NNNNNN_mask.png and NNNNNN_annotated.png here");
  app.add_option("--min-area", min_area_px, "smallest blob, px")->capture_default_str();
  app.add_option("--fps", fps, "frame rate of an image folder (gives t_s)")->capture_default_str();
  app.add_option("--frames", max_frames, "stop after this many frames (0: all; a camera runs "
                                         "until Ctrl-C)");
  app.add_flag("--no-track", no_track, "search every frame whole (no window around the last blob)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    throw BadInput(std::string(e.what()) + " (see airpath detect --help)");
  }
  const int sources = !video.empty() + !images.empty() + !device.empty();
  if (sources != 1) {
    throw BadInput("give exactly one of --video FILE, --images DIR or --device N "
                   "(see airpath detect --help)");
  }
  airpath::vision::BlobDetectorConfig config;
  try {
    config.hsv = airpath::vision::parse_hsv_range(hsv_text);
    config.min_area_px = min_area_px;
    config.track = !no_track;
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("--hsv/--min-area: ") + e.what());
  }
  if (!(fps > 0.0)) {
    throw BadInput("--fps must be > 0");
  }

  std::unique_ptr<airpath::vision::FrameSource> source;
  std::unique_ptr<airpath::vision::V4l2Camera> camera;
  std::optional<StopSignal> signals;
  try {
    if (!video.empty()) {
      source = std::make_unique<airpath::vision::VideoFileSource>(video);
    } else if (!images.empty()) {
      source = std::make_unique<airpath::vision::ImageFolderSource>(images, fps);
    } else {
      signals.emplace();  // before the grab thread, so it inherits the blocked signals
      airpath::vision::V4l2Settings s;
      s.device = device;
      const auto t0 = std::chrono::steady_clock::now();
      camera = std::make_unique<airpath::vision::V4l2Camera>(s, [t0] {
        return std::chrono::duration_cast<std::chrono::nanoseconds>(
                 std::chrono::steady_clock::now() - t0).count();
      });
    }
  } catch (const std::runtime_error& e) {
    throw BadInput(e.what());
  }

  std::ofstream file;
  if (!out_file.empty()) {
    file.open(out_file);
    if (!file) {
      throw BadInput("cannot write '" + out_file + "' (check the folder exists and is writable)");
    }
  }
  if (!debug_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(debug_dir, ec);
    if (ec) {
      throw BadInput("cannot create --debug-dir '" + debug_dir + "': " + ec.message());
    }
  }
  std::ostream& out = out_file.empty() ? std::cout : file;
  Detector detector(BlobDetector(config), out, debug_dir);
  uint64_t skipped = 0;
  const auto more = [&] { return max_frames == 0 || detector.frames() < max_frames; };

  if (source) {
    Frame f;
    for (bool go = true; go && more();) {
      switch (source->read(f)) {
        case airpath::vision::ReadStatus::kFrame:
          detector.process(f);
          break;
        case airpath::vision::ReadStatus::kSkipped:
          ++skipped;
          std::cerr << "airpath detect: warning: " << source->last_error() << "; skipped\n";
          break;
        case airpath::vision::ReadStatus::kEnd:
          if (!source->last_error().empty()) {
            std::cerr << "airpath detect: warning: " << source->last_error() << "\n";
          }
          go = false;
          break;
      }
    }
  } else {
    bool ready = false;
    camera->start([&] {
      {
        std::lock_guard<std::mutex> lock(signals->mutex);
        ready = true;
      }
      signals->cv.notify_all();
    });
    std::cerr << "airpath detect: reading " << camera->describe() << "; Ctrl-C ends\n";
    while (more()) {
      {
        std::unique_lock<std::mutex> lock(signals->mutex);
        signals->cv.wait(lock, [&] { return ready || signals->stop; });
        if (signals->stop) {
          break;
        }
        ready = false;
      }
      Frame f;
      if (camera->take_newest(f)) {
        detector.process(f);
      }
      if (const std::string err = camera->error(); !err.empty()) {
        camera->stop();
        std::cerr << "airpath detect: " << err << "\n";
        return kExitFailure;
      }
    }
    camera->stop();
  }
  out.flush();
  std::cerr << "airpath detect: " << detector.frames() << " frame(s), " << detector.found()
            << " with a blob, " << skipped << " unreadable skipped"
            << (out_file.empty() ? "" : "; rows in " + out_file) << "\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  // Our own messages say what failed; OpenCV's backend chatter would bury them.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  try {
    return run(argc, argv);
  } catch (const BadInput& e) {
    std::cerr << "airpath detect: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "airpath detect: failed: " << e.what() << "\n";
    return kExitFailure;
  }
}
