// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_KOBUKI__DRIVER_CORE_HPP_
#define AIRPATH_KOBUKI__DRIVER_CORE_HPP_

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "airpath_kobuki/odometry_core.hpp"
#include "airpath_kobuki/protocol_core.hpp"

namespace airpath::kobuki {

/// A body velocity in base_link.
struct Velocity {
  double v_m_s = 0.0;    ///< forward
  double w_rad_s = 0.0;  ///< counter-clockwise
  bool operator==(const Velocity&) const = default;
};

/// Acceleration limits; 0 switches a limit off.
struct AccelerationLimits {
  double linear_accel_m_s2 = 0.5;     ///< speeding up
  double linear_decel_m_s2 = 0.6;     ///< braking
  double angular_accel_rad_s2 = 3.5;
  double angular_decel_rad_s2 = 4.2;
};

/// Rate limiter on (v, w), one axis at a time.
///
/// The defaults are the limits kobuki_core's AccelerationLimiter actually applies (+0.5/-0.6
/// m/s², +3.5/-4.2 rad/s², kobuki.md §4). kobuki_core reads "deceleration" as a signed decrease
/// whatever the direction; here it means a decrease of |v|, so reversing brakes as hard as
/// driving forward does.
class AccelerationLimiter {
 public:
  explicit AccelerationLimiter(const AccelerationLimits& limits = {}) : limits_(limits) {}

  /// Moves the output toward 'target' by at most the limits times 'dt_s'; returns it.
  Velocity step(const Velocity& target, double dt_s) noexcept;
  /// Sets the output (e.g. to zero: the robot is at rest after a reconnect).
  void reset(const Velocity& current = {}) noexcept { current_ = current; }
  const Velocity& current() const noexcept { return current_; }

 private:
  AccelerationLimits limits_;
  Velocity current_;
};

/// Limits one axis: 'current' toward 'target' by at most accel (|x| growing) or decel (|x|
/// shrinking, or the sign changing) times 'dt'. A limit of 0 is no limit.
double limit_axis(double current, double target, double accel, double decel, double dt) noexcept;

/// Retry delays that double from 'initial_s' up to 'max_s'.
class Backoff {
 public:
  Backoff(double initial_s, double max_s) : initial_s_(initial_s), max_s_(max_s) {}
  /// The delay before the next attempt; each call doubles the following one.
  double next_delay_s() noexcept;
  void reset() noexcept { attempts_ = 0; }
  uint32_t attempts() const noexcept { return attempts_; }

 private:
  double initial_s_;
  double max_s_;
  uint32_t attempts_ = 0;
};

/// The Kobuki driver without I/O or DDS: the component feeds it received bytes, velocity
/// commands and the clock, and writes the bytes it returns to the device.
///
/// Command streaming as kobuki_core does it: one BaseControl after every feedback packet
/// (50 Hz), and, unlike kobuki_core, also at once when a fresh command arrives (optional), so
/// a command does not wait up to 20 ms for the next packet. The target becomes zero when no
/// fresh command came within 'cmd_timeout_s' (the robot firmware holds the last command, with
/// no documented watchdog), and is always clamped to the speed limits (keeping the curvature)
/// and acceleration-limited. Nothing but zero is sent until the firmware version has been
/// checked, while the stream is stale, or while a safety input blocks motion.
class DriverCore {
 public:
  struct Config {
    double cmd_timeout_s = 0.2;
    bool send_on_command = true;
    double max_v_m_s = kMaxSpeedMS;
    double max_w_rad_s = kMaxYawRateRadS;
    AccelerationLimits limits;
    /// No valid feedback packet for this long: the stream is stale (kobuki_core: 100 ms).
    double stream_timeout_s = 0.2;
    /// Re-send the version request this often until it is answered.
    double request_retry_s = 0.5;
    /// Refuse to drive unless the firmware major version is this (0: accept any). kobuki_core
    /// shuts down unless it is 1 (kobuki.md §3).
    uint32_t require_firmware_major = 1;
    /// While a bumper or cliff sensor fires, refuse forward motion (reversing stays allowed).
    bool block_forward_on_bumper_or_cliff = true;
    /// While a wheel is dropped (robot lifted), refuse all motion.
    bool stop_on_wheel_drop = true;
    OdometryCore::Config odometry;
    /// Send what makes the ground move as commanded on the calibrated robot: the odometry's
    /// wheel scales and track say how far each wheel carries the robot, and the firmware turns
    /// them as its nominal 230 mm base says (kobuki.md §2.2). With the nominal constants the
    /// commands are sent as they are.
    bool compensate_commands = true;
  };

  /// What the link is doing.
  enum class Link {
    kDisconnected,  ///< no device open
    kWaiting,       ///< device open, no valid feedback yet or the stream went stale
    kAlive,         ///< feedback arriving
  };

  explicit DriverCore(const Config& config);

  /// The device was opened at 'now_ns': resets framing, limiter and odometry continuity and
  /// returns the bytes to write (a zero command, then the version and unique id request).
  std::vector<uint8_t> connect(int64_t now_ns);

  /// The device is gone ('reason' says why).
  void disconnect(const std::string& reason);

  /// Received bytes. For every valid feedback packet: updates state and odometry, calls
  /// 'on_feedback(feedback)' and appends the command packet (and any pending request) to 'tx'.
  void receive(std::span<const uint8_t> bytes, int64_t now_ns, std::vector<uint8_t>& tx,
               const std::function<void(const Feedback&)>& on_feedback);

  /// A velocity command from the bus. Returns false (and ignores it) if it is not finite.
  /// With 'send_on_command' and a live link, appends a command packet to 'tx' at once.
  bool command(const Velocity& target, int64_t now_ns, std::vector<uint8_t>& tx);

  /// Periodic check at 'now_ns': marks a stale stream (appending one zero command to 'tx', in
  /// case only the robot's transmit side failed). Returns true if the link state changed.
  bool check(int64_t now_ns, std::vector<uint8_t>& tx);

  /// Bytes that stop the robot (a zero BaseControl), for deactivation.
  static std::vector<uint8_t> stop_packet();

  Link link() const noexcept { return link_; }
  bool alive() const noexcept { return link_ == Link::kAlive; }
  /// Seconds since the last valid feedback packet (infinity if none).
  double silence_s(int64_t now_ns) const noexcept;
  /// Empty when all is well; otherwise what is wrong (disconnected, stale, firmware, safety).
  const std::string& fault() const noexcept { return fault_; }
  /// Whether the firmware version was received and accepted.
  bool firmware_ok() const noexcept { return firmware_ok_; }

  const std::optional<BasicSensorData>& basic() const noexcept { return basic_; }
  const std::optional<Version>& hardware_version() const noexcept { return hardware_; }
  const std::optional<Version>& firmware_version() const noexcept { return firmware_; }
  const std::optional<UniqueId>& unique_id() const noexcept { return udid_; }
  const OdometryEstimate& odometry() const noexcept { return odometry_.estimate(); }
  /// The velocity last sent, after timeout, clamping and limits.
  const Velocity& last_sent() const noexcept { return limiter_.current(); }
  /// The last BaseControl sent.
  const BaseControl& last_base_control() const noexcept { return last_bc_; }
  const ErrorCounts& counts() const noexcept { return finder_.counts(); }

  uint64_t commands_sent() const noexcept { return commands_sent_; }
  uint64_t command_timeouts() const noexcept { return command_timeouts_; }
  uint64_t rejected_commands() const noexcept { return rejected_commands_; }
  uint64_t stale_events() const noexcept { return stale_events_; }
  uint64_t connects() const noexcept { return connects_; }

 private:
  /// The velocity to send now: target or zero, clamped, gated, limited.
  Velocity shape(int64_t now_ns);
  /// 'v' as the firmware must be asked for it so that the ground moves as 'v' says (see
  /// Config::compensate_commands).
  Velocity compensate(const Velocity& v) const;
  void append_command(int64_t now_ns, std::vector<uint8_t>& tx);
  void update_fault();
  void handle_packet(std::span<const uint8_t> payload, int64_t now_ns, std::vector<uint8_t>& tx,
                     const std::function<void(const Feedback&)>& on_feedback);

  Config config_;
  PacketFinder finder_;
  OdometryCore odometry_;
  AccelerationLimiter limiter_;
  Link link_ = Link::kDisconnected;
  std::string disconnect_reason_ = "not connected yet";
  std::string fault_;
  std::string firmware_fault_;
  std::string safety_fault_;

  Velocity target_;
  int64_t target_ns_ = 0;
  bool have_target_ = false;
  bool timed_out_ = true;
  int64_t last_send_ns_ = -1;
  int64_t last_packet_ns_ = -1;
  int64_t last_request_ns_ = -1;
  BaseControl last_bc_;

  std::optional<BasicSensorData> basic_;
  std::optional<Version> hardware_;
  std::optional<Version> firmware_;
  std::optional<UniqueId> udid_;
  bool firmware_ok_ = false;
  bool udid_pending_ = true;
  uint32_t requests_ = 0;

  uint64_t commands_sent_ = 0;
  uint64_t command_timeouts_ = 0;
  uint64_t rejected_commands_ = 0;
  uint64_t stale_events_ = 0;
  uint64_t connects_ = 0;
};

const char* to_string(DriverCore::Link link) noexcept;

/// 0.2 -> "0.2" (shortest %g text), for messages.
std::string seconds_text(double s);

}  // namespace airpath::kobuki

#endif  // AIRPATH_KOBUKI__DRIVER_CORE_HPP_
