// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_KOBUKI__ODOMETRY_CORE_HPP_
#define AIRPATH_KOBUKI__ODOMETRY_CORE_HPP_

#include <cstdint>
#include <optional>

#include "airpath_kobuki/protocol_core.hpp"

namespace airpath::kobuki {

/// The odometry estimate in the `odom` frame (origin: where the driver started).
struct OdometryEstimate {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;           ///< gyro heading (default) or integrated from the encoders
  double v_m_s = 0.0;             ///< forward speed from the encoders
  double w_rad_s = 0.0;           ///< gyro rate (default) or from the encoders
  double left_wheel_m_s = 0.0;
  double right_wheel_m_s = 0.0;
  double gyro_heading_rad = 0.0;  ///< gyro angle turned since the start / gyro_scale, wrapped
  double gyro_rate_rad_s = 0.0;   ///< gyro rate reading / gyro_scale
  double distance_m = 0.0;        ///< path length driven (sum of |ds|)
  uint64_t updates = 0;           ///< samples integrated (the first one after start only primes)
};

/// Wheel odometry of a differential drive from u16 encoder counts and the firmware's ms stamp,
/// with the heading from the robot's gyro, as kobuki_core and kobuki_ros do it (kobuki.md §4):
/// Δticks = (int16)(curr - last), so the u16 wrap works in both directions for |Δ| < 32768;
/// dt from the firmware stamp; the gyro offset is the first reading. The position uses the
/// mid-point heading of each step (exact for arcs to second order), where kobuki_ros projects
/// along the previous heading.
///
/// Calibration constants, with the meaning of SimKobukiCore's parameters of the same names so
/// that estimates can be written straight into them: the travel of a wheel is its
/// '*_wheel_scale' x its encoder travel; the gyro reads 'gyro_scale' x the true yaw rate, so
/// heading increments and rates are divided by it. The defaults (1) are the nominal model.
class OdometryCore {
 public:
  struct Config {
    double wheel_base_m = kWheelBaseM;
    double tick_to_m = kTickToM;
    /// Heading and yaw rate from the gyro (true), or from the encoder difference.
    bool use_gyro_heading = true;
    double left_wheel_scale = 1.0;   ///< left wheel ground travel / encoder travel
    double right_wheel_scale = 1.0;  ///< right wheel ground travel / encoder travel
    double gyro_scale = 1.0;         ///< gyro reading / true yaw rate
  };

  OdometryCore() : OdometryCore(Config{}) {}
  explicit OdometryCore(const Config& config) : config_(config) {}

  /// Integrates one BasicSensorData (and the Inertial of the same packet, when present).
  const OdometryEstimate& update(const BasicSensorData& basic,
                                 const std::optional<Inertial>& inertial);

  /// After a reconnect: the next sample only primes encoders, stamp and gyro offset again, so
  /// the pose continues without a jump (the robot may have been power-cycled meanwhile).
  void restart() noexcept { primed_ = false; }

  /// Moves the origin back to the current pose: pose (0, 0, 0); the next gyro reading becomes
  /// the new offset.
  void reset() noexcept;

  const OdometryEstimate& estimate() const noexcept { return estimate_; }
  const Config& config() const noexcept { return config_; }

 private:
  Config config_;
  OdometryEstimate estimate_;
  bool primed_ = false;
  bool gyro_primed_ = false;
  uint16_t last_left_ = 0;
  uint16_t last_right_ = 0;
  uint16_t last_stamp_ms_ = 0;
  double gyro_offset_rad_ = 0.0;
  double last_gyro_raw_rad_ = 0.0;
  double gyro_turned_rad_ = 0.0;  ///< raw angle turned since the offset was taken, unwrapped
};

/// Wraps 'a' to [-pi, pi).
double wrap_angle(double a) noexcept;

/// Signed difference 'now' - 'before' of two u16 encoder counters that may have wrapped either
/// way (exact for |difference| < 32768).
int tick_delta(uint16_t now, uint16_t before) noexcept;

}  // namespace airpath::kobuki

#endif  // AIRPATH_KOBUKI__ODOMETRY_CORE_HPP_
