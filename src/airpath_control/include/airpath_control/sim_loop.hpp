// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CONTROL__SIM_LOOP_HPP_
#define AIRPATH_CONTROL__SIM_LOOP_HPP_

#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "airpath_control/follower_core.hpp"
#include "airpath_kobuki/driver_core.hpp"
#include "airpath_kobuki/sim_core.hpp"
#include "airpath_mocap/pose_fusion_core.hpp"
#include "airpath_planning/deviation_core.hpp"
#include "airpath_planning/trajectory_core.hpp"

namespace airpath::control::sim {

/// The motion-capture pose as the follower gets it: ground truth sampled at 'rate_hz', with
/// Gaussian noise, delivered 'latency_s' after the exposure it is stamped with.
struct MocapModel {
  double rate_hz = 120.0;
  double noise_m = 0.0002;            ///< 1 sigma per axis (0.2 mm)
  double heading_noise_rad = 0.0005;  ///< 1 sigma
  double latency_s = 0.004;           ///< exposure to delivery
  /// The true pose of base_link in the rigid body's frame (the meaning of pose fusion's
  /// body_to_base_*): with LoopSettings.fusion the PoseFilter gets the rigid body, which it must
  /// be configured (calibrated) to turn back into base_link; without fusion these are unused.
  double body_to_base_x_m = 0.0;
  double body_to_base_y_m = 0.0;
  double body_to_base_yaw_rad = 0.0;
};

/// The closed loop's world: the simulated Kobuki (its documented defaults: 0.1 s dead time,
/// 0.04 s wheel lag, firmware acceleration limits, 11724.4 ticks/m encoders), the driver core
/// between the follower and the robot's bytes, and the mocap model.
struct LoopSettings {
  kobuki::SimKobukiCore::Config robot;
  kobuki::DriverCore::Config driver;
  MocapModel mocap;
  double feedback_phase_s = 0.007;  ///< feedback packets at 50 Hz, this long after the ticks
  double warmup_s = 0.2;            ///< the driver connects before the first trajectory
  /// run_path(): the robot starts at the path's first point, turned this far (counter-clockwise)
  /// from its first tangent.
  double start_yaw_offset_rad = 0.0;
  uint32_t seed = 1;                ///< mocap noise
  /// Pass the mocap poses through airpath_mocap's PoseFilter with the driver's odometry
  /// (quantised encoders, gyro), as pose_fusion does, instead of straight to the follower.
  bool fusion = false;
  mocap::PoseFilterConfig fusion_config;
};

/// One control tick as recorded.
struct TickRecord {
  double t_s = 0.0;
  Twist command;
  FollowerState state = FollowerState::kIdle;
};

/// A change of the follower's state or reason, as seen after a 1 ms step of the loop.
struct ChangeRecord {
  double t_s = 0.0;
  FollowerState state = FollowerState::kIdle;
  std::string reason;
};

/// The follower core at its tick rate, the DriverCore encoding its commands into BaseControl
/// bytes exactly as the driver component does, the SimKobukiCore receiving them and answering
/// with feedback packets, and ground truth sampled like mocap back into the follower (directly
/// or through the PoseFilter with the driver's odometry): all on simulated time in 1 ms steps,
/// without DDS.
class ClosedLoop {
 public:
  ClosedLoop(const FollowerSettings& follower, const LoopSettings& loop);

  /// Advances simulated time to 't_s' (from the loop's start).
  void run_until(double t_s);
  /// Runs until the follower leaves FOLLOWING/IDLE-with-work or 'max_s' from now; returns
  /// whether it ended in FINISHED or STOPPED in time.
  bool run_while_following(double max_s);
  double now_s() const noexcept { return static_cast<double>(now_ns_) * 1e-9; }
  int64_t now_ns() const noexcept { return now_ns_; }

  FollowerCore& follower() noexcept { return follower_; }
  kobuki::SimKobukiCore& robot() noexcept { return robot_; }
  const kobuki::DriverCore& driver() const noexcept { return driver_; }
  const kobuki::SimTruth& truth() const noexcept { return robot_.truth(); }

  /// Poses reach the follower only while this is on (off: a stale pose).
  void set_pose_feed(bool on) noexcept { pose_feed_ = on; }
  /// A moving target sampled with the mocap model ('f(t_s)' in map; nullopt: not seen).
  void set_target(std::function<std::optional<Vec2>(double)> f) { target_ = std::move(f); }

  const std::vector<TickRecord>& ticks() const noexcept { return ticks_; }
  /// Every change of state or reason since the loop started, in order.
  const std::vector<ChangeRecord>& changes() const noexcept { return changes_; }
  /// Ground truth (x, y) at every mocap sample since the loop started.
  const std::vector<Vec2>& trace() const noexcept { return trace_; }
  /// Times of trace(), s.
  const std::vector<double>& trace_t() const noexcept { return trace_t_; }
  /// Ground truth heading at the times of trace(), rad.
  const std::vector<double>& trace_yaw() const noexcept { return trace_yaw_; }

 private:
  void step_ms();

  LoopSettings loop_;
  FollowerCore follower_;
  kobuki::SimKobukiCore robot_;
  kobuki::DriverCore driver_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  int64_t now_ns_ = 0;
  int64_t tick_ns_;
  int64_t next_mocap_ns_ = 0;
  uint64_t mocap_count_ = 0;
  struct Pending {
    int64_t deliver_ns;
    int64_t stamp_ns;
    Pose2 pose;
    std::optional<Vec2> target;
  };
  std::vector<Pending> pending_;
  bool pose_feed_ = true;
  std::function<std::optional<Vec2>(double)> target_;
  std::optional<mocap::PoseFilter> filter_;
  std::vector<uint8_t> tx_;
  std::vector<TickRecord> ticks_;
  std::vector<ChangeRecord> changes_;
  uint64_t seen_changes_ = 0;
  std::vector<Vec2> trace_;
  std::vector<double> trace_t_;
  std::vector<double> trace_yaw_;
};

/// A floor trajectory through 'points' (`map`, m): the planner's natural cubic spline with
/// chord-length knots, arc-length samples 'spacing_m' apart, timed with 'limits'.
std::vector<TrajectorySample> make_trajectory(std::span<const Vec2> points,
                                              const planning::TrajectoryLimits& limits,
                                              double spacing_m = 0.005);

/// A trajectory with planned corners, in the layout of airpath::msg::Trajectory.
struct CorneredTrajectory {
  std::vector<TrajectorySample> samples;
  std::vector<planning::TrajectoryCorner> corners;
};

/// Legs joined at planned corners: each leg make_trajectory() through its points (rest to
/// rest), each leg starting at the point where the one before ends. At a joint, the last sample
/// of one leg is the corner (v = 0, the incoming heading) and the first of the next the same
/// place and arc length with the outgoing heading, later by a rest-to-rest turn in place at
/// curvature_margin w_max and the firmware's 3.5 rad/s^2. Throws std::invalid_argument for no
/// legs, or a leg that does not start where the one before ends.
CorneredTrajectory make_cornered_trajectory(std::span<const std::vector<Vec2>> legs,
                                            const planning::TrajectoryLimits& limits,
                                            double spacing_m = 0.005);

/// The result of following one trajectory from rest at its start.
struct PathRun {
  /// Ground truth to the planned curve, from the start until the robot is at rest after the end
  /// (|v| < 0.1 mm/s, |w| < 1 mrad/s).
  planning::Deviation deviation;
  double duration_s = 0.0;        ///< trajectory given -> FINISHED
  double goal_error_m = 0.0;      ///< at rest after the end
  FollowerState state = FollowerState::kIdle;
  std::string reason;
  std::vector<TickRecord> ticks;  ///< the commands sent while following
  /// The follower's changes of state or reason from the trajectory on (t_s from its start).
  std::vector<ChangeRecord> changes;
  double planned_duration_s = 0.0;
  /// Ground truth at the mocap samples from the trajectory's start to rest: time from the
  /// start (s), position and heading (`map`).
  std::vector<double> trace_t_s;
  std::vector<Vec2> trace;
  std::vector<double> trace_yaw_rad;
};

/// Follows 'trajectory' from rest at its first sample with 'follower' in a ClosedLoop built from
/// 'loop' (its robot pose is replaced), and measures the run; 'max_s' bounds it. 'corners': the
/// trajectory's planned stops (FollowerCore::set_trajectory()); the deviation is to the whole
/// curve, corners included.
PathRun run_path(const FollowerSettings& follower, LoopSettings loop,
                 const std::vector<TrajectorySample>& trajectory, double max_s = 120.0,
                 std::span<const planning::TrajectoryCorner> corners = {});

}  // namespace airpath::control::sim

#endif  // AIRPATH_CONTROL__SIM_LOOP_HPP_
