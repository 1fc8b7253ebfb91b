// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CONTROL__FOLLOW_CORE_HPP_
#define AIRPATH_CONTROL__FOLLOW_CORE_HPP_

#include <cstdint>
#include <deque>
#include <optional>

#include "airpath_control/controller_core.hpp"
#include "airpath_control/motion_core.hpp"

namespace airpath::control {

/// Position and velocity of a moving target (`map`) from its time-stamped positions: a
/// least-squares line through the samples of the last 'window_s' (noise of 0.2 mm at 120 Hz
/// gives ~1 mm/s of velocity noise over 0.3 s).
class TargetEstimator {
 public:
  explicit TargetEstimator(double window_s = 0.3)
  : window_ns_(static_cast<int64_t>(window_s * 1e9)) {}

  /// A position of the target at 'stamp_ns' (older than the newest: ignored).
  void add(Vec2 position, int64_t stamp_ns);
  void clear() noexcept { samples_.clear(); }
  /// Stamp of the newest sample (nullopt if none).
  std::optional<int64_t> newest_ns() const;

  struct Estimate {
    Vec2 position;  ///< at the requested time (extrapolated along the velocity)
    Vec2 velocity;  ///< m/s
  };
  /// The estimate at 't_ns' (nullopt without samples).
  std::optional<Estimate> at(int64_t t_ns) const;

 private:
  struct Sample {
    int64_t t_ns;
    Vec2 p;
  };
  int64_t window_ns_;
  std::deque<Sample> samples_;
};

/// Parameters of follow mode.
struct FollowParams {
  double standoff_m = 0.5;       ///< distance to keep to the target
  double k_distance_1_s = 1.5;   ///< distance error rate: d' = -k (d - standoff)
  double k_bearing_1_s = 4.0;    ///< bearing error rate: beta' = -k beta
  double min_cos_bearing = 0.3;  ///< floor of cos(beta) in v = (...) / cos(beta)

  /// Throws std::invalid_argument naming the first bad parameter.
  void validate() const;
  Settings settings() const;
};

/// Follows a moving target at a stand-off: with r the distance, beta the bearing of the target
/// in the robot frame and u its velocity (feed-forward), exact input-output linearisation of
///   d' = u . e_r - v cos(beta)           -> v = (u . e_r + k_d (d - standoff)) / cos(beta)
///   beta' = (u . e_n + v sin(beta)) / d - w  -> w = (u . e_n + v sin(beta)) / d + k_b beta
/// (e_r toward the target, e_n its left normal), so both errors decay exponentially.
Twist follow_command(const Pose2& robot, Vec2 target, Vec2 target_velocity,
                     const FollowParams& p);

}  // namespace airpath::control

#endif  // AIRPATH_CONTROL__FOLLOW_CORE_HPP_
