// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_vision/gesture_segmenter_core.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace airpath::vision {

void GestureSegmenterConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (start_frames < 1) {
    fail("start_frames must be >= 1");
  }
  if (!(end_timeout_s > 0.0)) {
    fail("end_timeout_s must be > 0");
  }
  if (jitter_px < 0.0 || outlier_slack_px < 0.0) {
    fail("jitter_px and outlier_slack_px must be >= 0");
  }
  if (!(max_speed_px_s > 0.0)) {
    fail("max_speed_px_s must be > 0");
  }
  if (min_points < 1 || max_points < min_points) {
    fail("min_points must be >= 1 and max_points >= min_points");
  }
  if (min_confidence < 0.0 || min_confidence > 1.0) {
    fail("min_confidence must be in [0, 1]");
  }
}

std::string to_string(StrokeEvent::End end) {
  switch (end) {
    case StrokeEvent::End::kNone:
      return "not ended";
    case StrokeEvent::End::kLost:
      return "object lost";
    case StrokeEvent::End::kStopCommand:
      return "stop command";
    case StrokeEvent::End::kStartCommand:
      return "new start command";
    case StrokeEvent::End::kMaxPoints:
      return "max_points reached";
  }
  return "unknown";
}

GestureSegmenter::GestureSegmenter(const GestureSegmenterConfig& config) : config_(config) {
  config_.validate();
}

bool GestureSegmenter::within_speed(const StrokePoint& from, const Observation& to) const {
  const double dt_s = std::max<int64_t>(0, to.stamp_ns - from.stamp_ns) * 1e-9;
  const double d = std::hypot(to.x_px - from.x_px, to.y_px - from.y_px);
  return d <= config_.max_speed_px_s * dt_s + config_.outlier_slack_px;
}

void GestureSegmenter::begin(int64_t stamp_ns, bool manual, std::vector<StrokeEvent>& events) {
  recording_ = true;
  manual_ = manual;
  stroke_id_ = next_id_++;
  points_.clear();
  outliers_ = 0;
  jitter_ = 0;
  last_seen_ns_ = stamp_ns;
  StrokeEvent e;
  e.kind = StrokeEvent::Kind::kStarted;
  e.stroke_id = stroke_id_;
  e.manual = manual;
  e.stamp_ns = stamp_ns;
  events.push_back(std::move(e));
}

void GestureSegmenter::finish(int64_t stamp_ns, StrokeEvent::End end,
                              std::vector<StrokeEvent>& events) {
  StrokeEvent e;
  e.kind = points_.size() >= config_.min_points ? StrokeEvent::Kind::kFinished
                                                : StrokeEvent::Kind::kTooShort;
  e.end = end;
  e.stroke_id = stroke_id_;
  e.manual = manual_;
  e.stamp_ns = stamp_ns;
  e.points = std::move(points_);
  e.outliers = outliers_;
  e.jitter = jitter_;
  events.push_back(std::move(e));
  points_.clear();
  recording_ = false;
  manual_ = false;
  candidate_.clear();
}

void GestureSegmenter::record(const Observation& obs, std::vector<StrokeEvent>& events) {
  const StrokePoint p{obs.stamp_ns, obs.x_px, obs.y_px};
  if (!points_.empty()) {
    if (!within_speed(points_.back(), obs)) {
      ++outliers_;
      return;
    }
    last_seen_ns_ = obs.stamp_ns;
    if (std::hypot(p.x_px - points_.back().x_px, p.y_px - points_.back().y_px) < config_.jitter_px) {
      ++jitter_;
      return;
    }
  }
  last_seen_ns_ = obs.stamp_ns;
  points_.push_back(p);
  if (points_.size() >= config_.max_points) {
    finish(obs.stamp_ns, StrokeEvent::End::kMaxPoints, events);
  }
}

std::vector<StrokeEvent> GestureSegmenter::on_observation(const Observation& obs) {
  std::vector<StrokeEvent> events;
  // A timeout that fell due before this observation ends the stroke first.
  if (recording_ && !manual_ && obs.stamp_ns - last_seen_ns_ >= config_.end_timeout_s * 1e9) {
    finish(last_seen_ns_, StrokeEvent::End::kLost, events);
  }
  const bool seen = obs.found && obs.confidence >= config_.min_confidence;
  if (recording_) {
    if (seen) {
      record(obs, events);
    }
    return events;
  }
  if (!seen) {
    candidate_.clear();
    armed_ = true;
    return events;
  }
  if (!armed_ || !config_.auto_start) {
    return events;
  }
  if (!candidate_.empty() && !within_speed(candidate_.back(), obs)) {
    candidate_.clear();
  }
  candidate_.push_back({obs.stamp_ns, obs.x_px, obs.y_px});
  if (candidate_.size() >= config_.start_frames) {
    const std::vector<StrokePoint> first = std::move(candidate_);
    candidate_.clear();
    begin(first.front().stamp_ns, false, events);
    for (const auto& p : first) {
      if (!recording_) {
        break;  // max_points below start_frames
      }
      record(Observation{p.stamp_ns, true, p.x_px, p.y_px, 1.0}, events);
    }
  }
  return events;
}

std::vector<StrokeEvent> GestureSegmenter::on_time(int64_t now_ns) {
  std::vector<StrokeEvent> events;
  if (recording_ && !manual_ && now_ns - last_seen_ns_ >= config_.end_timeout_s * 1e9) {
    finish(last_seen_ns_, StrokeEvent::End::kLost, events);
  }
  return events;
}

std::vector<StrokeEvent> GestureSegmenter::on_command(StrokeCommand command, int64_t now_ns) {
  std::vector<StrokeEvent> events;
  switch (command) {
    case StrokeCommand::kStart:
      if (recording_) {
        finish(now_ns, StrokeEvent::End::kStartCommand, events);
      }
      candidate_.clear();
      begin(now_ns, true, events);
      break;
    case StrokeCommand::kStop:
      if (recording_) {
        finish(now_ns, StrokeEvent::End::kStopCommand, events);
      }
      candidate_.clear();
      armed_ = false;
      break;
    case StrokeCommand::kCancel:
      if (recording_) {
        StrokeEvent e;
        e.kind = StrokeEvent::Kind::kCancelled;
        e.stroke_id = stroke_id_;
        e.manual = manual_;
        e.stamp_ns = now_ns;
        e.outliers = outliers_;
        e.jitter = jitter_;
        events.push_back(std::move(e));
        points_.clear();
        recording_ = false;
        manual_ = false;
      }
      candidate_.clear();
      armed_ = false;
      break;
  }
  return events;
}

}  // namespace airpath::vision
