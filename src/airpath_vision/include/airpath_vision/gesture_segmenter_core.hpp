// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_VISION__GESTURE_SEGMENTER_CORE_HPP_
#define AIRPATH_VISION__GESTURE_SEGMENTER_CORE_HPP_

#include <cstdint>
#include <string>
#include <vector>

namespace airpath::vision {

/// Settings of the gesture segmenter.
struct GestureSegmenterConfig {
  uint32_t start_frames = 3;       ///< consecutive frames with the object that start a stroke
  double end_timeout_s = 0.5;      ///< a stroke ends when the object is missing this long, s
  double jitter_px = 1.0;          ///< points closer than this to the last kept point are dropped
  double max_speed_px_s = 4000.0;  ///< faster jumps from the last kept point are outliers, px/s
  double outlier_slack_px = 8.0;   ///< distance always allowed on top of the speed limit, px
  uint32_t min_points = 10;        ///< shorter strokes are reported, not published
  uint32_t max_points = 10000;     ///< a stroke ends when it has this many points
  double min_confidence = 0.0;     ///< observations below this count as "not seen"
  bool auto_start = true;          ///< start strokes by visibility (false: only by command)

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// One detector observation, as the segmenter needs it.
struct Observation {
  int64_t stamp_ns = 0;  ///< capture time of the frame
  bool found = false;
  double x_px = 0.0;
  double y_px = 0.0;
  double confidence = 1.0;
};

/// One point of a stroke.
struct StrokePoint {
  int64_t stamp_ns = 0;
  double x_px = 0.0;
  double y_px = 0.0;
};

/// Manual trigger.
enum class StrokeCommand { kStart, kStop, kCancel };

/// What happened to a stroke.
struct StrokeEvent {
  enum class Kind {
    kStarted,   ///< a stroke began (by visibility or command)
    kFinished,  ///< a stroke ended with enough points: publish 'points'
    kTooShort,  ///< a stroke ended with fewer than min_points: report, do not publish
    kCancelled, ///< a stroke was discarded by command
  };
  enum class End { kNone, kLost, kStopCommand, kStartCommand, kMaxPoints };

  Kind kind = Kind::kStarted;
  End end = End::kNone;
  uint32_t stroke_id = 0;
  bool manual = false;               ///< started by command
  int64_t stamp_ns = 0;              ///< when it started or ended
  std::vector<StrokePoint> points;   ///< kFinished and kTooShort: the stroke's points
  uint64_t outliers = 0;             ///< points dropped as jumps
  uint64_t jitter = 0;               ///< points dropped as jitter
};

/// "lost", "stop command", ...
std::string to_string(StrokeEvent::End end);

/// Turns a stream of observations into strokes.
///
/// - Idle: a stroke starts when the object is seen in 'start_frames' consecutive frames, each
///   within the speed limit of the one before (those frames are its first points). After a
///   stop or cancel command, visibility starts a stroke only once the object has been missing.
/// - Recording: an observation is kept if it is within max_speed_px_s * dt + outlier_slack_px
///   of the last kept point (else an outlier, counted, not "seen") and at least jitter_px away
///   from it (else dropped as jitter, but "seen"). The stroke ends when nothing was seen for
///   end_timeout_s (checked on every observation and on on_time()), on a stop command, or at
///   max_points.
/// - Commands: start ends a running stroke and records a manual one that only a stop ends
///   (visibility timeouts do not); stop ends any stroke; cancel discards it.
/// Times come from the observations' stamps and on_time()'s argument, one clock.
class GestureSegmenter {
 public:
  /// Throws std::invalid_argument for a bad config.
  explicit GestureSegmenter(const GestureSegmenterConfig& config);

  std::vector<StrokeEvent> on_observation(const Observation& obs);
  /// Ends a visibility stroke whose object has been missing for end_timeout_s at 'now_ns'.
  std::vector<StrokeEvent> on_time(int64_t now_ns);
  std::vector<StrokeEvent> on_command(StrokeCommand command, int64_t now_ns);

  bool recording() const noexcept { return recording_; }
  /// Points of the stroke being recorded.
  size_t points() const noexcept { return points_.size(); }
  const GestureSegmenterConfig& config() const noexcept { return config_; }

 private:
  void begin(int64_t stamp_ns, bool manual, std::vector<StrokeEvent>& events);
  void finish(int64_t stamp_ns, StrokeEvent::End end, std::vector<StrokeEvent>& events);
  bool within_speed(const StrokePoint& from, const Observation& to) const;
  void record(const Observation& obs, std::vector<StrokeEvent>& events);

  GestureSegmenterConfig config_;
  bool recording_ = false;
  bool manual_ = false;
  bool armed_ = true;  // visibility may start a stroke
  uint32_t next_id_ = 1;
  uint32_t stroke_id_ = 0;
  std::vector<StrokePoint> points_;
  std::vector<StrokePoint> candidate_;  // consecutive sightings while idle
  int64_t last_seen_ns_ = 0;
  uint64_t outliers_ = 0;
  uint64_t jitter_ = 0;
};

}  // namespace airpath::vision

#endif  // AIRPATH_VISION__GESTURE_SEGMENTER_CORE_HPP_
