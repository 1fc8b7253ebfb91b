// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_control/follower_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace airpath::control {

const char* to_string(FollowerState s) noexcept {
  switch (s) {
    case FollowerState::kIdle: return "IDLE";
    case FollowerState::kFollowing: return "FOLLOWING";
    case FollowerState::kFinished: return "FINISHED";
    case FollowerState::kStopped: return "STOPPED";
  }
  return "?";
}

void FollowerSettings::validate() const {
  (void)make_controller(controller, params, limits);  // throws for an unknown name
  const auto positive = [](double x, const char* name) {
    if (!std::isfinite(x) || x <= 0.0) {
      throw std::invalid_argument(std::string(name) + " must be a positive number");
    }
  };
  const auto non_negative = [](double x, const char* name) {
    if (!std::isfinite(x) || x < 0.0) {
      throw std::invalid_argument(std::string(name) + " must be zero or positive");
    }
  };
  positive(rate_hz, "rate_hz");
  non_negative(actuator.latency_s, "latency_s");
  non_negative(actuator.lag_s, "wheel_lag_s");
  positive(actuator.step_s, "prediction step");
  positive(pose_timeout_s, "pose_timeout_s");
  positive(pose_lost_s, "pose_lost_s");
  positive(goal_tolerance_m, "goal_tolerance_m");
  positive(goal_timeout_s, "goal_timeout_s");
  non_negative(align_heading_rad, "align_heading_rad");
  if (rate_hz > 1000.0) {
    throw std::invalid_argument("rate_hz must be at most 1000 Hz");
  }
  if (align_heading_rad > std::numbers::pi) {
    throw std::invalid_argument("align_heading_rad must be at most pi (0: never turn first)");
  }
  // The predictor keeps about 1 s of commands (FollowerCore's constructor).
  if (actuator.latency_s + actuator.lag_s > 0.8) {
    throw std::invalid_argument("latency_s + wheel_lag_s must be at most 0.8 s");
  }
  positive(align_w_max_rad_s, "align_w_max_rad_s");
  positive(corner_w_max_rad_s, "corner_w_max_rad_s");
  non_negative(dead_reckoning_max_s, "dead_reckoning_max_s");
  non_negative(pose_jump_m, "pose_jump_m");
  non_negative(pose_jump_rad, "pose_jump_rad");
  non_negative(stall_timeout_s, "stall_timeout_s");
  if (adapt_latency) {
    adapt.validate();
    if (actuator.latency_s < adapt.min_latency_s || actuator.latency_s > adapt.max_latency_s) {
      throw std::invalid_argument(
        "latency_s must be within [latency_min_s, latency_max_s] with adapt_latency (the "
        "estimate starts from it)");
    }
    if (adapt.max_latency_s + actuator.lag_s > 0.8) {
      throw std::invalid_argument("latency_max_s + wheel_lag_s must be at most 0.8 s");
    }
  }
  limits.validate();
  params.validate();
  follow.validate();
}

namespace {
// Commands the predictor keeps, s: the latency horizon, and a pose gap up to 'pose lost'
// (pose_timeout_s + pose_lost_s, 1.2 s by default) for the pose-jump check.
constexpr double kHistory_s = 2.0;
// Pose gaps up to this long are checked against the predicted motion (within the history).
constexpr double kPredictedGap_s = 1.5;
// Slack of that check per metre of predicted travel: a held, blocked or slipping robot covers
// less than commanded without being anywhere unexplained.
constexpr double kJumpSlackPerMetre = 0.5;
}  // namespace

FollowerCore::FollowerCore(FollowerSettings settings)
: settings_((settings.validate(), std::move(settings))),
  limiter_(settings_.limits),
  predictor_(settings_.actuator,
             settings_.adapt_latency
               ? std::max(kHistory_s, settings_.adapt.history_needed_s(settings_.actuator.lag_s))
               : kHistory_s) {
  if (settings_.adapt_latency) {
    estimator_.emplace(settings_.actuator, settings_.adapt);
  }
}

std::string FollowerCore::controller_name() const {
  return settings_.follow_mode ? "follow" : settings_.controller;
}

Settings FollowerCore::settings() const {
  const FollowerSettings& s = settings_;
  Settings out{{"controller", controller_name()},
               {"rate_hz", number_text(s.rate_hz)},
               {"predict", s.predict ? "true" : "false"},
               {"latency_s", number_text(s.actuator.latency_s)},
               {"wheel_lag_s", number_text(s.actuator.lag_s)},
               {"adapt_latency", s.adapt_latency ? "true" : "false"},
               {"pose_timeout_s", number_text(s.pose_timeout_s)},
               {"goal_tolerance_m", number_text(s.goal_tolerance_m)},
               {"align_heading_rad", number_text(s.align_heading_rad)},
               {"corner_w_max_rad_s", number_text(s.corner_w_max_rad_s)},
               {"dead_reckoning_max_s", number_text(s.dead_reckoning_max_s)},
               {"pose_jump_m", number_text(s.pose_jump_m)},
               {"pose_jump_rad", number_text(s.pose_jump_rad)},
               {"v_max_m_s", number_text(s.limits.v_max_m_s)},
               {"w_max_rad_s", number_text(s.limits.w_max_rad_s)},
               {"a_accel_m_s2", number_text(s.limits.accel.linear_accel_m_s2)},
               {"a_decel_m_s2", number_text(s.limits.accel.linear_decel_m_s2)},
               {"alpha_accel_rad_s2", number_text(s.limits.accel.angular_accel_rad_s2)},
               {"alpha_decel_rad_s2", number_text(s.limits.accel.angular_decel_rad_s2)}};
  const Settings law = s.follow_mode
    ? s.follow.settings() : make_controller(s.controller, s.params, s.limits)->settings();
  out.insert(out.end(), law.begin(), law.end());
  return out;
}

void FollowerCore::set_state(FollowerState s, std::string reason) {
  if (s != state_ || reason != reason_) {
    state_ = s;
    reason_ = std::move(reason);
    ++changes_;
  }
}

void FollowerCore::set_trajectory(std::vector<TrajectorySample> samples,
                                  uint32_t trajectory_id, std::optional<uint32_t> stroke_id,
                                  std::vector<planning::TrajectoryCorner> corners) {
  if (settings_.follow_mode) {
    return;  // follow mode drives after the target only
  }
  // Throws before anything changes.
  std::vector<PathSegment> segments = split_at_corners(std::move(samples), corners);
  auto controller = make_controller(settings_.controller, settings_.params, settings_.limits);
  // Starting a law re-times or checks the trajectory; a trajectory it refuses must be refused
  // here, not throw later from the tick. The real start comes after the turn in place.
  for (const PathSegment& piece : segments) {
    make_controller(settings_.controller, settings_.params, settings_.limits)->start(piece.ref);
  }
  segments_ = std::move(segments);
  segment_ = 0;
  controller_ = std::move(controller);
  trajectory_id_ = trajectory_id;
  stroke_id_ = stroke_id;
  braking_ = false;
  stall_s_ = 0.0;
  stall_progress_m_ = 0.0;
  stall_at_m_ = 0.0;
  started_ = false;
  aligning_ = false;
  stopping_ = false;
  finish_reason_.clear();
  at_end_s_ = 0.0;
  progress_m_ = 0.0;
  stale_since_ns_ = -1;
  if (safety_) {
    return;  // stays STOPPED while the bumper, cliff or wheel-drop input is set
  }
  ++changes_;  // a new trajectory is a change even if the state stays FOLLOWING
  set_state(FollowerState::kFollowing, "");
}

void FollowerCore::on_pose(const Pose2& pose, int64_t stamp_ns, bool dead_reckoned) {
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.yaw_rad)) {
    return;
  }
  if (pose_ && stamp_ns < pose_ns_) {
    return;  // older than what we have
  }
  // Path mode only: follow mode re-aims at the target from whatever pose comes, and leaves a
  // stop by itself, so a latch there would last one tick.
  const bool has_work = !settings_.follow_mode && !segments_.empty();
  if (pose_ && has_work && state_ != FollowerState::kStopped &&
      state_ != FollowerState::kFinished && stamp_ns > pose_ns_) {
    // Where the commands sent since the last pose should have taken the robot. After a gap
    // longer than the predictor's command history covers, only what the speed limits allow
    // is known: anywhere within v_max_m_s and w_max_rad_s of the last pose.
    const double gap_s = static_cast<double>(stamp_ns - pose_ns_) * 1e-9;
    Pose2 expected = *pose_;
    double reach_m = 0.0;
    double reach_rad = 0.0;
    if (gap_s <= kPredictedGap_s) {
      expected = predictor_.predict(*pose_, pose_ns_, stamp_ns);
      reach_m = kJumpSlackPerMetre * std::hypot(expected.x_m - pose_->x_m,
                                                expected.y_m - pose_->y_m);
    } else {
      reach_m = settings_.limits.v_max_m_s * gap_s;
      reach_rad = settings_.limits.w_max_rad_s * gap_s;
    }
    const double off_m =
      std::max(0.0, std::hypot(pose.x_m - expected.x_m, pose.y_m - expected.y_m) - reach_m);
    const double off_rad =
      std::max(0.0, std::abs(wrap_angle(pose.yaw_rad - expected.yaw_rad)) - reach_rad);
    if ((settings_.pose_jump_m > 0.0 && off_m > settings_.pose_jump_m) ||
        (settings_.pose_jump_rad > 0.0 && off_rad > settings_.pose_jump_rad)) {
      stop("pose jumped by " + std::to_string(std::lround(1e3 * off_m)) + " mm, " +
           std::to_string(std::lround(off_rad * 180.0 / std::numbers::pi)) + " deg");
    }
  }
  pose_ = pose;
  pose_ns_ = stamp_ns;
  if (estimator_ && !dead_reckoned) {
    estimator_->add_pose(pose, stamp_ns);
  }
  if (!dead_reckoned) {
    dead_reckoning_since_ns_ = -1;
  } else if (dead_reckoning_since_ns_ < 0) {
    dead_reckoning_since_ns_ = stamp_ns;
  }
}

void FollowerCore::on_gesture(uint32_t stroke_id) {
  if (settings_.follow_mode || last_gesture_ == stroke_id) {
    return;
  }
  last_gesture_ = stroke_id;
  if (segments_.empty() || stroke_id_ == stroke_id) {
    return;  // nothing driven, or the stroke this trajectory was planned from
  }
  if (state_ != FollowerState::kFollowing && state_ != FollowerState::kIdle) {
    return;  // FINISHED or STOPPED: at rest already
  }
  // The old path is obsolete: brake within the limits (tick()) and wait for the new one.
  segments_.clear();
  segment_ = 0;
  controller_.reset();
  stroke_id_.reset();
  braking_ = true;
  stopping_ = false;
  set_state(FollowerState::kIdle, "new gesture");
}

void FollowerCore::on_target(Vec2 position, int64_t stamp_ns) {
  target_.add(position, stamp_ns);
}

void FollowerCore::on_safety(bool bumper, bool cliff, bool wheel_drop) {
  safety_ = bumper || cliff || wheel_drop;
  if (!safety_) {
    return;
  }
  std::string reason;
  for (const auto& [set, name] : {std::pair{bumper, "bumper"}, std::pair{cliff, "cliff"},
                                  std::pair{wheel_drop, "wheel drop"}}) {
    if (set) {
      reason += reason.empty() ? name : std::string(", ") + name;
    }
  }
  limiter_.reset();
  set_state(FollowerState::kStopped, reason);
}

void FollowerCore::stop(const std::string& reason) {
  limiter_.reset();
  set_state(FollowerState::kStopped, reason);
}

Twist FollowerCore::zero(int64_t now_ns) {
  limiter_.reset();
  braking_ = false;
  predictor_.record(now_ns, {});
  return {};
}

Twist FollowerCore::tick(int64_t now_ns) {
  const double period_s = 1.0 / settings_.rate_hz;
  const double dt_s = last_tick_ns_ < 0
    ? period_s
    : std::clamp(static_cast<double>(now_ns - last_tick_ns_) * 1e-9, 0.0, 5.0 * period_s);
  last_tick_ns_ = now_ns;
  if (estimator_ && estimator_->update(predictor_)) {
    predictor_.set_model(estimator_->model());
  }
  const bool has_work =
    settings_.follow_mode ? target_.newest_ns().has_value() : !segments_.empty();
  if (settings_.follow_mode && state_ == FollowerState::kStopped && !safety_) {
    // Follow mode has no next trajectory to restart it: it goes on once the bumper, cliff and
    // wheel-drop inputs are clear (the person walked on) and pose and target are fresh again.
    set_state(FollowerState::kIdle, "resuming");
  }
  if (braking_ && state_ != FollowerState::kStopped) {
    // A new gesture: to rest within the braking limits, open loop (no trajectory to follow).
    const Twist cmd = limiter_.step({}, dt_s);
    predictor_.record(now_ns, cmd);
    braking_ = !(cmd == Twist{});
    return cmd;
  }
  if (state_ == FollowerState::kStopped || state_ == FollowerState::kFinished || !has_work) {
    return zero(now_ns);
  }
  const int64_t timeout_ns = static_cast<int64_t>(settings_.pose_timeout_s * 1e9);
  if (pose_ && !settings_.follow_mode) {
    const TrajectorySample& end = segments_.back().ref.goal();
    goal_distance_m_ = std::hypot(end.x_m - pose_->x_m, end.y_m - pose_->y_m);
  }
  if (!pose_ || now_ns - pose_ns_ > timeout_ns) {
    // Before the first pose there is nothing to lose: wait (zero) for it, however long. Path
    // mode: a lost pose stops the trajectory until the next one; follow mode goes on when
    // poses return.
    if (pose_ && stale_since_ns_ < 0) {
      stale_since_ns_ = now_ns;
    }
    if (pose_ && !settings_.follow_mode &&
        now_ns - stale_since_ns_ > static_cast<int64_t>(settings_.pose_lost_s * 1e9)) {
      set_state(FollowerState::kStopped, "pose lost");
    } else {
      set_state(FollowerState::kIdle, pose_ ? "stale pose" : "no pose");
    }
    return zero(now_ns);
  }
  stale_since_ns_ = -1;
  if (settings_.follow_mode) {
    return follow_tick(now_ns, dt_s);
  }
  return path_tick(now_ns, dt_s);
}

int64_t FollowerCore::horizon_ns() const {
  // A first-order lag delays a ramp by its time constant: the command sent now shows in the
  // motion about latency + lag later.
  const ActuatorModel& m = predictor_.model();  // the online estimate with adapt_latency
  return static_cast<int64_t>((m.latency_s + m.lag_s) * 1e9);
}

bool FollowerCore::goal_reached(int64_t now_ns) const {
  const Pose2 rest = predictor_.stopping_pose(*pose_, pose_ns_, now_ns);
  const TrajectorySample& g = ref().goal();  // the end, or the corner that ends this piece
  const double dx = rest.x_m - g.x_m;
  const double dy = rest.y_m - g.y_m;
  const double d = std::hypot(dx, dy);
  // Past the goal's normal (only asked once the law is at the end of the path): for the 50 Hz
  // laws, which drive on along the end tangent, stopping later only moves away, however far to
  // the side of the goal the robot ended. seed_arc aims further arcs at the goal instead, so it
  // counts as passed only near it.
  const bool past = dx * std::cos(g.yaw_rad) + dy * std::sin(g.yaw_rad) >= 0.0;
  const bool passed =
    past && (controller_->uses_prediction() || d <= 2.0 * settings_.goal_tolerance_m);
  return passed || d <= settings_.goal_tolerance_m;
}

std::optional<Twist> FollowerCore::align_tick(double dt_s) {
  // Done within 0.3 deg (1.5 mm off the curve 0.3 m on) and nearly at rest.
  constexpr double kDoneRad = 0.005;
  constexpr double kRestRadS = 0.05;
  constexpr double kGain1S = 3.0;
  const double error = wrap_angle(ref().samples().front().yaw_rad - control_pose_.yaw_rad);
  if (!aligning_) {
    // The seed's law is kept as it was: it never turned first.
    if (settings_.align_heading_rad <= 0.0 || !controller_->uses_prediction() ||
        std::abs(error) <= settings_.align_heading_rad) {
      return std::nullopt;
    }
    aligning_ = true;
  }
  if (std::abs(error) < kDoneRad && std::abs(limiter_.current().w_rad_s) < kRestRadS) {
    aligning_ = false;
    return std::nullopt;
  }
  // Proportional on the predicted heading, never faster than braking at half the firmware's
  // yaw deceleration can stop within the remaining angle. A planned corner with prediction:
  // the plan's rate, braking at 2/3 of it and a stiffer gain near the heading.
  const bool corner = segment_ > 0 && settings_.predict && controller_->uses_prediction();
  const double alpha =
    (corner ? 2.0 / 3.0 : 0.5) * settings_.limits.accel.angular_decel_rad_s2;
  const double w = std::min({corner ? settings_.corner_w_max_rad_s : settings_.align_w_max_rad_s,
                             (corner ? kCornerTurnGain1S : kGain1S) * std::abs(error),
                             std::sqrt(2.0 * alpha * std::abs(error))});
  return limiter_.step({0.0, std::copysign(w, error)}, dt_s);
}

std::string FollowerCore::following_reason() const {
  // Stopping at the corner that ends this piece, or turning at the one that starts it.
  const size_t k = stopping_ ? segment_ + 1 : (started_ ? 0 : segment_);
  if (k == 0 || k >= segments_.size()) {
    return "";
  }
  return "corner " + std::to_string(k) + " of " + std::to_string(segments_.size() - 1);
}

Twist FollowerCore::path_tick(int64_t now_ns, double dt_s) {
  if (settings_.dead_reckoning_max_s > 0.0 && dead_reckoning_since_ns_ >= 0 &&
      static_cast<double>(pose_ns_ - dead_reckoning_since_ns_) * 1e-9 >
        settings_.dead_reckoning_max_s) {
    // Controlled stop: brake within the limits, the law and its reference wait for mocap.
    set_state(FollowerState::kIdle, "dead reckoning");
    const Twist cmd = limiter_.step({}, dt_s);
    predictor_.record(now_ns, cmd);
    return cmd;
  }
  set_state(FollowerState::kFollowing, following_reason());
  const bool predict = settings_.predict && controller_->uses_prediction();
  const int64_t latency_ns = horizon_ns();
  control_pose_ = predict ? predictor_.predict(*pose_, pose_ns_, now_ns + latency_ns) : *pose_;
  if (!started_) {
    if (const std::optional<Twist> turn = align_tick(dt_s)) {
      predictor_.record(now_ns, *turn);
      return *turn;
    }
    controller_->start(ref());
    started_ = true;
    set_state(FollowerState::kFollowing, "");  // on the next piece after a corner's turn
  }
  const bool corner_ahead = segment_ + 1 < segments_.size();
  const double s0_m = segments_[segment_].s0_m;
  Twist cmd;
  if (stopping_) {
    cmd = limiter_.step({}, dt_s);
  } else {
    ControlInput in;
    in.dt_s = dt_s;
    in.pose = *pose_;
    in.predicted = control_pose_;
    in.last_command = limiter_.current();
    in.at_rest = predictor_.at_rest(now_ns);
    const ControlOutput out = controller_->update(in);
    progress_m_ = s0_m + out.progress_m;
    if (settings_.stall_timeout_s > 0.0 && !out.at_end) {
      // The time spent without progress, counted only while following (a stale pose or a
      // controlled stop pauses it); at the end the goal timeout decides instead.
      // The measured pose's place on the path: a law's own progress may run on the
      // prediction, which moves with the commands even when the wheels are held.
      const double s_m = ref().project({pose_->x_m, pose_->y_m}, stall_at_m_, 0.05, 0.3);
      stall_at_m_ = std::max(stall_at_m_, s_m);
      if (stall_at_m_ > stall_progress_m_ + kStallProgressM) {
        stall_progress_m_ = stall_at_m_;
        stall_s_ = 0.0;
      } else {
        stall_s_ += dt_s;
      }
      // A planned slow stretch is no stall: the clock allows what the plan itself takes for
      // the next kStallProgressM (a plan may crawl for seconds where its curvature changes
      // fast; 0.005 m/s over 15 mm took 3.6 s in the corpus's signature).
      const double planned_s =
        ref().at_s(std::min(stall_progress_m_ + kStallProgressM, ref().length_m())).t_s -
        ref().at_s(std::min(stall_progress_m_, ref().length_m())).t_s;
      if (stall_s_ > settings_.stall_timeout_s + planned_s) {
        char text[120];
        std::snprintf(text, sizeof text, "stalled: no progress for %g s at %.3f of %.3f m",
                      settings_.stall_timeout_s, s0_m + stall_at_m_,
                      segments_.back().s0_m + segments_.back().ref.length_m());
        stop(text);
        predictor_.record(now_ns, {});
        return {};
      }
    }
    if (out.at_end) {
      at_end_s_ += dt_s;
      // A corner is stopped at as the end is; one not reached in goal_timeout_s is left as it
      // is (the next piece starts from where the robot rests).
      if (goal_reached(now_ns)) {
        stopping_ = true;
        const Pose2 rest = predictor_.stopping_pose(*pose_, pose_ns_, now_ns);
        const double miss_m = std::hypot(rest.x_m - ref().goal().x_m, rest.y_m - ref().goal().y_m);
        if (miss_m > 2.0 * settings_.goal_tolerance_m && !corner_ahead) {
          finish_reason_ = "goal missed by " + std::to_string(static_cast<int>(1e3 * miss_m)) +
                           " mm";
        }
      } else if (at_end_s_ > settings_.goal_timeout_s) {
        stopping_ = true;
        if (!corner_ahead) {
          finish_reason_ = "goal not reached";
        }
      }
      if (stopping_) {
        set_state(FollowerState::kFollowing, following_reason());
      }
    }
    cmd = limiter_.step(stopping_ ? Twist{} : out.command, dt_s);
  }
  predictor_.record(now_ns, cmd);
  if (stopping_ && cmd == Twist{}) {
    progress_m_ = s0_m + ref().length_m();
    if (corner_ahead) {
      // At rest on the corner: the next piece starts with the turn in place to its heading,
      // whatever align_heading_rad (the stop is planned for it) and for every law.
      ++segment_;
      started_ = false;
      aligning_ = true;
      stopping_ = false;
      at_end_s_ = 0.0;
      stall_s_ = 0.0;
      stall_progress_m_ = 0.0;
      stall_at_m_ = 0.0;
    } else {
      set_state(FollowerState::kFinished, finish_reason_);
    }
  }
  return cmd;
}

Twist FollowerCore::follow_tick(int64_t now_ns, double dt_s) {
  const int64_t timeout_ns = static_cast<int64_t>(settings_.pose_timeout_s * 1e9);
  const int64_t latency_ns = settings_.predict ? horizon_ns() : 0;
  if (now_ns - *target_.newest_ns() > timeout_ns) {
    set_state(FollowerState::kIdle, "stale target");
    return zero(now_ns);
  }
  set_state(FollowerState::kFollowing, "");
  control_pose_ = settings_.predict
    ? predictor_.predict(*pose_, pose_ns_, now_ns + latency_ns) : *pose_;
  const auto now_est = target_.at(now_ns);
  const auto est = target_.at(now_ns + latency_ns);
  goal_distance_m_ = std::hypot(now_est->position.x - pose_->x_m, now_est->position.y - pose_->y_m);
  const Twist want = follow_command(control_pose_, est->position, est->velocity, settings_.follow);
  const Twist cmd = limiter_.step(want, dt_s);
  predictor_.record(now_ns, cmd);
  return cmd;
}

}  // namespace airpath::control
