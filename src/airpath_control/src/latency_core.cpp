// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_control/latency_core.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

namespace airpath::control {

namespace {
constexpr double kNsPerS = 1e9;
int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * kNsPerS)); }
// Poses kept at most this often: 100 per second of window is plenty against 0.2 mm noise.
constexpr int64_t kPoseSpacingNs = 10'000'000;
// A gap in the poses longer than this starts the buffer over (the window must be continuous).
constexpr int64_t kPoseGapNs = 200'000'000;
// The shortest window worth replaying (at the start of a follower's life or after a gap).
constexpr int64_t kMinWindowNs = 400'000'000;
// Candidate grids: coarse over the whole search range, then fine around the best.
constexpr double kCoarseStepS = 0.008;
constexpr double kFineStepS = 0.002;
// The best replay must leave less than this share of the measured motion's spread unexplained.
constexpr double kMaxUnexplained = 0.1;
// ... and the measured motion must spread by more than 1 mm RMS (or heading times h).
constexpr double kMinMotionRmsM = 0.001;
// A measurement's standard error from the score's curvature assumes independent residuals;
// along one window they are not (measured on the closed loop: errors about 3x the formula's).
constexpr double kInflation = 10.0;
constexpr double kMinSigmaS = 0.0005;
}  // namespace

void LatencyEstimatorSettings::validate() const {
  const auto positive = [](double x, const char* name) {
    if (!std::isfinite(x) || x <= 0.0) {
      throw std::invalid_argument(std::string(name) + " must be a positive number");
    }
  };
  positive(min_latency_s, "latency_min_s");
  positive(max_latency_s, "latency_max_s");
  if (max_latency_s < min_latency_s) {
    throw std::invalid_argument("latency_max_s must be at least latency_min_s");
  }
  if (max_latency_s > 1.0) {
    throw std::invalid_argument("latency_max_s must be at most 1 s");
  }
  positive(window_s, "adapt_window_s");
  if (window_s < 0.2 || window_s > 3.0) {
    throw std::invalid_argument("adapt_window_s must be within [0.2, 3] s");
  }
  positive(period_s, "the adaptation period");
  if (!std::isfinite(search_s) || search_s < kFineStepS || search_s > 0.2) {
    throw std::invalid_argument("the adaptation's search range must be within [0.002, 0.2] s");
  }
  if (!std::isfinite(drift_s) || drift_s < 0.0) {
    throw std::invalid_argument("adapt_drift_s must be zero or positive");
  }
  positive(excite_v_m_s, "the adaptation's excitation in v");
  positive(excite_w_rad_s, "the adaptation's excitation in w");
}

LatencyEstimator::LatencyEstimator(const ActuatorModel& initial,
                                   const LatencyEstimatorSettings& settings)
: settings_((settings.validate(), settings)), model_(initial) {
  model_.latency_s =
    std::clamp(model_.latency_s, settings_.min_latency_s, settings_.max_latency_s);
  variance_ = settings_.search_s * settings_.search_s;  // the configured value may be off
}

double LatencyEstimatorSettings::history_needed_s(double lag_s) const noexcept {
  // The window, the largest candidate before it, and the lag's warm-up (MotionPredictor: 7
  // time constants), with a margin.
  return window_s + max_latency_s + search_s + 8.0 * lag_s + 0.1;
}

void LatencyEstimator::add_pose(const Pose2& pose, int64_t stamp_ns) {
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.yaw_rad)) {
    return;
  }
  if (!poses_.empty()) {
    const Sample& last = poses_.back();
    if (stamp_ns < last.t_ns) {
      if (last.t_ns - stamp_ns <= kPoseGapNs) {
        return;  // older than what we have
      }
      poses_.clear();  // the clock went back (a new simulated run): start over
    } else if (stamp_ns - last.t_ns > kPoseGapNs) {
      poses_.clear();
    } else if (stamp_ns - last.t_ns < kPoseSpacingNs) {
      return;
    }
  }
  Sample s{stamp_ns, pose};
  if (!poses_.empty()) {
    // Unwrapped, so that heading increments are continuous across +-pi.
    s.pose.yaw_rad = poses_.back().pose.yaw_rad + wrap_angle(pose.yaw_rad -
                                                             poses_.back().pose.yaw_rad);
  }
  poses_.push_back(s);
  const int64_t keep_ns = to_ns(settings_.window_s) + 2 * kPoseGapNs;
  while (poses_.size() > 2 && poses_.front().t_ns < stamp_ns - keep_ns) {
    poses_.pop_front();
  }
}

double LatencyEstimator::score(const MotionPredictor& commands, double latency_s) {
  ActuatorModel m = model_;
  m.latency_s = latency_s;
  commands.replay(m, measured_.front(), times_.front(),
                  std::span<const int64_t>(times_).subspan(1),
                  std::span<Pose2>(predicted_).subspan(1));
  const double h = MotionLimits{}.half_wheelbase_m;
  const size_t n = times_.size() - 1;
  double mx = 0.0, my = 0.0, myaw = 0.0, sxx = 0.0;
  for (size_t i = 1; i <= n; ++i) {
    const double rx = predicted_[i].x_m - measured_[i].x_m;
    const double ry = predicted_[i].y_m - measured_[i].y_m;
    const double ryaw = h * (predicted_[i].yaw_rad - measured_[i].yaw_rad);
    mx += rx;
    my += ry;
    myaw += ryaw;
    sxx += rx * rx + ry * ry + ryaw * ryaw;
  }
  const double k = 1.0 / static_cast<double>(n);
  // Sum of squares about the mean residual: a constant offset (the start pose's noise, a
  // mocap calibration offset) does not count.
  return sxx - k * (mx * mx + my * my + myaw * myaw);
}

bool LatencyEstimator::update(const MotionPredictor& commands) {
  if (poses_.size() < 3) {
    return false;
  }
  const int64_t now_ns = poses_.back().t_ns;
  if (last_eval_ns_ >= 0 && now_ns >= last_eval_ns_ &&
      now_ns - last_eval_ns_ < to_ns(settings_.period_s)) {
    return false;
  }
  last_eval_ns_ = now_ns;
  const double est = model_.latency_s;
  const double hi = std::min(settings_.max_latency_s, est + settings_.search_s);
  const double lo = std::max(settings_.min_latency_s, est - settings_.search_s);
  const std::optional<int64_t> oldest = commands.oldest_ns();
  if (!oldest) {
    return false;
  }
  // The window: window_s back, but within the poses kept and after the first command plus the
  // largest candidate (before its history the predictor takes the oldest command as steady: a
  // follower that has just started was at rest); at least kMinWindowNs of it.
  const int64_t start_ns = std::max({now_ns - to_ns(settings_.window_s), poses_.front().t_ns,
                                     *oldest + to_ns(hi)});
  if (now_ns - start_ns < kMinWindowNs) {
    return false;
  }
  const auto first = std::lower_bound(poses_.begin(), poses_.end(), start_ns,
                                      [](const Sample& s, int64_t t) { return s.t_ns < t; });
  const int64_t from_ns = first->t_ns;
  const Twist spread = commands.command_spread(from_ns - to_ns(hi), now_ns - to_ns(lo));
  if (spread.v_m_s < settings_.excite_v_m_s && spread.w_rad_s < settings_.excite_w_rad_s) {
    return false;
  }
  times_.clear();
  measured_.clear();
  for (auto it = first; it != poses_.end(); ++it) {
    times_.push_back(it->t_ns);
    measured_.push_back(it->pose);
  }
  if (times_.size() < 10) {
    return false;
  }
  predicted_.assign(times_.size(), Pose2{});
  // The measured motion's own spread (increments from the start, about their mean).
  {
    const double h = MotionLimits{}.half_wheelbase_m;
    double mx = 0.0, my = 0.0, myaw = 0.0, sxx = 0.0;
    const size_t n = times_.size() - 1;
    for (size_t i = 1; i <= n; ++i) {
      const double dx = measured_[i].x_m - measured_[0].x_m;
      const double dy = measured_[i].y_m - measured_[0].y_m;
      const double dyaw = h * (measured_[i].yaw_rad - measured_[0].yaw_rad);
      mx += dx;
      my += dy;
      myaw += dyaw;
      sxx += dx * dx + dy * dy + dyaw * dyaw;
    }
    motion_spread_ = sxx - (mx * mx + my * my + myaw * myaw) / static_cast<double>(n);
    if (motion_spread_ < static_cast<double>(n) * kMinMotionRmsM * kMinMotionRmsM) {
      return false;
    }
  }
  ++evaluations_;
  // Coarse grid over [lo, hi], then 2 ms steps around its best.
  double best = est;
  double best_score = std::numeric_limits<double>::infinity();
  const int coarse = static_cast<int>(std::ceil((hi - lo) / kCoarseStepS - 1e-9));
  for (int i = 0; i <= coarse; ++i) {
    const double d = std::min(hi, lo + i * kCoarseStepS);
    const double s = score(commands, d);
    if (s < best_score) {
      best_score = s;
      best = d;
    }
  }
  // fine[k + kFine + 1] scores centre + k * 2 ms (the coarse step is 4 fine steps).
  constexpr int kFine = 4;
  const double centre = best;
  std::array<double, 2 * kFine + 3> fine;
  fine.fill(std::numeric_limits<double>::quiet_NaN());
  fine[kFine + 1] = best_score;
  const auto fine_score = [&](int k) {  // k in [-kFine - 1, kFine + 1]
    double& s = fine[static_cast<size_t>(k + kFine + 1)];
    const double d = centre + k * kFineStepS;
    if (std::isnan(s) && d >= lo - 1e-12 && d <= hi + 1e-12) {
      s = score(commands, d);
    }
    return s;  // NaN outside the bounds
  };
  int best_k = 0;
  for (int k = -kFine + 1; k < kFine; ++k) {
    if (fine_score(k) < best_score) {
      best_score = fine_score(k);
      best_k = k;
    }
  }
  best = centre + best_k * kFineStepS;
  // A parabola through the best and its 2 ms neighbours places the minimum between them.
  const double sm = fine_score(best_k - 1);
  const double sp = fine_score(best_k + 1);
  const double curvature = sm - 2.0 * best_score + sp;
  if (std::isfinite(curvature) && curvature > 0.0) {
    best += std::clamp(0.5 * (sm - sp) / curvature, -1.0, 1.0) * kFineStepS;
  }
  if (best_score > kMaxUnexplained * motion_spread_) {
    return false;  // the model does not explain this motion (held, lifted, slipping robot)
  }
  // One measurement of the dead time with its variance, fused with the estimate (a scalar
  // Kalman filter, the true dead time a random walk of drift_s per evaluation).
  double measured_var = 0.0;
  const double n = 3.0 * static_cast<double>(times_.size() - 1);  // residual components
  const bool at_edge = best <= lo + kFineStepS || best >= hi - kFineStepS;
  // Decisively better than the estimate itself (3 inflated standard errors), not a flat
  // score's noise that happened to end at the edge.
  const bool decisive =
    at_edge && score(commands, est) - best_score > 9.0 * kInflation * best_score / n;
  const int side = !decisive ? 0 : best > est ? 1 : -1;
  const bool confirmed = side != 0 && side == edge_side_;
  edge_side_ = side;
  if (side != 0 && !confirmed) {
    return false;  // one window that fits the model badly must not throw the estimate away
  }
  if (confirmed) {
    // Twice in a row the minimum lies beyond the search range: the estimate is off by more
    // than search_s.
    variance_ = std::max(variance_, settings_.search_s * settings_.search_s);
    measured_var = 0.25 * settings_.search_s * settings_.search_s;
  } else if (std::isfinite(curvature) && curvature > 0.0) {
    // S(d) ~ S0 + a (d - d*)^2 near the minimum; the residuals' variance S0 / (3 n) over a
    // gives the variance of d*, inflated for residuals correlated along the window.
    const double a = curvature / (2.0 * kFineStepS * kFineStepS);
    measured_var = std::max(kMinSigmaS * kMinSigmaS, kInflation * best_score / (n * a));
  } else {
    return false;  // flat: no information on the dead time here
  }
  variance_ += settings_.drift_s * settings_.drift_s;
  const double k = variance_ / (variance_ + measured_var);
  variance_ *= 1.0 - k;
  const double next =
    std::clamp(est + k * (best - est), settings_.min_latency_s, settings_.max_latency_s);
  if (next == est) {
    return false;
  }
  model_.latency_s = next;
  ++updates_;
  return true;
}

}  // namespace airpath::control
