// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_mocap/pose_fusion_core.hpp"

#include <algorithm>
#include <cmath>

namespace airpath::mocap {
namespace {

int64_t ns(double s) {
  return static_cast<int64_t>(std::llround(s * 1e9));
}
double sec(int64_t ns) {
  return 1e-9 * static_cast<double>(ns);
}
double sq(double x) {
  return x * x;
}

Pose2 advance(const Pose2& p, double v, double w, double dt) {
  // Constant twist for dt, chord at the mid heading.
  return compose(p,
                 Pose2{v * dt * std::cos(0.5 * w * dt), v * dt * std::sin(0.5 * w * dt), w * dt});
}

}  // namespace

// ---------------------------------------------------------------------------------------------

OdometryHistory::OdometryHistory(double keep_s) : keep_ns_(ns(keep_s)) {}

void OdometryHistory::add(const OdometrySample& s) {
  if (!samples_.empty() && s.stamp_ns <= samples_.back().stamp_ns) {
    if (s.stamp_ns == samples_.back().stamp_ns) {
      samples_.back() = s;
    }
    return;
  }
  samples_.push_back(s);
  while (samples_.size() > 2 && samples_.front().stamp_ns < s.stamp_ns - keep_ns_) {
    samples_.pop_front();
  }
}

std::optional<Pose2> OdometryHistory::at(int64_t t, double max_extrapolation_s) const {
  if (samples_.empty() || t < samples_.front().stamp_ns) {
    return std::nullopt;
  }
  const OdometrySample& last = samples_.back();
  if (t >= last.stamp_ns) {
    const double dt = sec(t - last.stamp_ns);
    if (dt > max_extrapolation_s) {
      return std::nullopt;
    }
    return advance(last.pose, last.v_m_s, last.w_rad_s, dt);
  }
  const auto hi =
      std::lower_bound(samples_.begin(), samples_.end(), t,
                       [](const OdometrySample& s, int64_t x) { return s.stamp_ns < x; });
  if (hi->stamp_ns == t) {
    return hi->pose;
  }
  const auto lo = hi - 1;
  const double a =
      static_cast<double>(t - lo->stamp_ns) / static_cast<double>(hi->stamp_ns - lo->stamp_ns);
  return Pose2{lo->pose.x_m + a * (hi->pose.x_m - lo->pose.x_m),
               lo->pose.y_m + a * (hi->pose.y_m - lo->pose.y_m),
               wrap_angle(lo->pose.yaw_rad + a * wrap_angle(hi->pose.yaw_rad - lo->pose.yaw_rad))};
}

// ---------------------------------------------------------------------------------------------

PoseFilter::PoseFilter(PoseFilterConfig config) : config_(config) {}

Pose2 PoseFilter::base_from_body(const Vec3& p, const Quat& q) const {
  return compose(Pose2{p[0], p[1], yaw_of(q)}, config_.body_to_base);
}

std::array<double, 2> PoseFilter::process_noise(const Pose2& from, const Pose2& to,
                                                double dt) const {
  const Pose2 d = between(from, to);
  const double dist = std::hypot(d.x_m, d.y_m);
  const double turn = std::abs(d.yaw_rad);
  return {
      sq(config_.odom_sigma_m_per_m * dist) + sq(config_.process_sigma_m_per_sqrt_s) * dt,
      sq(config_.odom_sigma_rad_per_rad * turn) + sq(config_.process_sigma_rad_per_sqrt_s) * dt};
}

PoseEstimate PoseFilter::make_estimate(int64_t stamp, const Pose2& pose,
                                       const std::array<double, 2>& var,
                                       PoseSourceKind source) const {
  PoseEstimate e;
  e.stamp_ns = stamp;
  e.pose = pose;
  if (const OdometrySample* o = odometry_.latest()) {
    e.v_m_s = o->v_m_s;
    e.w_rad_s = o->w_rad_s;
  }
  e.covariance = {var[0], 0.0, 0.0, 0.0, var[0], 0.0, 0.0, 0.0, var[1]};
  e.source = source;
  return e;
}

bool PoseFilter::consistent(const Candidate& a, const Candidate& b) const {
  // Does the motion between two mocap samples agree with the odometry between them?
  const double dt = std::max(0.0, sec(b.stamp_ns - a.stamp_ns));
  const Pose2 seen = between(a.pose, b.pose);
  Pose2 expected{};
  double slack_m = 0.0;
  double slack_rad = 0.0;
  if (a.odom && b.odom) {
    expected = between(*a.odom, *b.odom);
  } else {
    slack_m = config_.max_speed_m_s * dt;
    slack_rad = config_.max_yaw_rate_rad_s * dt;
  }
  return std::abs(wrap_angle(seen.yaw_rad - expected.yaw_rad)) <=
             config_.heading_gate_rad + slack_rad &&
         std::hypot(seen.x_m - expected.x_m, seen.y_m - expected.y_m) <=
             config_.position_gate_m + slack_m;
}

void PoseFilter::initialise(const Candidate& c, PoseEstimate& out) {
  initialised_ = true;
  mocap_only_ = !c.odom.has_value();
  correction_ = c.odom ? compose(c.pose, inverse(*c.odom)) : c.pose;
  last_pose_ = c.pose;
  last_update_odom_ = c.odom;
  last_update_ns_ = c.stamp_ns;
  variance_ = {sq(config_.mocap_sigma_m), sq(config_.mocap_sigma_rad)};
  candidates_.clear();
  first_rejection_ns_ = -1;
  ++counters_.initialisations;
  ++counters_.mocap_accepted;
  out = make_estimate(c.stamp_ns, c.pose, variance_,
                      mocap_only_ ? PoseSourceKind::kMocap : PoseSourceKind::kFused);
}

MocapVerdict PoseFilter::consider_initialisation(const Candidate& c, PoseEstimate& out) {
  if (!candidates_.empty() && !consistent(candidates_.back(), c)) {
    candidates_.clear();  // start over from this sample: one of the two is wrong
  }
  candidates_.push_back(c);
  if (static_cast<int>(candidates_.size()) >= std::max(1, config_.init_samples)) {
    initialise(c, out);
    return MocapVerdict::kAccepted;
  }
  return MocapVerdict::kInitialising;
}

MocapVerdict PoseFilter::add_mocap(int64_t stamped, const Vec3& position_m, const Quat& q,
                                   PoseEstimate& out) {
  const int64_t stamp = stamped - ns(config_.mocap_latency_s);  // the pose is older than that
  Candidate c{stamp, base_from_body(position_m, q), odometry_.at(stamp, config_.odometry_stale_s)};
  if (initialised_ && stamp <= last_update_ns_) {
    ++counters_.rejected_old;
    return MocapVerdict::kRejectedOld;
  }
  if (initialised_ &&
      sec(stamp - last_update_ns_) > config_.max_dead_reckoning_s + config_.reinit_after_s) {
    // Mocap was gone for long: the estimate is stale, prove the new samples first.
    initialised_ = false;
    candidates_.clear();
  }
  if (!initialised_) {
    return consider_initialisation(c, out);
  }
  // Odometry appeared or disappeared since initialisation: switch modes through a fresh start.
  if (mocap_only_ == c.odom.has_value()) {
    initialised_ = false;
    candidates_.clear();
    return consider_initialisation(c, out);
  }

  const double dt = sec(stamp - last_update_ns_);
  Pose2 predicted = last_pose_;
  std::array<double, 2> var = variance_;
  double slack_m = 0.0;
  double slack_rad = 0.0;
  if (c.odom && last_update_odom_) {
    predicted = compose(correction_, *c.odom);
    const auto q_noise = process_noise(*last_update_odom_, *c.odom, dt);
    var = {var[0] + q_noise[0], var[1] + q_noise[1]};
  } else {
    slack_m = config_.max_speed_m_s * dt;
    slack_rad = config_.max_yaw_rate_rad_s * dt;
    var = {var[0] + sq(config_.max_speed_m_s * dt), var[1] + sq(config_.max_yaw_rate_rad_s * dt)};
  }
  const double e_yaw = wrap_angle(c.pose.yaw_rad - predicted.yaw_rad);
  const double e_x = c.pose.x_m - predicted.x_m;
  const double e_y = c.pose.y_m - predicted.y_m;
  MocapVerdict verdict = MocapVerdict::kAccepted;
  if (std::abs(e_yaw) > config_.heading_gate_rad + slack_rad) {
    verdict = MocapVerdict::kRejectedHeading;
  } else if (std::hypot(e_x, e_y) > config_.position_gate_m + slack_m) {
    verdict = MocapVerdict::kRejectedPosition;
  }
  if (verdict != MocapVerdict::kAccepted) {
    ++(verdict == MocapVerdict::kRejectedHeading ? counters_.rejected_heading
                                                 : counters_.rejected_position);
    if (first_rejection_ns_ < 0) {
      first_rejection_ns_ = stamp;
    }
    // A long run of rejected but mutually consistent samples means the estimate, not the
    // mocap, is wrong (e.g. the rigid body was redefined): let them re-initialise it.
    if (!candidates_.empty() && !consistent(candidates_.back(), c)) {
      candidates_.clear();
    }
    candidates_.push_back(c);
    if (sec(stamp - first_rejection_ns_) >= config_.reinit_after_s &&
        static_cast<int>(candidates_.size()) >= std::max(1, config_.init_samples)) {
      initialise(c, out);
      return MocapVerdict::kAccepted;
    }
    return verdict;
  }
  candidates_.clear();
  first_rejection_ns_ = -1;

  // Diagonal Kalman update of the pose at 'stamp'.
  const double r_xy = sq(config_.mocap_sigma_m);
  const double r_yaw = sq(config_.mocap_sigma_rad);
  const double k_xy = mocap_only_ ? 1.0 : var[0] / (var[0] + r_xy);
  const double k_yaw = mocap_only_ ? 1.0 : var[1] / (var[1] + r_yaw);
  const Pose2 updated{predicted.x_m + k_xy * e_x, predicted.y_m + k_xy * e_y,
                      wrap_angle(predicted.yaw_rad + k_yaw * e_yaw)};
  variance_ = mocap_only_ ? std::array<double, 2>{r_xy, r_yaw}
                          : std::array<double, 2>{(1.0 - k_xy) * var[0], (1.0 - k_yaw) * var[1]};
  last_pose_ = updated;
  last_update_ns_ = stamp;
  last_update_odom_ = c.odom;
  if (c.odom) {
    correction_ = compose(updated, inverse(*c.odom));
  }
  ++counters_.mocap_accepted;
  out = make_estimate(stamp, updated, variance_,
                      mocap_only_ ? PoseSourceKind::kMocap : PoseSourceKind::kFused);
  return MocapVerdict::kAccepted;
}

std::optional<PoseEstimate> PoseFilter::estimate_at(int64_t t) const {
  if (!initialised_) {
    return std::nullopt;
  }
  if (mocap_only_ || !last_update_odom_) {
    return make_estimate(t, last_pose_, variance_, PoseSourceKind::kMocap);
  }
  const std::optional<Pose2> odom = odometry_.at(t, config_.odometry_stale_s);
  if (!odom) {
    return std::nullopt;
  }
  const auto q_noise =
      process_noise(*last_update_odom_, *odom, std::max(0.0, sec(t - last_update_ns_)));
  const bool fresh = sec(t - last_update_ns_) <= config_.mocap_fresh_s;
  return make_estimate(t, compose(correction_, *odom),
                       {variance_[0] + q_noise[0], variance_[1] + q_noise[1]},
                       fresh ? PoseSourceKind::kFused : PoseSourceKind::kOdometry);
}

std::optional<PoseEstimate> PoseFilter::add_odometry(const OdometrySample& s) {
  odometry_.add(s);
  if (!initialised_ || mocap_only_) {
    return std::nullopt;
  }
  const double since_mocap = sec(s.stamp_ns - last_update_ns_);
  if (since_mocap <= config_.mocap_fresh_s || since_mocap > config_.max_dead_reckoning_s) {
    return std::nullopt;  // mocap drives the output, or dead reckoning has run out
  }
  std::optional<PoseEstimate> e = estimate_at(s.stamp_ns);
  if (e) {
    ++counters_.odometry_outputs;
  }
  return e;
}

// ---------------------------------------------------------------------------------------------

OdometryAligner::OdometryAligner(Config config)
: config_(config),
  correction_(config.initial_correction),
  base_variance_{sq(config.initial_sigma_m), sq(config.initial_sigma_rad)} {}

bool OdometryAligner::align(int64_t stamp, const Pose2& map_pose,
                            const std::array<double, 9>& cov) {
  const std::optional<Pose2> odom = odometry_.at(stamp, 0.1);
  if (!odom) {
    return false;
  }
  correction_ = compose(map_pose, inverse(*odom));
  travelled_m_ = 0.0;
  turned_rad_ = 0.0;
  last_odom_ = odom;
  base_variance_ = {cov[0], cov[8]};
  aligned_ = true;
  return true;
}

PoseEstimate OdometryAligner::add_odometry(const OdometrySample& s) {
  odometry_.add(s);
  if (last_odom_) {
    const Pose2 d = between(*last_odom_, s.pose);
    travelled_m_ += std::hypot(d.x_m, d.y_m);
    turned_rad_ += std::abs(d.yaw_rad);
  }
  last_odom_ = s.pose;
  PoseEstimate e;
  e.stamp_ns = s.stamp_ns;
  e.pose = compose(correction_, s.pose);
  e.v_m_s = s.v_m_s;
  e.w_rad_s = s.w_rad_s;
  const double var_xy = base_variance_[0] + sq(config_.odom_sigma_m_per_m * travelled_m_);
  const double var_yaw = base_variance_[1] + sq(config_.odom_sigma_rad_per_rad * turned_rad_);
  e.covariance = {var_xy, 0.0, 0.0, 0.0, var_xy, 0.0, 0.0, 0.0, var_yaw};
  e.source = PoseSourceKind::kOdometry;
  return e;
}

bool OutageLog::missed(int64_t now_ns, uint64_t count) {
  misses_ += count;
  if (!out_) {
    out_ = true;
    logged_ = false;
    ++outages_;
  }
  if (logged_ || (logged_ns_ && now_ns - *logged_ns_ < min_interval_ns_)) {
    return false;
  }
  logged_ = true;
  logged_ns_ = now_ns;
  return true;
}

}  // namespace airpath::mocap
