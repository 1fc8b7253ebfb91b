// Copyright 2026 airpath developers. Apache-2.0.
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "airpath_calibration/calibration_core.hpp"
#include "airpath_kobuki/odometry_core.hpp"
#include "airpath_kobuki/protocol_core.hpp"

namespace airpath::calibration {

CalibrationRun::CalibrationRun(const Excitation& excitation, const Settings& settings,
                               int64_t start_ns)
: excitation_(excitation), settings_(settings), start_ns_(start_ns) {
  if (excitation_.room_needed_m() > settings_.room_m) {
    throw std::invalid_argument(
      "room_m " + std::to_string(settings_.room_m) + " m is too small: the excitation needs a "
      "free square of " + std::to_string(excitation_.room_needed_m()) + " m around the robot");
  }
}

void CalibrationRun::on_odometry(const OdometrySample& sample, int64_t now_ns) {
  last_odometry_ns_ = now_ns;
  if (stage_ == Stage::kDriving) {
    if (!rec_.odometry.empty()) {
      const OdometrySample& prev = rec_.odometry.back();
      moved_ticks_ += std::abs(kobuki::tick_delta(sample.left_ticks, prev.left_ticks)) +
                      std::abs(kobuki::tick_delta(sample.right_ticks, prev.right_ticks));
    }
    rec_.odometry.push_back(sample);
  }
}

void CalibrationRun::on_mocap(const MocapSample& sample, int64_t now_ns) {
  last_mocap_ns_ = now_ns;
  newest_mocap_ = sample;
  if (stage_ == Stage::kDriving) {
    rec_.mocap.push_back(sample);
  }
}

Twist CalibrationRun::record(int64_t now_ns, const Twist& command) {
  rec_.commands.push_back({now_ns, command.v_m_s, command.w_rad_s});
  return command;
}

Twist CalibrationRun::fail(std::string why) {
  stage_ = Stage::kFailed;
  error_ = std::move(why);
  return {};
}

Twist CalibrationRun::tick(int64_t now_ns) {
  auto age = [&](int64_t last) {
    return last < 0 ? std::numeric_limits<double>::infinity()
                    : static_cast<double>(now_ns - last) * 1e-9;
  };
  const double age_odometry = age(last_odometry_ns_);
  const double age_mocap = age(last_mocap_ns_);
  auto text = [](double x) {
    std::ostringstream os;
    os.precision(3);
    os << x;
    return os.str();
  };
  if (stage_ == Stage::kWaiting) {
    if (age_odometry < settings_.stale_s && age_mocap < settings_.stale_s && safety_.empty()) {
      stage_ = Stage::kDriving;
      rec_.start_ns = now_ns;
      start_pose_ = *newest_mocap_;
      return record(now_ns, excitation_.command(0.0));
    }
    if (static_cast<double>(now_ns - start_ns_) * 1e-9 > settings_.wait_s) {
      const std::string wait = text(settings_.wait_s) + " s";
      return fail(age_odometry >= settings_.stale_s
                    ? "no odometry within " + wait + ": is the Kobuki driver running and connected?"
                  : age_mocap >= settings_.stale_s
                    ? "no tracked pose of rigid body " + std::to_string(settings_.rigid_body_id) +
                        " within " + wait +
                        ": is Motive streaming it, and is rigid_body_id right?"
                    : "the robot's safety input is set (" + safety_ + ")");
    }
    return {};
  }
  if (stage_ != Stage::kDriving) {
    return {};
  }
  const double t = static_cast<double>(now_ns - rec_.start_ns) * 1e-9;
  if (!safety_.empty()) {
    return fail(safety_);
  }
  if (age_odometry > settings_.stale_s) {
    return fail("odometry lost for " + text(age_odometry) + " s while driving");
  }
  if (age_mocap > settings_.stale_s) {
    return fail("rigid body " + std::to_string(settings_.rigid_body_id) + " not tracked for " +
                text(age_mocap) + " s while driving");
  }
  const double away = std::max(std::abs(newest_mocap_->x_m - start_pose_.x_m),
                               std::abs(newest_mocap_->y_m - start_pose_.y_m));
  // 5 cm of slack: the rigid body is off base_link by up to a few centimetres.
  if (away + kobuki::kRobotRadiusM > 0.5 * settings_.room_m + 0.05) {
    return fail("the robot left the free square of room_m " + text(settings_.room_m) +
                " m around its start (" + text(away) + " m away)");
  }
  // Longer than any dead time the estimator accepts (0.5 s) plus the first ramp.
  constexpr double kMustMoveS = 1.0;
  if (t > excitation_.config().first_rest_s + kMustMoveS && moved_ticks_ == 0) {
    return fail("the wheels did not turn 1 s after the first motion command: are they held, "
                "or the motors off?");
  }
  if (t <= excitation_.duration_s() + 0.2) {
    return record(now_ns, excitation_.command(t));
  }
  stage_ = Stage::kDone;
  return {};
}

}  // namespace airpath::calibration
