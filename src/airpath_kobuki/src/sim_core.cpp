// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_kobuki/sim_core.hpp"

#include <algorithm>
#include <cmath>

#include "airpath_kobuki/odometry_core.hpp"

namespace airpath::kobuki {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToCdeg = 18000.0 / kPi;

int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

int16_t saturate16(double x) {
  return static_cast<int16_t>(std::lround(std::clamp(x, -32768.0, 32767.0)));
}

/// Wheel travel to a u16 encoder count (quantised down to whole ticks, wrapping).
uint16_t ticks(uint16_t initial, double travel_m) {
  const auto whole = static_cast<int64_t>(std::floor(travel_m * kTicksPerM));
  return static_cast<uint16_t>(static_cast<int64_t>(initial) + whole);
}

}  // namespace

SimKobukiCore::SimKobukiCore(const Config& config, int64_t start_ns)
: config_(config),
  rng_(config.seed),
  jitter_(-config.latency_jitter_s, config.latency_jitter_s),
  last_effective_ns_(start_ns),
  last_command_ns_(start_ns),
  start_ns_(start_ns),
  now_ns_(start_ns),
  limiter_(config.limits) {
  truth_.x_m = config.x_m;
  truth_.y_m = config.y_m;
  truth_.yaw_rad = wrap_angle(config.yaw_rad);
  gyro_angle_rad_ = config.gyro_initial_angle_deg * kDegToRad;
  gyro_bias_rad_s_ = config.gyro_bias_deg_s * kDegToRad;
}

void SimKobukiCore::receive(std::span<const uint8_t> bytes, int64_t now_ns) {
  finder_.feed(bytes, [&](std::span<const uint8_t> payload) {
    decoded_.clear();
    // A bad sub-payload is skipped and counted; the firmware acts on the good ones.
    decode_commands(payload, decoded_, finder_.counts());
    for (const Command& c : decoded_) {
      if (const auto* bc = std::get_if<BaseControl>(&c)) {
        // No draw without jitter, so the gyro noise sequence of a seed stays as it was.
        const double dead_s =
          config_.latency_s + (config_.latency_jitter_s > 0.0 ? jitter_(rng_) : 0.0);
        last_effective_ns_ = std::max(now_ns + to_ns(dead_s), last_effective_ns_);
        pending_.push_back({last_effective_ns_, *bc});
        last_command_ns_ = now_ns;
        watchdog_tripped_ = false;
        ++base_controls_;
      } else if (const auto* re = std::get_if<RequestExtra>(&c)) {
        reply_flags_ |= re->flags;
        ++requests_;
      } else if (std::holds_alternative<GetControllerGain>(c)) {
        reply_gains_ = true;
        ++requests_;
      } else if (const auto* sg = std::get_if<SetControllerGain>(&c)) {
        gains_ = sg->type == 0 ? SetControllerGain{} : *sg;
      } else if (const auto* gpo = std::get_if<GeneralPurposeOutput>(&c)) {
        gpo_ = *gpo;
      }
      // Sounds play on a speaker the simulation does not have.
    }
  });
}

void SimKobukiCore::advance(int64_t now_ns) {
  const int64_t sub_ns = std::max<int64_t>(to_ns(config_.substep_s), 1000);
  while (now_ns_ < now_ns) {
    const int64_t dt_ns = std::min(sub_ns, now_ns - now_ns_);
    const int64_t start_ns = now_ns_;
    now_ns_ += dt_ns;
    substep(static_cast<double>(dt_ns) * 1e-9, start_ns);
  }
}

void SimKobukiCore::substep(double dt, int64_t t_ns) {
  // 't_ns' is the start of the sub-step: a command acts from its effective time on.
  while (!pending_.empty() && pending_.front().effective_ns <= t_ns) {
    active_ = pending_.front().command;
    pending_.pop_front();
  }
  if (config_.watchdog_s > 0.0 && !watchdog_tripped_ &&
      static_cast<double>(t_ns - last_command_ns_) * 1e-9 > config_.watchdog_s) {
    active_ = {};
    watchdog_tripped_ = true;
    ++watchdog_stops_;
  }
  // The firmware thinks in its nominal track; only the ground kinematics use the true one.
  const double b = kWheelBaseM;
  const WheelSpeedsMm fw = firmware_wheel_speeds(active_);
  const Velocity target{0.5 * (fw.left_mm_s + fw.right_mm_s) * 1e-3,
                        (fw.right_mm_s - fw.left_mm_s) * 1e-3 / b};
  commanded_distance_m_ += target.v_m_s * dt;
  commanded_yaw_rad_ += target.w_rad_s * dt;
  if (fw.left_mm_s != 0 || fw.right_mm_s != 0) {
    commanded_time_s_ += dt;
  }

  const Velocity limited = limiter_.step(target, dt);
  // Static friction at low PWM holds a wheel commanded slower than the dead band (an
  // assumption: no source gives a number for the Kobuki).
  auto held = [&](double cmd) { return std::abs(cmd) < config_.dead_band_m_s ? 0.0 : cmd; };
  const double left_cmd = held(limited.v_m_s - 0.5 * b * limited.w_rad_s);
  const double right_cmd = held(limited.v_m_s + 0.5 * b * limited.w_rad_s);
  const double alpha = config_.wheel_lag_s > 0.0 ? 1.0 - std::exp(-dt / config_.wheel_lag_s) : 1.0;
  const double vmax = config_.max_wheel_m_s;
  truth_.left_wheel_m_s =
    std::clamp(truth_.left_wheel_m_s + alpha * (left_cmd - truth_.left_wheel_m_s), -vmax, vmax);
  truth_.right_wheel_m_s =
    std::clamp(truth_.right_wheel_m_s + alpha * (right_cmd - truth_.right_wheel_m_s), -vmax, vmax);
  left_travel_m_ += truth_.left_wheel_m_s * dt;
  right_travel_m_ += truth_.right_wheel_m_s * dt;

  // Wheel scales (effective radius against the nominal 35 mm) and slip: the ground moves other
  // than the encoders count.
  const double grip = 1.0 - config_.slip_fraction;
  const double gl = grip * config_.left_wheel_scale * truth_.left_wheel_m_s;
  const double gr = grip * config_.right_wheel_scale * truth_.right_wheel_m_s;
  const double v = 0.5 * (gl + gr);
  const double w = (gr - gl) / config_.wheel_base_m;
  const double yaw = truth_.yaw_rad;
  const double dyaw = w * dt;
  if (std::abs(dyaw) < 1e-9) {
    truth_.x_m += v * dt * std::cos(yaw);
    truth_.y_m += v * dt * std::sin(yaw);
  } else {
    // Exact for constant wheel speeds over the sub-step: an arc of radius v / w.
    truth_.x_m += v / w * (std::sin(yaw + dyaw) - std::sin(yaw));
    truth_.y_m -= v / w * (std::cos(yaw + dyaw) - std::cos(yaw));
  }
  truth_.yaw_rad = wrap_angle(yaw + dyaw);
  truth_.yaw_travel_rad += dyaw;
  truth_.v_m_s = v;
  truth_.w_rad_s = w;
  truth_.distance_m += std::abs(v) * dt;

  const double walk = config_.gyro_bias_walk_deg_s_per_sqrt_s * kDegToRad;
  if (walk > 0.0) {
    gyro_bias_rad_s_ += walk * std::sqrt(dt) * normal_(rng_);
  }
  gyro_angle_rad_ += (config_.gyro_scale * w + gyro_bias_rad_s_) * dt;
}

Feedback SimKobukiCore::build_feedback() {
  Feedback f;
  BasicSensorData basic;
  basic.timestamp_ms = static_cast<uint16_t>(config_.initial_timestamp_ms +
                                             (now_ns_ - start_ns_) / 1'000'000);
  basic.bumper = bumper_;
  basic.wheel_drop = wheel_drop_;
  basic.cliff = cliff_;
  basic.left_encoder = ticks(config_.initial_left_ticks, left_travel_m_);
  basic.right_encoder = ticks(config_.initial_right_ticks, right_travel_m_);
  auto pwm = [&](double wheel) {
    return static_cast<int8_t>(std::lround(std::clamp(100.0 * wheel / config_.max_wheel_m_s,
                                                      -100.0, 100.0)));
  };
  basic.left_pwm = pwm(truth_.left_wheel_m_s);
  basic.right_pwm = pwm(truth_.right_wheel_m_s);
  basic.battery_dv = static_cast<uint8_t>(std::clamp(std::lround(config_.battery_v * 10.0), 0L,
                                                     255L));
  f.basic = basic;
  f.docking_ir = DockingIr{};

  const double noise = config_.gyro_noise_deg_s * kDegToRad;
  auto rate_reading = [&] {
    return config_.gyro_scale * truth_.w_rad_s + gyro_bias_rad_s_ + noise * normal_(rng_);
  };
  Inertial inertial;
  inertial.angle_cdeg = saturate16(wrap_angle(gyro_angle_rad_) * kRadToCdeg);
  inertial.angle_rate_cdeg_s = saturate16(rate_reading() * kRadToCdeg);
  f.inertial = inertial;

  // Floor under every PSD sensor; a cliff reads far.
  auto psd = [&](uint8_t bit) { return static_cast<uint16_t>((cliff_ & bit) != 0 ? 300 : 1800); };
  f.cliff = CliffPsd{psd(0x01), psd(0x02), psd(0x04)};
  auto amps = [&](double wheel) {
    return static_cast<uint8_t>(std::lround(8.0 + 40.0 * std::abs(wheel) / config_.max_wheel_m_s));
  };
  f.current = Current{amps(truth_.left_wheel_m_s), amps(truth_.right_wheel_m_s)};

  // Two 100 Hz samples per 50 Hz packet; sensor axes are turned 90 deg: robot z = raw z.
  RawGyro g;
  g.frame_id = gyro_frame_++;
  g.count = 2;
  const double digit = kRawGyroDegSPerDigit * kDegToRad;
  for (size_t i = 0; i < g.count; ++i) {
    g.samples[i] = {saturate16(noise * normal_(rng_) / digit),
                    saturate16(noise * normal_(rng_) / digit), saturate16(rate_reading() / digit)};
  }
  f.raw_gyro = g;
  f.gpi = GeneralPurposeInput{};

  if ((reply_flags_ & RequestExtra::kHardwareVersion) != 0) {
    f.hardware_version = config_.hardware_version;
  }
  if ((reply_flags_ & RequestExtra::kFirmwareVersion) != 0) {
    f.firmware_version = config_.firmware_version;
  }
  if ((reply_flags_ & RequestExtra::kUniqueId) != 0) {
    f.unique_id = config_.unique_id;
  }
  if (reply_gains_) {
    f.controller_info = ControllerInfo{gains_.type, gains_.p_x1000, gains_.i_x1000, gains_.d_x1000};
  }
  reply_flags_ = 0;
  reply_gains_ = false;
  return f;
}

std::vector<uint8_t> SimKobukiCore::step(int64_t now_ns) {
  advance(now_ns);
  ++packets_sent_;
  return encode_feedback(build_feedback());
}

}  // namespace airpath::kobuki
