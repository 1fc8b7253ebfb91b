// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_kobuki/driver_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace airpath::kobuki {
namespace {

void append(std::vector<uint8_t>& tx, const std::vector<uint8_t>& packet) {
  tx.insert(tx.end(), packet.begin(), packet.end());
}

}  // namespace

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

double limit_axis(double current, double target, double accel, double decel,
                  double dt) noexcept {
  const double delta = target - current;
  // Braking: the magnitude shrinks, or the sign changes (braking to zero first).
  const bool braking = std::abs(target) < std::abs(current) || target * current < 0.0;
  const double limit = braking ? decel : accel;
  if (limit <= 0.0) {
    return target;
  }
  const double max_step = limit * std::max(dt, 0.0);
  return current + std::clamp(delta, -max_step, max_step);
}

Velocity AccelerationLimiter::step(const Velocity& target, double dt_s) noexcept {
  current_.v_m_s = limit_axis(current_.v_m_s, target.v_m_s, limits_.linear_accel_m_s2,
                              limits_.linear_decel_m_s2, dt_s);
  current_.w_rad_s = limit_axis(current_.w_rad_s, target.w_rad_s, limits_.angular_accel_rad_s2,
                                limits_.angular_decel_rad_s2, dt_s);
  return current_;
}

double Backoff::next_delay_s() noexcept {
  const double delay = initial_s_ * std::pow(2.0, std::min<uint32_t>(attempts_, 30));
  ++attempts_;
  return std::min(delay, max_s_);
}

const char* to_string(DriverCore::Link link) noexcept {
  switch (link) {
    case DriverCore::Link::kDisconnected: return "disconnected";
    case DriverCore::Link::kWaiting: return "waiting";
    case DriverCore::Link::kAlive: return "alive";
  }
  return "?";
}

DriverCore::DriverCore(const Config& config)
: config_(config), odometry_(config.odometry), limiter_(config.limits) {
  update_fault();
}

std::vector<uint8_t> DriverCore::connect(int64_t now_ns) {
  finder_.reset();
  odometry_.restart();
  limiter_.reset();
  link_ = Link::kWaiting;
  last_packet_ns_ = -1;
  last_send_ns_ = -1;
  // Another robot (or another firmware) may be on the port now: check again.
  firmware_ok_ = false;
  firmware_fault_.clear();
  safety_fault_.clear();
  udid_pending_ = true;
  last_request_ns_ = now_ns;
  requests_ = 1;
  ++connects_;
  update_fault();
  // Zero first: the firmware keeps the last command it got, with no documented timeout
  // (kobuki.md "Command watchdogs"), e.g. from a driver that was killed or unplugged mid-path.
  std::vector<uint8_t> tx = stop_packet();
  append(tx, encode_command(RequestExtra{}));
  return tx;
}

void DriverCore::disconnect(const std::string& reason) {
  link_ = Link::kDisconnected;
  disconnect_reason_ = reason;
  limiter_.reset();
  update_fault();
}

void DriverCore::receive(std::span<const uint8_t> bytes, int64_t now_ns,
                         std::vector<uint8_t>& tx,
                         const std::function<void(const Feedback&)>& on_feedback) {
  if (link_ == Link::kDisconnected) {
    return;
  }
  finder_.feed(bytes, [&](std::span<const uint8_t> payload) {
    handle_packet(payload, now_ns, tx, on_feedback);
  });
}

void DriverCore::handle_packet(std::span<const uint8_t> payload, int64_t now_ns,
                               std::vector<uint8_t>& tx,
                               const std::function<void(const Feedback&)>& on_feedback) {
  Feedback fb;
  decode_feedback(payload, fb, finder_.counts());
  if (fb.hardware_version) {
    hardware_ = fb.hardware_version;
  }
  if (fb.unique_id) {
    udid_ = fb.unique_id;
    udid_pending_ = false;
  }
  if (fb.firmware_version) {
    firmware_ = fb.firmware_version;
    const uint32_t required = config_.require_firmware_major;
    if (required != 0 && firmware_->major != required) {
      firmware_ok_ = false;
      firmware_fault_ = "firmware " + firmware_->to_string() + " is not supported (major version " +
                        std::to_string(required) + " required, as kobuki_core does): update the "
                        "robot's firmware or set require_firmware_major: 0";
    } else {
      firmware_ok_ = true;
      firmware_fault_.clear();
    }
  }
  if (fb.basic) {
    basic_ = fb.basic;
    odometry_.update(*fb.basic, fb.inertial);
    last_packet_ns_ = now_ns;
    link_ = Link::kAlive;
    safety_fault_.clear();
    if (config_.stop_on_wheel_drop && fb.basic->wheel_drop != 0) {
      safety_fault_ = "wheel drop (robot lifted?): motion refused";
    } else if (config_.block_forward_on_bumper_or_cliff &&
               (fb.basic->bumper != 0 || fb.basic->cliff != 0)) {
      safety_fault_ = fb.basic->bumper != 0 ? "bumper pressed: forward motion refused"
                                             : "cliff detected: forward motion refused";
    }
  }
  update_fault();
  if (on_feedback) {
    on_feedback(fb);
  }
  if (!fb.basic) {
    return;
  }
  append_command(now_ns, tx);
  // Ask again until the versions come back (a reply can be lost with its packet).
  // Old firmware may never send the unique id: give up on it after a few tries.
  constexpr uint32_t kMaxUdidRequests = 5;
  const bool pending = firmware_fault_.empty() &&
                       (!firmware_ok_ || (udid_pending_ && requests_ < kMaxUdidRequests));
  if (pending && static_cast<double>(now_ns - last_request_ns_) * 1e-9 >= config_.request_retry_s) {
    append(tx, encode_command(RequestExtra{}));
    last_request_ns_ = now_ns;
    ++requests_;
  }
}

bool DriverCore::command(const Velocity& target, int64_t now_ns, std::vector<uint8_t>& tx) {
  if (!std::isfinite(target.v_m_s) || !std::isfinite(target.w_rad_s)) {
    ++rejected_commands_;
    return false;
  }
  target_ = target;
  target_ns_ = now_ns;
  have_target_ = true;
  timed_out_ = false;
  if (config_.send_on_command && link_ == Link::kAlive) {
    append_command(now_ns, tx);
  }
  return true;
}

bool DriverCore::check(int64_t now_ns, std::vector<uint8_t>& tx) {
  if (link_ != Link::kAlive || silence_s(now_ns) <= config_.stream_timeout_s) {
    return false;
  }
  link_ = Link::kWaiting;
  ++stale_events_;
  limiter_.reset();
  last_bc_ = {};
  append(tx, stop_packet());
  update_fault();
  return true;
}

std::vector<uint8_t> DriverCore::stop_packet() { return encode_command(BaseControl{}); }

double DriverCore::silence_s(int64_t now_ns) const noexcept {
  if (last_packet_ns_ < 0) {
    return std::numeric_limits<double>::infinity();
  }
  return static_cast<double>(now_ns - last_packet_ns_) * 1e-9;
}

Velocity DriverCore::shape(int64_t now_ns) {
  const bool fresh = have_target_ && static_cast<double>(now_ns - target_ns_) * 1e-9 <=
                                       config_.cmd_timeout_s;
  if (!fresh && have_target_ && !timed_out_) {
    ++command_timeouts_;
    timed_out_ = true;
  }
  Velocity t = fresh ? target_ : Velocity{};
  // Clamp to the speed limits with one factor, so the commanded curvature is kept.
  const double scale = std::max({std::abs(t.v_m_s) / config_.max_v_m_s,
                                 std::abs(t.w_rad_s) / config_.max_w_rad_s, 1.0});
  t.v_m_s /= scale;
  t.w_rad_s /= scale;

  const double dt = last_send_ns_ < 0 ? 0.02
                                      : std::min(static_cast<double>(now_ns - last_send_ns_) * 1e-9,
                                                 0.1);
  last_send_ns_ = now_ns;
  // Safety stops act at once, without the deceleration ramp.
  const bool wheel_drop = config_.stop_on_wheel_drop && basic_ && basic_->wheel_drop != 0;
  if (!firmware_ok_ || wheel_drop) {
    limiter_.reset();
    return limiter_.current();
  }
  if (config_.block_forward_on_bumper_or_cliff && basic_ &&
      (basic_->bumper != 0 || basic_->cliff != 0)) {
    t.v_m_s = std::min(t.v_m_s, 0.0);
    Velocity now = limiter_.current();
    now.v_m_s = std::min(now.v_m_s, 0.0);
    limiter_.reset(now);
  }
  return limiter_.step(t, dt);
}

Velocity DriverCore::compensate(const Velocity& v) const {
  const OdometryCore::Config& o = config_.odometry;
  if (!config_.compensate_commands ||
      (o.left_wheel_scale == 1.0 && o.right_wheel_scale == 1.0 && o.wheel_base_m == kWheelBaseM)) {
    return v;
  }
  // The ground speeds of the wheels 'v' needs over the true track, then what each wheel must
  // turn for them, then the (v, w) the firmware turns the wheels so for with its nominal base.
  const double left = (v.v_m_s - 0.5 * o.wheel_base_m * v.w_rad_s) / o.left_wheel_scale;
  const double right = (v.v_m_s + 0.5 * o.wheel_base_m * v.w_rad_s) / o.right_wheel_scale;
  return {0.5 * (left + right), (right - left) / kWheelBaseM};
}

void DriverCore::append_command(int64_t now_ns, std::vector<uint8_t>& tx) {
  const Velocity v = compensate(shape(now_ns));
  last_bc_ = base_control_from_velocity(v.v_m_s, v.w_rad_s);
  append(tx, encode_command(last_bc_));
  ++commands_sent_;
}

void DriverCore::update_fault() {
  switch (link_) {
    case Link::kDisconnected:
      fault_ = "disconnected: " + disconnect_reason_;
      return;
    case Link::kWaiting:
      fault_ = last_packet_ns_ < 0
                 ? "device open, no feedback yet (is the robot switched on?)"
                 : "no feedback for more than " + seconds_text(config_.stream_timeout_s) +
                     " s: robot stopped";
      return;
    case Link::kAlive:
      break;
  }
  if (!firmware_fault_.empty()) {
    fault_ = firmware_fault_;
  } else if (!firmware_ok_) {
    fault_ = "waiting for the firmware version";
  } else {
    fault_ = safety_fault_;
  }
}

}  // namespace airpath::kobuki
