// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CONTROL__LATENCY_CORE_HPP_
#define AIRPATH_CONTROL__LATENCY_CORE_HPP_

#include <cstdint>
#include <deque>
#include <vector>

#include "airpath_control/motion_core.hpp"

namespace airpath::control {

/// Bounds and pace of the online dead-time estimate.
struct LatencyEstimatorSettings {
  double min_latency_s = 0.02;  ///< the estimate stays within [min, max]
  double max_latency_s = 0.5;
  double window_s = 1.0;        ///< measured poses replayed per evaluation
  double period_s = 0.2;        ///< one evaluation per period of pose time
  double search_s = 0.04;       ///< candidates within +- this of the estimate
  /// How far the true dead time may drift per evaluation (1 sigma of a random walk): the
  /// larger, the faster a drift is followed and the noisier the estimate.
  double drift_s = 0.0002;
  /// The commands in the window must vary by this much in v (or in w, below) to excite: at a
  /// constant speed every dead time predicts the same motion.
  double excite_v_m_s = 0.02;
  double excite_w_rad_s = 0.1;

  /// Throws std::invalid_argument naming the first bad setting.
  void validate() const;
  /// Seconds of command history the estimator needs the predictor to keep, for wheel lag
  /// 'lag_s'.
  double history_needed_s(double lag_s) const noexcept;
};

/// Estimates the actuator dead time online from the commands sent (a MotionPredictor's history)
/// and the measured poses: every period_s of pose time, for candidate dead times around the
/// estimate (a coarse grid of 8 ms over +-search_s, then 2 ms around the best, refined by a
/// parabola), the commands are replayed through the ActuatorModel from the measured pose
/// window_s back, and the predicted poses are scored against the measured ones as motion
/// increments (the mean residual, a constant offset of the start pose, is removed; headings
/// count as wheel travel, times the half wheelbase). The best candidate is one measurement,
/// with a variance from the score's curvature around it (a flat score says little); a scalar
/// Kalman filter (the truth a random walk of drift_s per evaluation) fuses it into the
/// estimate. A best candidate decisively at the same edge of the search range twice in a row
/// means the estimate is off by more: its variance is reset, so an uncalibrated robot is
/// learnt in a few evaluations. The
/// estimate moves only while the commands excite (they vary by excite_v_m_s or excite_w_rad_s)
/// and the best replay explains the measured motion (residual below a tenth of the motion's
/// spread: a held or lifted robot teaches nothing). The wheel lag keeps its configured value
/// (on smooth, acceleration-limited commands a first-order lag looks like more dead time).
class LatencyEstimator {
 public:
  /// Starts from 'initial' (latency_s clamped into the bounds); throws std::invalid_argument if
  /// 'settings' do not validate.
  LatencyEstimator(const ActuatorModel& initial, const LatencyEstimatorSettings& settings);

  /// A measured pose (mocap based) at 'stamp_ns'.
  void add_pose(const Pose2& pose, int64_t stamp_ns);
  /// Evaluates once per period with the commands in 'commands'; returns whether the estimate
  /// changed.
  bool update(const MotionPredictor& commands);

  /// The actuator model with the current estimate.
  const ActuatorModel& model() const noexcept { return model_; }
  double latency_s() const noexcept { return model_.latency_s; }
  double lag_s() const noexcept { return model_.lag_s; }
  /// Evaluations that moved the estimate, and all evaluations run (for tests and logs).
  uint64_t updates() const noexcept { return updates_; }
  uint64_t evaluations() const noexcept { return evaluations_; }

 private:
  struct Sample {
    int64_t t_ns;
    Pose2 pose;  ///< heading unwrapped along the buffer
  };
  /// Score of dead time 'latency_s' over the current window (lower is better).
  double score(const MotionPredictor& commands, double latency_s);

  LatencyEstimatorSettings settings_;
  ActuatorModel model_;
  std::deque<Sample> poses_;
  int64_t last_eval_ns_ = -1;
  uint64_t updates_ = 0;
  uint64_t evaluations_ = 0;
  // Buffers of one evaluation (kept to avoid allocating on every tick).
  std::vector<int64_t> times_;
  std::vector<Pose2> measured_;
  std::vector<Pose2> predicted_;
  double motion_spread_ = 0.0;
  double variance_ = 0.0;  ///< of the estimate, s^2
  int edge_side_ = 0;      ///< the last evaluation's best was at this edge of the range (+-1)
};

}  // namespace airpath::control

#endif  // AIRPATH_CONTROL__LATENCY_CORE_HPP_
