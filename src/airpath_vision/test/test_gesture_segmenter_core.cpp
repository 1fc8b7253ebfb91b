// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "airpath_vision/gesture_segmenter_core.hpp"

namespace {

using airpath::vision::GestureSegmenter;
using airpath::vision::GestureSegmenterConfig;
using airpath::vision::Observation;
using airpath::vision::StrokeCommand;
using airpath::vision::StrokeEvent;
using Kind = StrokeEvent::Kind;
using End = StrokeEvent::End;

constexpr int64_t kFrameNs = 33'333'333;  // 30 fps

GestureSegmenterConfig config() {
  GestureSegmenterConfig c;
  c.start_frames = 3;
  c.end_timeout_s = 0.5;
  c.jitter_px = 1.0;
  c.min_points = 5;
  return c;
}

Observation seen(int frame, double x, double y) {
  return Observation{frame * kFrameNs, true, x, y, 1.0};
}
Observation missing(int frame) { return Observation{frame * kFrameNs, false, 0.0, 0.0, 0.0}; }

/// Feeds 'obs' and collects every event.
struct Feed {
  GestureSegmenter seg;
  std::vector<StrokeEvent> events;
  explicit Feed(const GestureSegmenterConfig& c) : seg(c) {}
  void operator()(const Observation& o) {
    for (auto& e : seg.on_observation(o)) {
      events.push_back(std::move(e));
    }
  }
  void command(StrokeCommand c, int frame) {
    for (auto& e : seg.on_command(c, frame * kFrameNs)) {
      events.push_back(std::move(e));
    }
  }
  void time(int frame) {
    for (auto& e : seg.on_time(frame * kFrameNs)) {
      events.push_back(std::move(e));
    }
  }
};

// Tests start by visibility (3 frames in a row, which become the first points) and end after
// 0.5 s missing: 16 frames at 30 fps (15 frames are 0.49999999 s).
TEST(GestureSegmenter, starts_after_n_frames_seen_and_ends_after_the_timeout) {
  Feed feed(config());
  feed(seen(0, 10, 10));
  feed(missing(1));  // breaks the run
  feed(seen(2, 12, 10));
  feed(seen(3, 14, 10));
  EXPECT_FALSE(feed.seg.recording());
  feed(seen(4, 16, 10));
  ASSERT_TRUE(feed.seg.recording());
  ASSERT_EQ(feed.events.size(), 1u);
  EXPECT_EQ(feed.events[0].kind, Kind::kStarted);
  EXPECT_EQ(feed.events[0].stamp_ns, 2 * kFrameNs);
  for (int f = 5; f < 20; ++f) {
    feed(seen(f, 16 + 2 * (f - 4), 10));
  }
  // Last sighting at frame 19; at frame 34 it has been missing for 15 frames, 0.49999999 s.
  for (int f = 20; f <= 34; ++f) {
    feed(missing(f));
  }
  EXPECT_TRUE(feed.seg.recording());
  feed(missing(35));  // 16 frames = 0.533 s
  ASSERT_EQ(feed.events.size(), 2u);
  const StrokeEvent& e = feed.events[1];
  EXPECT_EQ(e.kind, Kind::kFinished);
  EXPECT_EQ(e.end, End::kLost);
  EXPECT_EQ(e.points.size(), 18u);  // frames 2..19
  EXPECT_EQ(e.points.front().stamp_ns, 2 * kFrameNs);
  EXPECT_EQ(e.stamp_ns, 19 * kFrameNs);
}

// Tests that the timer ends a stroke when observations stop arriving altogether.
TEST(GestureSegmenter, ends_by_time_when_observations_stop) {
  Feed feed(config());
  for (int f = 0; f < 10; ++f) {
    feed(seen(f, 10.0 * f, 0));
  }
  feed.time(20);
  EXPECT_TRUE(feed.seg.recording());  // 11 frames after the last sighting: 0.37 s
  feed.time(25);  // 16 frames: 0.533 s
  ASSERT_FALSE(feed.seg.recording());
  EXPECT_EQ(feed.events.back().kind, Kind::kFinished);
  EXPECT_EQ(feed.events.back().points.size(), 10u);
}

// Tests manual strokes: start records even before the object is seen, timeouts do not end
// them, stop does; after a stop the object must vanish once before visibility starts again.
TEST(GestureSegmenter, start_and_stop_commands_bound_a_manual_stroke) {
  Feed feed(config());
  feed.command(StrokeCommand::kStart, 0);
  ASSERT_TRUE(feed.seg.recording());
  EXPECT_TRUE(feed.events[0].manual);
  for (int f = 1; f <= 6; ++f) {
    feed(seen(f, 5.0 * f, 0));
  }
  for (int f = 7; f < 60; ++f) {
    feed(missing(f));  // 1.8 s missing: a manual stroke waits for stop
  }
  feed.time(60);
  EXPECT_TRUE(feed.seg.recording());
  feed.command(StrokeCommand::kStop, 61);
  ASSERT_EQ(feed.events.size(), 2u);
  EXPECT_EQ(feed.events[1].kind, Kind::kFinished);
  EXPECT_EQ(feed.events[1].end, End::kStopCommand);
  EXPECT_EQ(feed.events[1].points.size(), 6u);
  // Still in view after stop: no new stroke until it has been missing.
  for (int f = 62; f < 70; ++f) {
    feed(seen(f, 100, 100));
  }
  EXPECT_FALSE(feed.seg.recording());
  feed(missing(70));
  for (int f = 71; f < 74; ++f) {
    feed(seen(f, 100, 100 + f));
  }
  EXPECT_TRUE(feed.seg.recording());
}

// Tests that stop ends a visibility stroke at once and cancel discards one.
TEST(GestureSegmenter, stop_ends_and_cancel_discards_a_stroke) {
  Feed feed(config());
  for (int f = 0; f < 8; ++f) {
    feed(seen(f, 3.0 * f, 0));
  }
  feed.command(StrokeCommand::kStop, 8);
  EXPECT_EQ(feed.events.back().kind, Kind::kFinished);
  EXPECT_EQ(feed.events.back().end, End::kStopCommand);
  feed(missing(9));
  for (int f = 10; f < 18; ++f) {
    feed(seen(f, 3.0 * f, 0));
  }
  ASSERT_TRUE(feed.seg.recording());
  feed.command(StrokeCommand::kCancel, 18);
  EXPECT_FALSE(feed.seg.recording());
  EXPECT_EQ(feed.events.back().kind, Kind::kCancelled);
  EXPECT_TRUE(feed.events.back().points.empty());
}

// Tests outlier rejection: a single jump of 300 px in one frame (9000 px/s > 4000 px/s) is
// dropped and counted, and the stroke goes on from the last good point; jitter below 1 px is
// dropped too.
TEST(GestureSegmenter, drops_outlier_jumps_and_jitter) {
  Feed feed(config());
  for (int f = 0; f < 5; ++f) {
    feed(seen(f, 100.0 + 4.0 * f, 100));
  }
  feed(seen(5, 420, 100));        // outlier
  feed(seen(6, 124, 100));        // back on track: 8 px in 2 frames
  feed(seen(7, 124.4, 100.3));    // 0.5 px: jitter
  feed(seen(8, 128, 100));
  for (int f = 9; f < 30; ++f) {
    feed(missing(f));
  }
  ASSERT_EQ(feed.events.size(), 2u);
  const StrokeEvent& e = feed.events[1];
  EXPECT_EQ(e.outliers, 1u);
  EXPECT_EQ(e.jitter, 1u);
  ASSERT_EQ(e.points.size(), 7u);
  for (const auto& p : e.points) {
    EXPECT_LT(p.x_px, 130.0);
  }
}

// Tests that a flicker of the outlier does not keep a stroke alive: outliers are not "seen".
TEST(GestureSegmenter, outliers_do_not_refresh_the_timeout) {
  Feed feed(config());
  for (int f = 0; f < 6; ++f) {
    feed(seen(f, 10.0 * f, 0));
  }
  for (int f = 6; f < 30; ++f) {
    feed(seen(f, 2000, 2000));  // far away every frame
  }
  ASSERT_GE(feed.events.size(), 3u);
  EXPECT_EQ(feed.events[1].kind, Kind::kFinished);
  EXPECT_EQ(feed.events[1].end, End::kLost);
  EXPECT_EQ(feed.events[1].points.size(), 6u);
  EXPECT_EQ(feed.events[1].outliers, 15u);  // frames 6..20; at frame 21 the timeout is due
  EXPECT_EQ(feed.events[2].kind, Kind::kStarted);  // the far object is a new stroke
}

// Tests that a stroke with fewer than min_points points is reported as too short.
TEST(GestureSegmenter, reports_a_too_short_stroke) {
  Feed feed(config());
  for (int f = 0; f < 4; ++f) {
    feed(seen(f, 5.0 * f, 0));
  }
  for (int f = 4; f < 25; ++f) {
    feed(missing(f));
  }
  ASSERT_EQ(feed.events.size(), 2u);
  EXPECT_EQ(feed.events[1].kind, Kind::kTooShort);
  EXPECT_EQ(feed.events[1].points.size(), 4u);
}

// Tests max_points and that low-confidence observations count as missing.
TEST(GestureSegmenter, ends_at_max_points_and_ignores_low_confidence) {
  GestureSegmenterConfig c = config();
  c.max_points = 8;
  c.min_confidence = 0.5;
  Feed feed(c);
  for (int f = 0; f < 3; ++f) {
    feed(Observation{f * kFrameNs, true, 5.0 * f, 0.0, 0.2});
  }
  EXPECT_FALSE(feed.seg.recording());
  for (int f = 3; f < 12; ++f) {
    feed(seen(f, 5.0 * f, 0));
  }
  ASSERT_GE(feed.events.size(), 2u);
  EXPECT_EQ(feed.events[1].end, End::kMaxPoints);
  EXPECT_EQ(feed.events[1].points.size(), 8u);
}

TEST(GestureSegmenter, rejects_a_bad_config) {
  GestureSegmenterConfig c;
  c.end_timeout_s = 0.0;
  EXPECT_THROW(GestureSegmenter{c}, std::invalid_argument);
  c = GestureSegmenterConfig{};
  c.max_points = 3;
  c.min_points = 5;
  EXPECT_THROW(GestureSegmenter{c}, std::invalid_argument);
}

}  // namespace
