// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CALIBRATION__SIM_RECORDING_HPP_
#define AIRPATH_CALIBRATION__SIM_RECORDING_HPP_

#include <cstdint>

#include "airpath_calibration/calibration_core.hpp"
#include "airpath_kobuki/driver_core.hpp"
#include "airpath_kobuki/sim_core.hpp"

namespace airpath::calibration {

/// A simulated world for the estimators, on simulated time without DDS: the true robot
/// (SimKobukiCore), the driver core between the commands and its bytes (as the driver
/// component), and a rigid body mounted off base_link seen by motion capture.
struct SimWorld {
  kobuki::SimKobukiCore::Config robot;   ///< the truth (dead time, lag, wheels, gyro)
  kobuki::DriverCore::Config driver;     ///< as configured (its odometry keeps nominal values)
  double body_to_base_x_m = 0.0;         ///< truth: base_link in the rigid body's frame
  double body_to_base_y_m = 0.0;
  double body_to_base_yaw_rad = 0.0;
  double mocap_rate_hz = 120.0;
  double mocap_noise_m = 0.0002;         ///< 1 sigma per axis
  double mocap_heading_noise_rad = 0.0005;
  double mocap_stamp_late_s = 0.0;       ///< stamps are this much later than the exposure
  double command_period_s = 0.02;        ///< the calibrator's command rate (50 Hz)
  double feedback_phase_s = 0.007;       ///< feedback packets this long after the commands
  double warmup_s = 0.5;                 ///< the driver connects before the excitation
  uint32_t seed = 1;                     ///< mocap noise
};

/// Runs 'excitation' in 'world' in 1 ms steps and records what `airpath calibrate` would:
/// the commands sent, the driver's odometry (raw ticks, gyro) and the rigid body's poses.
Recording record_excitation(const SimWorld& world, const Excitation& excitation);

}  // namespace airpath::calibration

#endif  // AIRPATH_CALIBRATION__SIM_RECORDING_HPP_
