// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CALIBRATION__CALIBRATION_CORE_HPP_
#define AIRPATH_CALIBRATION__CALIBRATION_CORE_HPP_

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "airpath_kobuki/driver_core.hpp"

namespace airpath::calibration {

/// A calibration that cannot go on or cannot conclude; what() is one line for the user.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A body velocity command (`base_link`).
struct Twist {
  double v_m_s = 0.0;
  double w_rad_s = 0.0;
};

/// What one phase of the excitation does.
enum class PhaseKind {
  kRest,      ///< zero command: the robot settles; its end is a rest snapshot
  kSpin,      ///< turn in place (v = 0)
  kStraight,  ///< drive straight (w = 0), forward or back
};

/// One phase of the excitation: [start_s, end_s) from the excitation's start.
struct Phase {
  PhaseKind kind = PhaseKind::kRest;
  double start_s = 0.0;
  double end_s = 0.0;
  double sign = 1.0;  ///< +1 counter-clockwise or forward, -1 clockwise or back
};

/// The bounded drive that `airpath calibrate` commands: spins both ways, straight runs forward
/// and back, and spin-rate steps, each followed by a rest. Every speed change is a ramp at
/// 'accel_fraction' of the driver's and firmware's acceleration limits (airpath_kobuki
/// AccelerationLimits: 0.5/0.6 m/s^2, 3.5/4.2 rad/s^2), so neither limiter alters the commands
/// and the recorded commands are what the wheels are asked for. The base stays within
/// 'straight_m' of the start (nominal kinematics), so with the Kobuki's 0.176 m radius
/// (kobuki.md §4) the robot stays inside a square of side 2 (straight_m + 0.176 m) around it.
class Excitation {
 public:
  struct Config {
    double spin_rate_rad_s = 1.2;       ///< cruise yaw rate of the spins
    double spin_turns = 2.0;            ///< turns per spin, each way
    double straight_m = 0.3;            ///< length of each straight run
    double straight_speed_m_s = 0.2;    ///< cruise speed of the straight runs
    int straight_pairs = 2;             ///< forward-and-back pairs
    double step_low_rad_s = 0.6;        ///< spin-rate steps: low rate
    double step_high_rad_s = 1.8;       ///< spin-rate steps: high rate
    double step_hold_s = 1.0;           ///< time at each rate of the steps
    double first_rest_s = 2.0;          ///< rest before the first motion (gyro bias, start pose)
    double rest_s = 1.5;                ///< rest after each motion (the robot must settle in it)
    double accel_fraction = 0.8;        ///< ramps at this fraction of the acceleration limits
    kobuki::AccelerationLimits limits;  ///< the limits the ramps stay under (driver defaults)

    /// Throws std::invalid_argument naming the first bad field.
    void validate() const;
  };

  explicit Excitation(const Config& config);

  /// The command at 't_s' from the start (zero before 0 and from duration_s() on).
  Twist command(double t_s) const;
  double duration_s() const noexcept { return duration_s_; }
  /// Time during which a non-zero command is given, s.
  double driving_s() const noexcept { return driving_s_; }
  const std::vector<Phase>& phases() const noexcept { return phases_; }
  /// Largest distance of base_link from its start under the nominal model, m.
  double reach_m() const noexcept { return config_.straight_m; }
  /// Side of the free square around the start the robot needs (its body included), m.
  double room_needed_m() const noexcept;
  const Config& config() const noexcept { return config_; }

 private:
  /// A ramp-cruise-ramp profile of one axis, or a sequence of rate levels.
  struct Profile {
    double start_s;
    std::vector<double> knots_s;   ///< times from start_s of the corners
    std::vector<double> values;    ///< value at each knot (piecewise linear between)
    bool angular;
  };
  void add_rest(double duration_s);
  void add_move(PhaseKind kind, double sign, double amount, double cruise, double accel,
                double decel);
  void add_steps(double sign);

  Config config_;
  std::vector<Phase> phases_;
  std::vector<Profile> profiles_;
  double duration_s_ = 0.0;
  double driving_s_ = 0.0;
};

/// A velocity command as sent, stamped with the sender's clock.
struct CommandSample {
  int64_t t_ns = 0;
  double v_m_s = 0.0;
  double w_rad_s = 0.0;
};

/// One odometry sample (airpath::msg::Odometry): raw u16 encoder ticks and the gyro.
struct OdometrySample {
  int64_t t_ns = 0;
  uint16_t left_ticks = 0;
  uint16_t right_ticks = 0;
  double gyro_heading_rad = 0.0;  ///< as the driver reports it (divided by its gyro_scale)
  double gyro_rate_rad_s = 0.0;
};

/// The robot's rigid body as motion capture gives it: its own frame (not base_link) in `map`,
/// Z up, stamped with the estimated exposure time.
struct MocapSample {
  int64_t t_ns = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

/// Everything recorded while the excitation ran.
struct Recording {
  int64_t start_ns = 0;  ///< when the excitation's t = 0 was commanded
  std::vector<CommandSample> commands;
  std::vector<OdometrySample> odometry;
  std::vector<MocapSample> mocap;
};

/// What the estimator needs to know besides the recording.
struct Nominal {
  double tick_to_m = 0.0;           ///< encoder travel per tick (kobuki kTickToM)
  double wheel_base_m = 0.230;      ///< what the firmware converts (v, w) with (kobuki.md §2.2)
  double gyro_scale = 1.0;          ///< the driver's gyro_scale during the recording
  /// Dead time search range: the path follower's latency_min_s and latency_max_s (defaults),
  /// so that every estimate is one the follower accepts.
  double min_latency_s = 0.02;
  double max_latency_s = 0.5;
  double max_lag_s = 0.2;           ///< wheel lag search range [0, max]
  /// The firmware's acceleration limits on (v, w), applied before the lag as SimKobukiCore and
  /// the follower's ActuatorModel do.
  kobuki::AccelerationLimits limits;
};

/// One estimate with its standard uncertainty (1 sigma, from the fit's residuals).
struct Estimate {
  double value = 0.0;
  double sigma = 0.0;
};

/// Curves behind the estimates, for a person to look at (calibration.png).
struct FitTrace {
  std::vector<double> latency_grid_s, latency_cost;   ///< cost over dead time at the best lag
  std::vector<double> t_s, measured_m_s, model_m_s;   ///< left wheel speed windows over time
  std::vector<double> spin_x_m, spin_y_m;             ///< rigid body in the first spin
  double spin_centre_x_m = 0.0, spin_centre_y_m = 0.0, spin_radius_m = 0.0;
  std::vector<double> mocap_shift_grid_s, mocap_shift_cost;
};

/// The calibration: values in the meaning of the parameters they are written to.
struct CalibrationResult {
  Estimate latency_s;          ///< command to wheel dead time (path_follower.latency_s)
  Estimate wheel_lag_s;        ///< wheel time constant (path_follower.wheel_lag_s)
  Estimate left_wheel_scale;   ///< ground travel / encoder travel (kobuki_driver, sim_kobuki)
  Estimate right_wheel_scale;
  Estimate wheel_base_m;       ///< true track
  Estimate gyro_scale;         ///< gyro reading / true yaw rate (kobuki_driver.gyro_scale)
  Estimate gyro_bias_rad_s;    ///< rate reading at rest (reported, not written)
  Estimate body_to_base_x_m;   ///< base_link in the rigid body's frame (pose_fusion)
  Estimate body_to_base_y_m;
  Estimate body_to_base_yaw_rad;
  /// The rigid body's stamps (as the NatNet client gives them) are this much later than the
  /// pose they carry, against the odometry's (pose_fusion.mocap_latency_s, which subtracts it
  /// from these same raw stamps: the value is absolute, not relative to the fusion's setting).
  Estimate mocap_latency_s;
  double wheel_rms_m_s = 0.0;  ///< rms of the wheel-speed fit
  int rest_snapshots = 0;
  FitTrace trace;
};

/// Estimates the robot from a recording of 'excitation' (times of 'excitation' count from
/// recording.start_ns):
/// - dead time and wheel lag: the commanded wheel speeds (nominal base) through a first-order
///   lag and a dead time against the encoder travel in 100 ms windows; a grid over both, refined
///   by a parabola (a lag commutes with a delay, so each lag is integrated once and shifted);
/// - at the end of every rest phase, a snapshot of encoders, gyro and rigid body at rest;
/// - the pivot (body_to_base x, y): every spin moves the rigid body on a circle about base_link,
///   p = c_k + R(yaw_body) a (linear least squares), corrected for the small circle the base
///   itself runs when the wheels differ;
/// - the heading offset: chords of the straight runs of base_link against the body's mean yaw;
/// - wheel scales and base: yaw changes between snapshots (spins) give s_l/b and s_r/b, the
///   straight distances give b;
/// - gyro scale from its heading change over the mocap's, bias from the rests;
/// - mocap latency: the shift that best lines up the rigid body's yaw with the gyro heading
///   during spins.
/// Throws CalibrationError with one line for a recording that does not support the estimates
/// (no odometry or mocap, wheels that did not turn, a body that did not move, a robot still
/// moving at a rest, an estimate at its search bound or not a number).
CalibrationResult estimate(const Recording& recording, const Excitation& excitation,
                           const Nominal& nominal);

/// calibration.json: every estimate as {"value", "sigma"} under its CalibrationResult name, and
/// the recording's size (driving_s, odometry_samples, mocap_samples, wheel_rms_m_s).
std::string result_json(const CalibrationResult& result, const Recording& recording,
                        const Excitation& excitation);

/// The calibration drive without DDS: the component feeds it odometry, rigid body poses, the
/// robot's safety state and its clock, and sends the command each tick returns.
///
/// Waiting: zero, until odometry and a tracked pose are both fresher than 'stale_s' and no
/// safety input is set (failed after 'wait_s'). Driving: the excitation's command at the time
/// since it started, while recording; failed (zero, one line) when the odometry or the rigid
/// body is older than 'stale_s', a safety input is set, the wheels have not turned 1 s after
/// the first motion command, or the rigid body leaves the square of side 'room_m' around its
/// start. Done: zero, once the excitation and 0.2 s more have passed.
class CalibrationRun {
 public:
  struct Settings {
    double room_m = 1.0;
    double wait_s = 10.0;
    double stale_s = 0.3;
    int32_t rigid_body_id = 1;  ///< named in the messages
  };
  enum class Stage { kWaiting, kDriving, kDone, kFailed };

  /// Throws std::invalid_argument when the excitation does not fit 'room_m'.
  CalibrationRun(const Excitation& excitation, const Settings& settings, int64_t start_ns);

  void on_odometry(const OdometrySample& sample, int64_t now_ns);
  void on_mocap(const MocapSample& sample, int64_t now_ns);
  /// The robot's safety fault ("bumper pressed", ...), empty when clear.
  void on_safety(std::string fault) { safety_ = std::move(fault); }

  /// The command to send at 'now_ns' (zero unless driving); a driving command is recorded with
  /// 'now_ns' as its stamp, so send it stamped 'now_ns' too.
  Twist tick(int64_t now_ns);

  Stage stage() const noexcept { return stage_; }
  /// Why it failed (one line), empty otherwise.
  const std::string& error() const noexcept { return error_; }
  const Recording& recording() const noexcept { return rec_; }
  const Excitation& excitation() const noexcept { return excitation_; }

 private:
  Twist fail(std::string why);
  Twist record(int64_t now_ns, const Twist& command);

  Excitation excitation_;
  Settings settings_;
  Recording rec_;
  Stage stage_ = Stage::kWaiting;
  std::string error_;
  std::string safety_;
  int64_t start_ns_;
  int64_t last_odometry_ns_ = -1;
  int64_t last_mocap_ns_ = -1;
  std::optional<MocapSample> newest_mocap_;
  MocapSample start_pose_;
  int64_t moved_ticks_ = 0;
};

}  // namespace airpath::calibration

#endif  // AIRPATH_CALIBRATION__CALIBRATION_CORE_HPP_
