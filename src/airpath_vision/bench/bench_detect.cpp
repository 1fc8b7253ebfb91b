// Copyright 2026 airpath developers. Apache-2.0.
//
// bench_detect: the naive OpenCV pipeline against BlobDetector on the same 640x480 frames, in
// one process on one core, side by side: ms/frame, speed-up and the targets
// (video sequence: >= 8x and <= 0.1 ms/frame; isolated frames: >= 2x). Exit status 0 when
// both pipelines agree on every centroid within 0.25 px (timings are reported, not asserted).

#include <sched.h>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "airpath_vision/blob_detector_core.hpp"
#include "airpath_vision/synthetic_scene.hpp"

namespace {

using airpath::vision::BlobDetector;
using airpath::vision::BlobDetectorConfig;
using airpath::vision::Detection;
using airpath::vision::NaiveBlobDetector;
using Clock = std::chrono::steady_clock;

constexpr double kAgreementPx = 0.25;
constexpr double kSequenceSpeedup = 8.0;
constexpr double kSequenceMs = 0.1;
constexpr double kIsolatedSpeedup = 2.0;

struct Options {
  int frames = 120;
  int rounds = 7;
};

struct Case {
  std::string background;
  std::vector<cv::Mat> frames;
  std::vector<cv::Point2d> truth;
  std::vector<double> naive_ms, sequence_ms, isolated_ms;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

template <class F>
double ms_per_frame(const std::vector<cv::Mat>& frames, F&& detect) {
  const auto t0 = Clock::now();
  for (const auto& f : frames) {
    detect(f);
  }
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count() /
         static_cast<double>(frames.size());
}

Case make_case(const std::string& background, bool noisy, int frames) {
  airpath::vision::SyntheticSceneConfig c;
  c.size = {640, 480};
  c.pause_s = 0.0;  // the ball is always in view: a sequence to track
  c.ball_radius_px = 12.0;
  c.seed = 7;
  c.noise_sigma = noisy ? 4.0 : 0.0;
  c.lighting_drift = noisy ? 0.1 : 0.0;
  c.clutter = noisy ? 60 : 0;
  c.distractor = noisy;
  const auto path =
    airpath::vision::GesturePath::figure(airpath::vision::Figure::kFigureEight, c.size, 4.0);
  const airpath::vision::SyntheticScene scene(c, path);
  Case out;
  out.background = background;
  for (int i = 0; i < frames; ++i) {
    auto f = scene.render(static_cast<uint64_t>(i));
    out.frames.push_back(f.bgr);
    out.truth.push_back(f.centre_px);
  }
  return out;
}

const char* verdict(bool ok) { return ok ? "PASS" : "FAIL"; }

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--smoke") {
      opt.frames = 30;
      opt.rounds = 3;
    } else if (a == "--frames" && i + 1 < argc) {
      opt.frames = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--rounds" && i + 1 < argc) {
      opt.rounds = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: bench_detect [--frames N] [--rounds R] [--smoke]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  // One core, no OpenCV worker threads: both pipelines get the same single CPU.
  const int cpu = sched_getcpu();
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const bool pinned = sched_setaffinity(0, sizeof set, &set) == 0;
  cv::setNumThreads(0);

  BlobDetectorConfig config;  // bright green, min area 50 px, 5x5 opening
  const auto tb = Clock::now();
  BlobDetector ours(config);
  const double table_ms = std::chrono::duration<double, std::milli>(Clock::now() - tb).count();
  NaiveBlobDetector naive(config);

  std::vector<Case> cases;
  cases.push_back(make_case("clean", false, opt.frames));
  cases.push_back(make_case("noisy", true, opt.frames));

  // Agreement and accuracy, from untimed passes.
  size_t compared = 0, mismatches = 0, both = 0;
  double max_diff = 0.0, max_err = 0.0, sum_err = 0.0;
  for (const Case& c : cases) {
    for (const bool isolated : {false, true}) {
      ours.reset();
      for (size_t i = 0; i < c.frames.size(); ++i) {
        if (isolated) {
          ours.reset();
        }
        const Detection a = naive.detect(c.frames[i]);
        const Detection b = ours.detect(c.frames[i]);
        ++compared;
        if (a.found != b.found) {
          ++mismatches;
          continue;
        }
        if (a.found) {
          const double d = std::hypot(a.x_px - b.x_px, a.y_px - b.y_px);
          max_diff = std::max(max_diff, d);
          mismatches += d > kAgreementPx;
          ++both;
          const double e = std::hypot(b.x_px - c.truth[i].x, b.y_px - c.truth[i].y);
          max_err = std::max(max_err, e);
          sum_err += e;
        }
      }
    }
  }

  for (int r = 0; r < opt.rounds; ++r) {
    for (Case& c : cases) {
      // Alternate the order so slow drifts of the machine hit both pipelines alike.
      auto run_naive = [&] {
        c.naive_ms.push_back(ms_per_frame(c.frames, [&](const cv::Mat& f) { (void)naive.detect(f); }));
      };
      auto run_ours = [&] {
        ours.reset();
        c.sequence_ms.push_back(ms_per_frame(c.frames, [&](const cv::Mat& f) { (void)ours.detect(f); }));
        c.isolated_ms.push_back(ms_per_frame(c.frames, [&](const cv::Mat& f) {
          ours.reset();
          (void)ours.detect(f);
        }));
      };
      if (r % 2 == 0) {
        run_naive();
        run_ours();
      } else {
        run_ours();
        run_naive();
      }
    }
  }

  std::printf("bench_detect: naive OpenCV pipeline vs BlobDetector, %dx%d frames, %s cpu %d, "
              "OpenCV %s single-threaded\n",
              640, 480, pinned ? "pinned to" : "NOT pinned, started on", cpu, CV_VERSION);
  std::printf("%d frames per pass (a green ball drawing a figure eight), %d rounds, median "
              "ms/frame; colour table built once in %.1f ms\n\n",
              opt.frames, opt.rounds, table_ms);
  std::printf("%-16s %-10s %14s %14s %9s  %-22s %s\n", "case", "background", "naive ms/frame",
              "ours ms/frame", "speed-up", "target", "result");
  bool all_targets = true;
  for (const bool isolated : {false, true}) {
    for (const Case& c : cases) {
      const double n = median(c.naive_ms);
      const double o = median(isolated ? c.isolated_ms : c.sequence_ms);
      const double speedup = n / o;
      const bool ok = isolated ? speedup >= kIsolatedSpeedup
                               : speedup >= kSequenceSpeedup && o <= kSequenceMs;
      all_targets = all_targets && ok;
      char target[32];
      if (isolated) {
        std::snprintf(target, sizeof target, ">= %.0fx", kIsolatedSpeedup);
      } else {
        std::snprintf(target, sizeof target, ">= %.0fx and <= %.1f ms", kSequenceSpeedup, kSequenceMs);
      }
      std::printf("%-16s %-10s %14.4f %14.4f %8.1fx  %-22s %s\n",
                  isolated ? "isolated frames" : "video sequence", c.background.c_str(), n, o,
                  speedup, target, verdict(ok));
    }
  }
  const bool agree = mismatches == 0;
  std::printf("\ncentroid agreement (naive vs ours, sequence and isolated): %zu frames, max "
              "difference %.3f px, %zu beyond %.2f px or found/none mismatches  %s\n",
              compared, max_diff, mismatches, kAgreementPx, verdict(agree));
  std::printf("ours against the true centre: mean %.3f px, max %.3f px\n",
              both > 0 ? sum_err / static_cast<double>(both) : 0.0, max_err);
  std::printf("timing targets: %s (reported, not asserted)\n", all_targets ? "all PASS" : "some FAIL");
  return agree ? 0 : 1;
}
