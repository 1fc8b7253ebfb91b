// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_control/sim_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "airpath_planning/arc_length_core.hpp"
#include "airpath_planning/spline_core.hpp"

namespace airpath::control::sim {

namespace {
constexpr int64_t kMs = 1'000'000;
}  // namespace

ClosedLoop::ClosedLoop(const FollowerSettings& follower, const LoopSettings& loop)
: loop_(loop),
  follower_(follower),
  robot_(loop.robot, 0),
  driver_(loop.driver),
  rng_(loop.seed),
  tick_ns_(std::max<int64_t>(1, std::llround(1e3 / follower.rate_hz)) * kMs) {
  tx_ = driver_.connect(0);
  robot_.receive(tx_, 0);
  if (loop_.fusion) {
    filter_.emplace(loop_.fusion_config);
  }
}

void ClosedLoop::step_ms() {
  now_ns_ += kMs;
  const int64_t now = now_ns_;
  if (now >= next_mocap_ns_) {
    robot_.advance(now);
    const kobuki::SimTruth& t = robot_.truth();
    trace_.push_back({t.x_m, t.y_m});
    trace_t_.push_back(now_s());
    trace_yaw_.push_back(t.yaw_rad);
    const auto& m = loop_.mocap;
    Pose2 seen{t.x_m, t.y_m, t.yaw_rad};
    if (loop_.fusion) {
      // The rigid body: base_link = body + R(yaw_body) (bx, by), yaw_base = yaw_body + byaw.
      const double yaw_body = t.yaw_rad - m.body_to_base_yaw_rad;
      seen = {t.x_m - (std::cos(yaw_body) * m.body_to_base_x_m -
                       std::sin(yaw_body) * m.body_to_base_y_m),
              t.y_m - (std::sin(yaw_body) * m.body_to_base_x_m +
                       std::cos(yaw_body) * m.body_to_base_y_m),
              yaw_body};
    }
    Pending p{now + std::llround(m.latency_s * 1e3) * kMs, now,
              {seen.x_m + m.noise_m * normal_(rng_), seen.y_m + m.noise_m * normal_(rng_),
               wrap_angle(seen.yaw_rad + m.heading_noise_rad * normal_(rng_))},
              std::nullopt};
    if (target_) {
      if (auto q = target_(now_s())) {
        p.target = Vec2{q->x + m.noise_m * normal_(rng_), q->y + m.noise_m * normal_(rng_)};
      }
    }
    pending_.push_back(p);
    ++mocap_count_;
    next_mocap_ns_ = std::llround(static_cast<double>(mocap_count_) * 1e9 / m.rate_hz);
  }
  const int64_t phase_ns = std::llround(loop_.feedback_phase_s * 1e3) * kMs;
  if ((now - phase_ns) % (20 * kMs) == 0) {
    const std::vector<uint8_t> packet = robot_.step(now);
    tx_.clear();
    driver_.receive(packet, now, tx_, [](const kobuki::Feedback&) {});
    if (!tx_.empty()) {
      robot_.receive(tx_, now);
    }
    if (const auto& b = driver_.basic()) {
      follower_.on_safety(b->bumper != 0, b->cliff != 0, b->wheel_drop != 0);
    }
    if (filter_ && driver_.odometry().updates > 0) {
      const auto& o = driver_.odometry();
      if (const auto e = filter_->add_odometry({now, {o.x_m, o.y_m, o.yaw_rad}, o.v_m_s,
                                                o.w_rad_s})) {
        if (pose_feed_) {
          follower_.on_pose({e->pose.x_m, e->pose.y_m, e->pose.yaw_rad}, e->stamp_ns);
        }
      }
    }
  }
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->deliver_ns > now) {
      ++it;
      continue;
    }
    if (filter_) {
      // The rigid body as Motive streams it (map, Z up, heading as a yaw quaternion).
      const double h = 0.5 * it->pose.yaw_rad;
      mocap::PoseEstimate e;
      if (filter_->add_mocap(it->stamp_ns, {it->pose.x_m, it->pose.y_m, 0.0},
                             {0.0, 0.0, std::sin(h), std::cos(h)}, e) ==
            mocap::MocapVerdict::kAccepted &&
          pose_feed_) {
        follower_.on_pose({e.pose.x_m, e.pose.y_m, e.pose.yaw_rad}, e.stamp_ns);
      }
    } else if (pose_feed_) {
      follower_.on_pose(it->pose, it->stamp_ns);
    }
    if (it->target) {
      follower_.on_target(*it->target, it->stamp_ns);
    }
    it = pending_.erase(it);
  }
  if (now % tick_ns_ == 0) {
    const Twist cmd = follower_.tick(now);
    ticks_.push_back({now_s(), cmd, follower_.state()});
    tx_.clear();
    driver_.command({cmd.v_m_s, cmd.w_rad_s}, now, tx_);
    if (!tx_.empty()) {
      robot_.receive(tx_, now);
    }
  }
  if (follower_.changes() != seen_changes_) {
    seen_changes_ = follower_.changes();
    changes_.push_back({now_s(), follower_.state(), follower_.reason()});
  }
}

void ClosedLoop::run_until(double t_s) {
  const int64_t end = std::llround(t_s * 1e3) * kMs;
  while (now_ns_ < end) {
    step_ms();
  }
}

bool ClosedLoop::run_while_following(double max_s) {
  const int64_t end = now_ns_ + std::llround(max_s * 1e3) * kMs;
  while (now_ns_ < end) {
    step_ms();
    const FollowerState s = follower_.state();
    if (s == FollowerState::kFinished || s == FollowerState::kStopped) {
      return true;
    }
  }
  return false;
}

std::vector<TrajectorySample> make_trajectory(std::span<const Vec2> points,
                                              const planning::TrajectoryLimits& limits,
                                              double spacing_m) {
  const planning::ArcLengthTable table(
    planning::CubicBSpline::interpolate(points, planning::Parametrisation::kChord));
  const auto path = planning::resample_by_arc_length(table, spacing_m);
  return planning::time_parametrise(path, limits);
}

CorneredTrajectory make_cornered_trajectory(std::span<const std::vector<Vec2>> legs,
                                            const planning::TrajectoryLimits& limits,
                                            double spacing_m) {
  if (legs.empty()) {
    throw std::invalid_argument("make_cornered_trajectory needs at least one leg");
  }
  CorneredTrajectory out;
  for (size_t j = 0; j < legs.size(); ++j) {
    std::vector<TrajectorySample> leg = make_trajectory(legs[j], limits, spacing_m);
    if (j == 0) {
      out.samples = std::move(leg);
      continue;
    }
    const TrajectorySample corner = out.samples.back();
    if (std::hypot(legs[j].front().x - corner.x_m, legs[j].front().y - corner.y_m) > 1e-9) {
      throw std::invalid_argument("leg " + std::to_string(j) +
                                  " does not start where the one before ends");
    }
    const double turn_rad = wrap_angle(leg.front().yaw_rad - corner.yaw_rad);
    // Rest to rest: triangular below the top rate, else trapezoidal.
    const double w = limits.curvature_margin * limits.w_max_rad_s;
    const double alpha = kobuki::AccelerationLimits{}.angular_accel_rad_s2;
    const double a = std::abs(turn_rad);
    const double turn_s = a < w * w / alpha ? 2.0 * std::sqrt(a / alpha) : a / w + w / alpha;
    out.corners.push_back({out.samples.size() - 1, turn_rad, turn_s});
    leg.front().x_m = corner.x_m;  // exactly the same place
    leg.front().y_m = corner.y_m;
    for (TrajectorySample& q : leg) {
      q.s_m += corner.s_m;
      q.t_s += corner.t_s + turn_s;
      out.samples.push_back(q);
    }
  }
  return out;
}

PathRun run_path(const FollowerSettings& follower, LoopSettings loop,
                 const std::vector<TrajectorySample>& trajectory, double max_s,
                 std::span<const planning::TrajectoryCorner> corners) {
  if (trajectory.size() < 2) {
    throw std::invalid_argument("run_path needs a trajectory of at least two samples");
  }
  loop.robot.x_m = trajectory.front().x_m;
  loop.robot.y_m = trajectory.front().y_m;
  loop.robot.yaw_rad = wrap_angle(trajectory.front().yaw_rad + loop.start_yaw_offset_rad);
  ClosedLoop cl(follower, loop);
  cl.run_until(loop.warmup_s);
  const double t0 = cl.now_s();
  const size_t first_tick = cl.ticks().size();
  const size_t first_sample = cl.trace().size();
  const size_t first_change = cl.changes().size();
  cl.follower().set_trajectory(trajectory, 1, std::nullopt, {corners.begin(), corners.end()});
  cl.run_while_following(max_s);
  PathRun run;
  run.duration_s = cl.now_s() - t0;
  run.state = cl.follower().state();
  run.reason = cl.follower().reason();
  run.planned_duration_s = trajectory.back().t_s;
  run.ticks.assign(cl.ticks().begin() + static_cast<std::ptrdiff_t>(first_tick),
                   cl.ticks().end());
  for (size_t i = first_change; i < cl.changes().size(); ++i) {
    run.changes.push_back(cl.changes()[i]);
    run.changes.back().t_s -= t0;
  }
  // To rest (at most 2 s more): the samples at rest would only repeat the last one.
  const double limit_s = cl.now_s() + 2.0;
  while (cl.now_s() < limit_s &&
         (std::abs(cl.truth().v_m_s) > 1e-4 || std::abs(cl.truth().w_rad_s) > 1e-3)) {
    cl.run_until(cl.now_s() + 0.01);
  }
  std::vector<Vec2> curve(trajectory.size());
  for (size_t i = 0; i < trajectory.size(); ++i) {
    curve[i] = {trajectory[i].x_m, trajectory[i].y_m};
  }
  const auto from = static_cast<std::ptrdiff_t>(first_sample);
  run.trace.assign(cl.trace().begin() + from, cl.trace().end());
  run.trace_yaw_rad.assign(cl.trace_yaw().begin() + from, cl.trace_yaw().end());
  for (auto it = cl.trace_t().begin() + from; it != cl.trace_t().end(); ++it) {
    run.trace_t_s.push_back(*it - t0);
  }
  run.deviation = planning::deviation(curve, run.trace);
  run.goal_error_m = std::hypot(cl.truth().x_m - trajectory.back().x_m,
                                cl.truth().y_m - trajectory.back().y_m);
  return run;
}

}  // namespace airpath::control::sim
