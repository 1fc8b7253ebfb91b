// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CONTROL__MOTION_CORE_HPP_
#define AIRPATH_CONTROL__MOTION_CORE_HPP_

#include <cstdint>
#include <deque>
#include <optional>
#include <span>

#include "airpath_kobuki/driver_core.hpp"
#include "airpath_kobuki/protocol_core.hpp"

namespace airpath::control {

/// A robot pose in the `map` frame (base_link origin, heading of its x axis).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

/// A body velocity command in base_link.
struct Twist {
  double v_m_s = 0.0;    ///< forward
  double w_rad_s = 0.0;  ///< counter-clockwise
  bool operator==(const Twist&) const = default;
};

/// Wraps 'a' to (-pi, pi].
double wrap_angle(double a) noexcept;

/// The Kobuki's limits (kobuki.md §4; firmware acceleration limits as in airpath_kobuki's
/// AccelerationLimits: +0.5/-0.6 m/s^2, +3.5/-4.2 rad/s^2).
struct MotionLimits {
  double v_max_m_s = kobuki::kMaxSpeedMS;        ///< 0.7 m/s
  double w_max_rad_s = kobuki::kMaxYawRateRadS;  ///< pi rad/s
  /// Largest wheel surface speed, |v| + |w| h <= this (the firmware saturates each wheel).
  double wheel_max_m_s = kobuki::kMaxSpeedMS;
  double half_wheelbase_m = 0.115;               ///< h, as the firmware computes (kobuki.md §2.2)
  kobuki::AccelerationLimits accel;

  /// Throws std::invalid_argument naming the first non-positive or non-finite limit.
  void validate() const;
};

/// Scales 'v' and 'w' by one factor so that both speed limits and the wheel limit hold; the
/// curvature w / v is kept. Non-finite input gives zero.
Twist clamp_speed(const Twist& t, const MotionLimits& limits) noexcept;

/// Speed and acceleration limits on the commands at the tick rate: clamp_speed(), then each axis
/// moves toward the target by at most its acceleration limit times the tick (as the firmware's
/// limiter does, so that a limited command is passed through the base unchanged).
class CommandLimiter {
 public:
  explicit CommandLimiter(const MotionLimits& limits = {}) : limits_(limits) {}
  /// The command to send 'dt_s' after the previous one.
  Twist step(const Twist& target, double dt_s) noexcept;
  /// Sets the output (zero after a stop: the base ramps down by itself).
  void reset(const Twist& current = {}) noexcept { current_ = current; }
  const Twist& current() const noexcept { return current_; }
  const MotionLimits& limits() const noexcept { return limits_; }

 private:
  MotionLimits limits_;
  Twist current_;
};

/// How commands reach the ground: dead time, then the firmware's acceleration limits, then a
/// first-order lag of the wheels (SimKobukiCore's documented defaults, kobuki.md §8).
struct ActuatorModel {
  double latency_s = 0.1;   ///< command to wheel dead time
  double lag_s = 0.04;      ///< wheel time constant (0: none)
  kobuki::AccelerationLimits accel;
  /// Model the driver's own acceleration limiter before the dead time as well (airpath_kobuki
  /// DriverCore limits what it sends, the firmware limits again).
  bool driver_limiter = true;
  double step_s = 0.002;    ///< integration step
};

/// Predicts the pose forward from the commands already sent (a command history), through the
/// actuator model: the pose measured at 'from' plus the motion the history makes after 'from'.
class MotionPredictor {
 public:
  explicit MotionPredictor(const ActuatorModel& model = {}, double history_s = 1.0);

  /// The command sent at 't_ns' (held until the next one).
  void record(int64_t t_ns, const Twist& command);
  /// Forgets the history (the robot is taken to be at rest).
  void clear() noexcept { history_.clear(); }

  /// Where the robot seen at 'pose' at 'from_ns' is at 'to_ns'.
  Pose2 predict(const Pose2& pose, int64_t from_ns, int64_t to_ns) const;
  /// Where it comes to rest if zero is commanded from 'now_ns' on.
  Pose2 stopping_pose(const Pose2& pose, int64_t from_ns, int64_t now_ns) const;
  /// Whether the commands sent up to 't_ns' have brought the robot to rest by then.
  bool at_rest(int64_t t_ns) const;
  /// The modelled ground velocity at 't_ns' (for tests and logs).
  Twist velocity_at(int64_t t_ns) const;
  /// Replays the history through 'model' instead of model(): where the robot seen at 'pose' at
  /// 'from_ns' is at each of 'times_ns' (ascending, after 'from_ns'), into 'out' (same size;
  /// headings not wrapped, so that increments stay continuous). Each command takes effect
  /// exactly model.latency_s after it was sent (predict() switches at its 2 ms steps, on
  /// average a millisecond later). LatencyEstimator scores candidate dead times with it.
  void replay(const ActuatorModel& model, const Pose2& pose, int64_t from_ns,
              std::span<const int64_t> times_ns, std::span<Pose2> out) const;
  /// How much the commands in force during [from_ns, to_ns] vary: max - min of v and of w.
  Twist command_spread(int64_t from_ns, int64_t to_ns) const;
  /// Time of the oldest command kept (nullopt: none).
  std::optional<int64_t> oldest_ns() const;

  const ActuatorModel& model() const noexcept { return model_; }
  /// Predicts with 'model' from now on (an online estimate of the dead time); the history stays.
  void set_model(const ActuatorModel& model) noexcept { model_ = model; }

 private:
  struct Entry {
    int64_t t_ns;
    Twist command;
  };
  /// The command the wheels get at 't_ns' (sent before t - latency), zero before the history,
  /// or zero from 'zero_from_ns' on.
  Twist effective(const ActuatorModel& model, int64_t t_ns, int64_t zero_from_ns) const;
  /// Integrates 'model' from 'from_ns' to 'to_ns' (or to rest when 'to_rest'); returns the
  /// pose, and the poses at 'sample_ns' (ascending, within (from_ns, to_ns]) in 'samples'.
  Pose2 run(const ActuatorModel& model, const Pose2& pose, int64_t from_ns, int64_t to_ns,
            int64_t zero_from_ns, bool to_rest, Twist* velocity,
            std::span<const int64_t> sample_ns = {}, Pose2* samples = nullptr) const;

  ActuatorModel model_;
  int64_t history_ns_;
  std::deque<Entry> history_;
};

}  // namespace airpath::control

#endif  // AIRPATH_CONTROL__MOTION_CORE_HPP_
