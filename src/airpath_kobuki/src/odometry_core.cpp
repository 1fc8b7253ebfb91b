// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_kobuki/odometry_core.hpp"

#include <cmath>

namespace airpath::kobuki {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCdegToRad = kPi / 18000.0;

}  // namespace

int tick_delta(uint16_t now, uint16_t before) noexcept {
  return static_cast<int16_t>(static_cast<uint16_t>(now - before));
}

double wrap_angle(double a) noexcept {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) {
    a += 2.0 * kPi;
  }
  return a - kPi;
}

void OdometryCore::reset() noexcept {
  estimate_.x_m = 0.0;
  estimate_.y_m = 0.0;
  estimate_.yaw_rad = 0.0;
  estimate_.gyro_heading_rad = 0.0;
  estimate_.distance_m = 0.0;
  gyro_primed_ = false;
}

const OdometryEstimate& OdometryCore::update(const BasicSensorData& basic,
                                             const std::optional<Inertial>& inertial) {
  OdometryEstimate& e = estimate_;
  if (inertial) {
    const double raw = inertial->angle_cdeg * kCdegToRad;
    if (!gyro_primed_ || !primed_) {
      // At start the offset is the first reading (heading 0); after a reconnect it is chosen so
      // the heading continues from where it was.
      gyro_offset_rad_ = raw - e.gyro_heading_rad;
      gyro_turned_rad_ = 0.0;
      last_gyro_raw_rad_ = raw;
      gyro_primed_ = true;
    }
    // The reading turned U since the offset (unwrapped, |step| < pi); the heading is U /
    // gyro_scale, computed as (raw - offset) - (1 - 1/gyro_scale) U so that the wrapped raw
    // difference stays as it is (bit for bit) with gyro_scale 1.
    gyro_turned_rad_ += wrap_angle(raw - last_gyro_raw_rad_);
    last_gyro_raw_rad_ = raw;
    const double over_read = 1.0 - 1.0 / config_.gyro_scale;
    e.gyro_heading_rad = wrap_angle(raw - gyro_offset_rad_ - over_read * gyro_turned_rad_);
    e.gyro_rate_rad_s = inertial->angle_rate_cdeg_s * kCdegToRad / config_.gyro_scale;
  }
  if (!primed_) {
    last_left_ = basic.left_encoder;
    last_right_ = basic.right_encoder;
    last_stamp_ms_ = basic.timestamp_ms;
    primed_ = true;
    if (config_.use_gyro_heading && inertial) {
      e.yaw_rad = e.gyro_heading_rad;
    }
    return e;
  }
  const double dl = tick_delta(basic.left_encoder, last_left_) * config_.tick_to_m *
                    config_.left_wheel_scale;
  const double dr = tick_delta(basic.right_encoder, last_right_) * config_.tick_to_m *
                    config_.right_wheel_scale;
  const int dt_ms = tick_delta(basic.timestamp_ms, last_stamp_ms_);
  last_left_ = basic.left_encoder;
  last_right_ = basic.right_encoder;
  last_stamp_ms_ = basic.timestamp_ms;

  const double ds = 0.5 * (dl + dr);
  const double dyaw_enc = (dr - dl) / config_.wheel_base_m;
  const bool gyro = config_.use_gyro_heading && inertial.has_value();
  const double yaw_before = e.yaw_rad;
  const double yaw_after = gyro ? e.gyro_heading_rad : wrap_angle(yaw_before + dyaw_enc);
  const double mid = yaw_before + 0.5 * wrap_angle(yaw_after - yaw_before);
  e.x_m += ds * std::cos(mid);
  e.y_m += ds * std::sin(mid);
  e.yaw_rad = yaw_after;
  e.distance_m += std::abs(ds);
  // An unchanged stamp keeps the previous rates (kobuki_core); a negative one is a restarted
  // robot clock, which restart() should have caught: keep the rates too.
  if (dt_ms > 0) {
    const double dt = dt_ms * 1e-3;
    e.left_wheel_m_s = dl / dt;
    e.right_wheel_m_s = dr / dt;
    e.v_m_s = ds / dt;
    e.w_rad_s = gyro ? e.gyro_rate_rad_s : dyaw_enc / dt;
  }
  ++e.updates;
  return e;
}

}  // namespace airpath::kobuki
