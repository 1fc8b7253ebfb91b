// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_KOBUKI__SIM_CORE_HPP_
#define AIRPATH_KOBUKI__SIM_CORE_HPP_

#include <cstdint>
#include <deque>
#include <random>
#include <span>
#include <vector>

#include "airpath_kobuki/driver_core.hpp"
#include "airpath_kobuki/protocol_core.hpp"

namespace airpath::kobuki {

/// The true state of the simulated robot, in the `map` frame.
struct SimTruth {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;            ///< wrapped to [-pi, pi)
  double v_m_s = 0.0;              ///< forward speed over ground
  double w_rad_s = 0.0;
  double left_wheel_m_s = 0.0;     ///< wheel surface speeds (what the encoders see)
  double right_wheel_m_s = 0.0;
  double distance_m = 0.0;         ///< path length over ground
  double yaw_travel_rad = 0.0;     ///< integrated yaw, not wrapped
};

/// A Kobuki as seen from its serial port, without I/O: commands in, feedback packets out.
///
/// A BaseControl received at t takes effect at t + 'latency_s' + u, u uniform in
/// [-'latency_jitter_s', +'latency_jitter_s'] from the seeded RNG, but never before the previous
/// command's effective time (commands do not overtake each other). Then, per 1 ms sub-step
/// (kobuki.md §2.2, §4, §8, §9):
///  1. the command in force as the firmware reads it: integer wheel speeds with its nominal
///     h = 115 mm (this is what 'commanded_distance_m' and 'commanded_yaw_rad' integrate, in
///     the nominal 230 mm model);
///  2. acceleration limits on (v, w), back into wheel speed commands with the nominal base;
///  3. dead band: a wheel commanded slower than 'dead_band_m_s' gets zero (static friction);
///  4. first-order lag per wheel ('wheel_lag_s'), then saturation at 'max_wheel_m_s': the wheel
///     speeds the encoders count, 11724.4 ticks/m as u16, quantised down to whole ticks;
///  5. ground speed of each wheel = its '*_wheel_scale' x (1 - 'slip_fraction') x wheel speed;
///  6. exact arc integration with the TRUE track 'wheel_base_m' (w = (right - left) / track).
/// With the defaults (scales 1, track 230 mm, no dead band, no jitter) the robot is the nominal
/// model the follower predicts with. The gyro angle integrates 'gyro_scale' x the true rate plus
/// a random-walk bias; its rate readings (inertial and raw samples) add white noise. Requests
/// (version, unique id, gains) are answered in the next feedback packet. The firmware keeps
/// the last command unless 'watchdog_s' > 0.
class SimKobukiCore {
 public:
  struct Config {
    double x_m = 0.0;                 ///< initial pose in map
    double y_m = 0.0;
    double yaw_rad = 0.0;
    double latency_s = 0.1;           ///< command to wheel dead time
    double wheel_lag_s = 0.04;        ///< first-order time constant of each wheel
    double max_wheel_m_s = kMaxSpeedMS;
    AccelerationLimits limits;        ///< on (v, w), as the firmware's PID manages
    double slip_fraction = 0.0;       ///< 0.1: the ground moves 10 % less than the wheels
    double gyro_noise_deg_s = 0.05;   ///< white noise on rate readings, 1 sigma
    double gyro_bias_deg_s = 0.0;     ///< initial rate bias
    double gyro_bias_walk_deg_s_per_sqrt_s = 0.002;  ///< bias random walk
    double gyro_initial_angle_deg = 0.0;  ///< what the robot's angle reads at start
    double watchdog_s = 0.0;          ///< stop if no BaseControl for this long (0: off)
    uint16_t initial_left_ticks = 0;
    uint16_t initial_right_ticks = 0;
    uint16_t initial_timestamp_ms = 0;
    double battery_v = 16.2;
    Version hardware_version{1, 0, 4, false};
    Version firmware_version{1, 2, 0, false};
    UniqueId unique_id{97713968u, 842422349u, 1361404194u};
    uint32_t seed = 1;
    double substep_s = 0.001;
    double latency_jitter_s = 0.0;    ///< dead time spread, s (uniform +-; < latency_s)
    double left_wheel_scale = 1.0;    ///< ground travel of the left wheel / its encoder travel
    double right_wheel_scale = 1.0;   ///< ground travel of the right wheel / its encoder travel
    double wheel_base_m = kWheelBaseM;  ///< true track of the kinematics (firmware: 230 mm)
    double dead_band_m_s = 0.0;       ///< commanded wheel speeds below this do not turn it
    double gyro_scale = 1.0;          ///< gyro reading / true yaw rate
  };

  /// A robot switched on at 'start_ns' (clock time).
  SimKobukiCore(const Config& config, int64_t start_ns);

  /// Bytes from the host received at 'now_ns'; commands are parsed and take effect later.
  void receive(std::span<const uint8_t> bytes, int64_t now_ns);

  /// Advances the model to 'now_ns' and returns the feedback packet for that instant, with
  /// the replies to requests received since the last one.
  std::vector<uint8_t> step(int64_t now_ns);

  /// Advances the model to 'now_ns' without producing a packet.
  void advance(int64_t now_ns);

  const SimTruth& truth() const noexcept { return truth_; }
  /// The command in force (after the dead time).
  const BaseControl& active_command() const noexcept { return active_; }
  /// Integral of the commanded (v, w) after the dead time and before limits, dead band, lag,
  /// saturation, wheel scales, slip and the true track: where the nominal robot would get with
  /// infinite acceleration.
  double commanded_distance_m() const noexcept { return commanded_distance_m_; }
  double commanded_yaw_rad() const noexcept { return commanded_yaw_rad_; }
  /// Time during which a non-zero command was in force, s.
  double commanded_time_s() const noexcept { return commanded_time_s_; }

  const ErrorCounts& counts() const noexcept { return finder_.counts(); }
  uint64_t base_controls() const noexcept { return base_controls_; }
  uint64_t requests() const noexcept { return requests_; }
  uint64_t watchdog_stops() const noexcept { return watchdog_stops_; }
  uint64_t packets_sent() const noexcept { return packets_sent_; }
  const SetControllerGain& gains() const noexcept { return gains_; }
  uint16_t gpo_bits() const noexcept { return gpo_.bits; }

  /// Sensor inputs a test or scenario can set (bits as in BasicSensorData).
  void set_bumper(uint8_t bits) noexcept { bumper_ = bits; }
  void set_wheel_drop(uint8_t bits) noexcept { wheel_drop_ = bits; }
  void set_cliff(uint8_t bits) noexcept { cliff_ = bits; }

 private:
  /// Integrates [t_ns, t_ns + dt_s].
  void substep(double dt_s, int64_t t_ns);
  Feedback build_feedback();

  Config config_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> jitter_;
  PacketFinder finder_;
  std::vector<Command> decoded_;

  struct Pending {
    int64_t effective_ns;
    BaseControl command;
  };
  std::deque<Pending> pending_;
  int64_t last_effective_ns_;      ///< of the last command received
  BaseControl active_;
  int64_t last_command_ns_;
  bool watchdog_tripped_ = false;

  int64_t start_ns_;
  int64_t now_ns_;
  SimTruth truth_;
  AccelerationLimiter limiter_;
  double left_travel_m_ = 0.0;     ///< wheel surface travel, drives the encoders
  double right_travel_m_ = 0.0;
  double gyro_angle_rad_ = 0.0;    ///< the robot's own integrated yaw
  double gyro_bias_rad_s_ = 0.0;
  double commanded_distance_m_ = 0.0;
  double commanded_yaw_rad_ = 0.0;
  double commanded_time_s_ = 0.0;

  uint16_t reply_flags_ = 0;
  bool reply_gains_ = false;
  SetControllerGain gains_;
  GeneralPurposeOutput gpo_;
  uint8_t gyro_frame_ = 0;
  uint8_t bumper_ = 0, wheel_drop_ = 0, cliff_ = 0;

  uint64_t base_controls_ = 0;
  uint64_t requests_ = 0;
  uint64_t watchdog_stops_ = 0;
  uint64_t packets_sent_ = 0;
};

}  // namespace airpath::kobuki

#endif  // AIRPATH_KOBUKI__SIM_CORE_HPP_
